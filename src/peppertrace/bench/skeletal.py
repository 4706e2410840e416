"""Skeletal model benchmark: pipeline vs MediaPipe alone, latency, and the real node.

Frames: the sample video (a real person, portrait 1080x1920) letterboxed to 640x480 and
1280x720, with a made depth plane at 2.5 m so the depth path runs. For each installed model:

- ``mediapipe_fps``: PoseEstimator.process alone on the frames;
- ``pipeline_fps``: SkeletalPipeline.process (the function the node runs: MediaPipe, depth
  lifting, retargeting, filter, safety) on the same frames, and the ratio (target >= 0.9);
- ``pipeline_latency_p50/p95``: per-frame time from frame to command without queueing.

``bench_skeletal_node`` runs the real node against a real master: frames published at 30 fps
(1280x720, full model) for some seconds; latency is image stamp -> JointState arrival, and
drops come from the node's own counter (target: none dropped).
"""
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import cv2
import numpy as np

from peppertrace.core import topics

REPO = Path(__file__).resolve().parents[3]
VIDEO = REPO / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"
SIZES = ((640, 480), (1280, 720))
TARGET_FPS = {"lite": ">= 45", "full": ">= 30"}


def letterbox(img, size):
    w, h = size
    s = min(w / img.shape[1], h / img.shape[0])
    small = cv2.resize(img, (int(img.shape[1] * s), int(img.shape[0] * s)),
                       interpolation=cv2.INTER_AREA)
    out = np.zeros((h, w, 3), np.uint8)
    x = (w - small.shape[1]) // 2
    y = (h - small.shape[0]) // 2
    out[y:y + small.shape[0], x:x + small.shape[1]] = small
    return out


def load_frames(n, size):
    cap = cv2.VideoCapture(str(VIDEO))
    frames = []
    while len(frames) < n:
        ok, f = cap.read()
        if not ok:
            cap.set(cv2.CAP_PROP_POS_FRAMES, 0)
            continue
        frames.append(letterbox(f, size))
    cap.release()
    return frames


def _time_each(fn, frames, warmup=5):
    times = []
    for i, f in enumerate(frames):
        t = time.perf_counter()
        fn(i, f)
        if i >= warmup:
            times.append(time.perf_counter() - t)
    return np.array(times)


def bench_skeletal(frames=60, models=None):
    """MediaPipe alone against the node's pipeline on the same frames, in a fresh child
    process: threads that other benchmarks left in this one (rospy's) stall XNNPACK's
    two-thread inference and would make the figures meaningless."""
    return _in_child("pipeline", {"frames": frames, "models": models})


def _pipeline_bench(frames=60, models=None):
    from ..core import skeletal_config
    from ..core.depth import Intrinsics
    from peppertrace.io.pose import PoseEstimator, available_models
    from peppertrace.io.skeletal import SkeletalPipeline
    rows = []
    for size in SIZES:
        imgs = load_frames(frames, size)
        depth = np.full((size[1], size[0]), 2500, np.uint16)
        intr = Intrinsics(0.7 * size[0], 0.7 * size[0], size[0] / 2, size[1] / 2)
        tag = f"{size[0]}x{size[1]}"
        for model in models or available_models():
            cfg = skeletal_config.from_dict({"model": model})
            with PoseEstimator(model, cfg["inference_threads"]) as est:
                threads = est.threads
                mp_t = _time_each(lambda i, f: est.process(f), imgs)
            pipe = SkeletalPipeline(cfg)
            pipe.reset(30.0)
            tracked = []
            pl_t = _time_each(lambda i, f: tracked.append(
                pipe.process(f, i / 30.0, depth, 0.001, intr).tracked), imgs)
            pipe.close()
            mp_fps, pl_fps = 1 / np.mean(mp_t), 1 / np.mean(pl_t)
            name = f"skeletal {model} {tag} ({threads} threads)"
            rows += [
                (f"{name} mediapipe_fps", round(mp_fps, 1), "fps", None),
                (f"{name} pipeline_fps", round(pl_fps, 1), "fps",
                 TARGET_FPS.get(model) if size == (1280, 720) else None),
                (f"{name} pipeline/mediapipe", round(pl_fps / mp_fps, 3), "ratio", ">= 0.9"),
                (f"{name} pipeline_latency_p50", round(1000 * np.percentile(pl_t, 50), 1), "ms",
                 None),
                (f"{name} pipeline_latency_p95", round(1000 * np.percentile(pl_t, 95), 1), "ms",
                 "< 45" if model == "full" else None),
                (f"{name} tracked", round(float(np.mean(tracked)), 3), "fraction", None),
            ]
    return rows


