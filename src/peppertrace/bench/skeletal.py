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
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np

REPO = Path(__file__).resolve().parents[3]
VIDEO = REPO / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"
SIZES = ((640, 480), (1280, 720))
TARGET_FPS = {"lite": 45.0, "full": 30.0}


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
    from ..core import skeletal_config
    from ..core.depth import Intrinsics
    from ..pose import PoseEstimator, available_models
    from ..skeletal import SkeletalPipeline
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
                (f"{name} pipeline/mediapipe", round(pl_fps / mp_fps, 3), "ratio", 0.9),
                (f"{name} pipeline_latency_p50", round(1000 * np.percentile(pl_t, 50), 1), "ms",
                 None),
                (f"{name} pipeline_latency_p95", round(1000 * np.percentile(pl_t, 95), 1), "ms",
                 45.0 if model == "full" else None),
                (f"{name} tracked", round(float(np.mean(tracked)), 3), "fraction", None),
            ]
    return rows


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def bench_skeletal_node(seconds=10.0, fps=30.0, size=(1280, 720), model="full", threads=None):
    """The real node on a real master, fed at ``fps``; rows as bench_skeletal's."""
    tmp = Path(tempfile.mkdtemp(prefix="pt_bench_"))
    port = _free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1",
               ROS_HOME=str(tmp), ROS_LOG_DIR=str(tmp / "log"),
               PYTHONPATH=os.pathsep.join(p for p in (os.environ.get("PYTHONPATH"),
                                                      str(REPO / "src")) if p))
    env.pop("ROS_HOSTNAME", None)
    core = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    node = None
    try:
        os.environ.update({k: env[k] for k in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME",
                                               "ROS_LOG_DIR")})
        deadline = time.monotonic() + 30
        while subprocess.run(["rosparam", "get", "/run_id"], env=env,
                             capture_output=True).returncode != 0:
            if time.monotonic() > deadline:
                raise RuntimeError("roscore did not start")
            time.sleep(0.3)
        node = subprocess.Popen([sys.executable, str(REPO / "nodes" / "skeletal_model"),
                                 "_start_enabled:=true", f"_model:={model}",
                                 *([f"_inference_threads:={threads}"] if threads else [])],
                                env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                start_new_session=True)
        import rospy
        from cv_bridge import CvBridge
        from sensor_msgs.msg import CameraInfo, Image, JointState
        from std_msgs.msg import String
        rospy.init_node("bench_skeletal", anonymous=True, disable_signals=True)
        bridge = CvBridge()
        latencies, status = [], {}
        rospy.Subscriber("/peppertrace/joint_angles", JointState,
                         lambda m: latencies.append(rospy.get_time() - m.header.stamp.to_sec()))
        rospy.Subscriber("/skeletal_model/status", String,
                         lambda m: status.update(json.loads(m.data)))
        pub_c = rospy.Publisher("/camera/color/image_raw", Image, queue_size=2)
        pub_d = rospy.Publisher("/camera/aligned_depth_to_color/image_raw", Image, queue_size=2)
        pub_i = rospy.Publisher("/camera/color/camera_info", CameraInfo, queue_size=2)
        deadline = time.monotonic() + 60
        while pub_c.get_num_connections() == 0 or pub_d.get_num_connections() == 0:
            if time.monotonic() > deadline or node.poll() is not None:
                raise RuntimeError("the skeletal model node did not subscribe")
            time.sleep(0.1)
        time.sleep(0.5)
        from ..ros.video_driver import camera_info_msg
        from ..core.depth import Intrinsics
        imgs = load_frames(int(fps * 2), size)
        depth = bridge.cv2_to_imgmsg(np.full((size[1], size[0]), 2500, np.uint16), "16UC1")
        intr = Intrinsics(0.7 * size[0], 0.7 * size[0], size[0] / 2, size[1] / 2)
        msgs = [bridge.cv2_to_imgmsg(f, "bgr8") for f in imgs]
        start = time.monotonic()
        n = 0
        while time.monotonic() - start < seconds:
            due = start + n / fps
            time.sleep(max(0.0, due - time.monotonic()))
            stamp = rospy.Time.now()
            c = msgs[n % len(msgs)]
            c.header.stamp = depth.header.stamp = stamp
            pub_i.publish(camera_info_msg(intr, size[0], size[1], stamp, "cam"))
            pub_d.publish(depth)
            pub_c.publish(c)
            n += 1
        time.sleep(2.5)  # the last status
        lat = np.array(latencies[int(fps):]) * 1000  # after the first second (warm-up)
        tag = (f"skeletal node {model} {size[0]}x{size[1]} fed {fps:.0f} fps "
               f"({threads or 'all'} threads)")
        return [
            (f"{tag} processed_fps", round(status.get("processed", 0) / seconds, 1), "fps", fps),
            (f"{tag} dropped", status.get("dropped"), "frames", 0),
            (f"{tag} latency_p50", round(float(np.percentile(lat, 50)), 1) if len(lat) else None,
             "ms", None),
            (f"{tag} latency_p95", round(float(np.percentile(lat, 95)), 1) if len(lat) else None,
             "ms", 45.0),
        ]
    finally:
        for p in (node, core):
            if p is not None and p.poll() is None:
                p.terminate()
                try:
                    p.wait(10)
                except subprocess.TimeoutExpired:
                    p.kill()


def main():
    rows = bench_skeletal()
    rows += bench_skeletal_node()
    for name, value, unit, target in rows:
        print(f"{name:60s} {value!s:>8} {unit:8s} {'' if target is None else f'target {target}'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