def _proc_cpu_s(pid):
    """CPU seconds (user + system) a process has used, from /proc."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _self_cpu_s():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def _machine_busy_s():
    """CPU seconds the whole machine has been busy (every process, every core)."""
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    idle = v[3] + v[4]
    return (sum(v[:8]) - idle) / os.sysconf("SC_CLK_TCK")


def _inference_alone(model, imgs, threads):
    """fps of PoseEstimator.process alone on ``imgs`` (no ROS, no feeder running)."""
    from peppertrace.io.pose import PoseEstimator
    with PoseEstimator(model, threads) as est:
        t = _time_each(lambda i, f: est.process(f), imgs)
    return 1.0 / float(np.mean(t))


class _Feeder:
    """This process as the camera: colour + aligned depth + CameraInfo at ``fps``."""

    def __init__(self):
        import rospy
        from sensor_msgs.msg import CameraInfo, Image, JointState
        from std_msgs.msg import String
        self.rospy = rospy
        self.arrivals = []  # (arrival time, image stamp) of each JointState
        self.status = {}
        rospy.Subscriber(topics.JOINT_ANGLES, JointState, lambda m: self.arrivals.append(
            (rospy.get_time(), m.header.stamp.to_sec())))
        rospy.Subscriber(topics.SKELETAL_STATUS, String,
                         lambda m: self.status.update(json.loads(m.data)))
        self.pub_c = rospy.Publisher(topics.COLOR_IMAGE, Image, queue_size=2)
        self.pub_d = rospy.Publisher(topics.DEPTH_IMAGE, Image,
                                     queue_size=2)
        self.pub_i = rospy.Publisher(topics.CAMERA_INFO, CameraInfo, queue_size=2)

    def wait_for_node(self, node, timeout=60.0):
        deadline = time.monotonic() + timeout
        while (self.pub_c.get_num_connections() == 0 or self.pub_d.get_num_connections() == 0
               or not self.status):
            if time.monotonic() > deadline or node.poll() is not None:
                raise RuntimeError("the skeletal model node did not start and subscribe")
            time.sleep(0.1)

    def fresh_status(self, after):
        """The first status published after monotonic time ``after`` (1 Hz)."""
        self.status.clear()
        deadline = time.monotonic() + 5.0
        while not self.status and time.monotonic() < deadline:
            time.sleep(0.05)
        while time.monotonic() < after:
            time.sleep(0.05)
        self.status.clear()
        while not self.status and time.monotonic() < deadline + 5.0:
            time.sleep(0.05)
        return dict(self.status)

    def feed(self, imgs, size, fps, seconds):
        """Publish for ``seconds``; returns (frames sent, wall seconds, feeder CPU seconds)."""
        from ..core.depth import Intrinsics
        from ..ros.camera_publisher import camera_info_msg
        from sensor_msgs.msg import Image
        rospy = self.rospy
        w, h = size
        depth = np.full((h, w), 2500, np.uint16)
        dmsg = Image(height=h, width=w, encoding="16UC1", is_bigendian=0, step=2 * w,
                     data=depth.tobytes())
        msgs = [Image(height=h, width=w, encoding="bgr8", is_bigendian=0, step=3 * w,
                      data=f.tobytes()) for f in imgs]
        intr = Intrinsics(0.7 * w, 0.7 * w, w / 2, h / 2)
        cpu0, start = _self_cpu_s(), time.monotonic()
        n = 0
        while time.monotonic() - start < seconds:
            time.sleep(max(0.0, start + n / fps - time.monotonic()))
            stamp = rospy.Time.now()
            c = msgs[n % len(msgs)]
            c.header.stamp = dmsg.header.stamp = stamp
            self.pub_i.publish(camera_info_msg(intr, w, h, stamp, "cam"))
            self.pub_d.publish(dmsg)
            self.pub_c.publish(c)
            n += 1
        return n, time.monotonic() - start, _self_cpu_s() - cpu0


def _node_rows(feeder, node, model, size, fps, seconds, alone_fps, alone_threads):
    """Feed the running node one size; the rows of that run."""
    imgs = load_frames(int(fps * 2), size)
    before = feeder.fresh_status(time.monotonic())
    busy0, node0 = _machine_busy_s(), _proc_cpu_s(node.pid)
    t_start = feeder.rospy.get_time()
    sent, wall, feeder_cpu = feeder.feed(imgs, size, fps, seconds)
    node_cpu = _proc_cpu_s(node.pid) - node0
    others = max(0.0, _machine_busy_s() - busy0 - node_cpu - feeder_cpu)
    after = feeder.fresh_status(time.monotonic() + 1.2)  # counts of the last frames too
    delta = {k: after.get(k, 0) - before.get(k, 0)
             for k in ("received", "processed", "dropped", "work_s", "inference_s")}
    # Latency: image stamp -> JointState arrival, after one second of warm-up.
    lat = np.array([(a - s) * 1000 for a, s in feeder.arrivals if s >= t_start + 1.0])
    feeder.arrivals.clear()
    done = max(delta["processed"], 1)
    # Work: conversion to publishing, the worker's own time per frame (queueing excluded).
    frame_ms = round(1000.0 * delta["work_s"] / done, 1) if delta["processed"] else None
    infer_ms = round(1000.0 * delta["inference_s"] / done, 1)
    node_fps = delta["processed"] / wall
    possible = min(fps, alone_fps)
    cores = len(os.sched_getaffinity(0))
    tag = f"skeletal node {model} {size[0]}x{size[1]} fed {fps:.0f} fps {seconds:.0f} s"
    full_hd = model == "full" and size == (1280, 720)

    def pct(cpu):
        return round(100.0 * cpu / wall, 1)

    rows = [
        (f"{tag} processed_fps", round(node_fps, 1), "fps", None),
        (f"{tag} inference_alone_fps ({alone_threads} threads)", round(alone_fps, 1), "fps",
         ">= 45" if model == "lite" else (">= 30" if full_hd else None)),
        (f"{tag} node/min(feed, inference alone)", round(node_fps / possible, 3), "ratio",
         ">= 0.9"),
        (f"{tag} dropped", delta["dropped"], "frames", "<= 0" if full_hd else None),
        (f"{tag} frames sent/received", f"{sent}/{delta['received']}", "", None),
        (f"{tag} latency_p50", round(float(np.percentile(lat, 50)), 1) if len(lat) else None,
         "ms", None),
        (f"{tag} latency_p95", round(float(np.percentile(lat, 95)), 1) if len(lat) else None,
         "ms", "< 45" if model == "full" else None),
        (f"{tag} node per-frame work mean (inference mean)",
         f"{frame_ms} ({infer_ms})", "ms", None),
        (f"{tag} node inference threads now (switches so far)",
         f"{after.get('inference_threads')} ({after.get('thread_switches')})", "", None),
        (f"{tag} cpu node / feeder / rest of machine", f"{pct(node_cpu)} / {pct(feeder_cpu)}"
         f" / {pct(others)}", f"% core (of {cores * 100})", None),
    ]
    if frame_ms:
        rows.append((f"{tag} node capacity (1 / per-frame work)", round(1000.0 / frame_ms, 1),
                     "fps", ">= 45" if model == "lite" else (">= 30" if full_hd else None)))
    return rows


def bench_skeletal_node(seconds=4.0, long_seconds=20.0, fps=30.0, models=None):
    """The real node fed like a camera (see _node_bench); run in a child process, because
    rospy allows one node per process and another benchmark may have made this one's."""
    return _in_child("node", {"seconds": seconds, "long_seconds": long_seconds, "fps": fps,
                              "models": models})


def _in_child(which, kwargs):
    args = [sys.executable, "-m", "peppertrace.bench.skeletal", "--rows", which,
            json.dumps(kwargs)]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        p for p in (str(REPO / "src"), os.environ.get("PYTHONPATH")) if p))
    proc = subprocess.run(args, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True, timeout=600)
    for line in reversed(proc.stdout.splitlines()):
        if line.startswith(_ROWS_MARK):
            return [tuple(r) for r in json.loads(line[len(_ROWS_MARK):])]
    raise RuntimeError(f"{which} benchmark failed (exit {proc.returncode}): "
                       f"{proc.stderr[-2000:]}")


_ROWS_MARK = "ROWS "


def _node_bench(seconds=4.0, long_seconds=20.0, fps=30.0, models=None, sizes=SIZES):
    """The real node on a real master, fed like a camera, for each model and size.

    The feeder is this process (Python rospy: colour + depth + CameraInfo); its CPU share,
    the node's and the rest of the machine's (other users of the 2 cores) are reported, as
    timings on a shared machine mean little without them. full at 1280x720 runs
    ``long_seconds`` (the no-drop target), the others ``seconds``. Inference alone is
    measured here first, on the same frames, at one thread and at every core, the better
    one reported: the node chooses between those itself (pose.ThreadChooser).
    """
    from peppertrace.io.pose import available_models, usable_cores
    from ._ros import private_master
    models = models or available_models()
    alone = {}
    for size in sizes:
        imgs = load_frames(30, size)
        for model in models:
            counts = sorted({1, usable_cores()})
            best = max((_inference_alone(model, imgs, n), n) for n in counts)
            alone[model, size] = best
    rows = []
    with private_master() as (env, tmp):
        env = dict(env, PYTHONPATH=os.pathsep.join(
            p for p in (str(REPO / "src"), os.environ.get("PYTHONPATH")) if p))
        import rospy
        rospy.init_node("bench_skeletal", anonymous=True, disable_signals=True)
        feeder = _Feeder()
        for model in models:
            log = open(Path(tmp) / f"skeletal_{model}.log", "w")
            node = subprocess.Popen([sys.executable, str(REPO / "nodes" / "skeletal_model"),
                                     "_start_enabled:=true", f"_model:={model}"], env=env,
                                    stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
            try:
                feeder.wait_for_node(node)
                for size in sizes:
                    long = model == "full" and size == (1280, 720)
                    fps_alone, threads = alone[model, size]
                    rows += _node_rows(feeder, node, model, size, fps,
                                       long_seconds if long else seconds, fps_alone, threads)
            finally:
                node.terminate()
                try:
                    node.wait(10)
                except subprocess.TimeoutExpired:
                    node.kill()
                log.close()
    return rows


def main():
    if sys.argv[1:2] == ["--rows"]:
        run = {"node": _node_bench, "pipeline": _pipeline_bench}[sys.argv[2]]
        print(_ROWS_MARK + json.dumps(run(**json.loads(sys.argv[3]))), flush=True)
        return 0
    rows = bench_skeletal()
    rows += bench_skeletal_node()
    for name, value, unit, target in rows:
        print(f"{name:60s} {value!s:>8} {unit:8s} {'' if target is None else f'target {target}'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
