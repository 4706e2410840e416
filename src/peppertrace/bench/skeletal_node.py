"""The real skeletal_model node against a real master, fed like a camera (issue 15).

This process is the camera (colour in rgb8 as a RealSense publishes it, aligned 16UC1 depth
and CameraInfo at 30 fps; ``--bgr`` sends bgr8 as the video driver does, which costs the
node one colour conversion) and a viewer of the skeleton feed (as the GUI is, so the node
draws it). Inference alone is measured first in
the same run, on the same frames, at one thread and at every core; the node is compared with
the better one:

- processed fps against min(feed rate, best inference alone fps): target >= 0.95;
- frames dropped over the long run (full model, 1280x720: 60 s, ``long_seconds``): target 0;
- latency (image stamp -> JointState arrival) p95 against inference alone p95 + 33 ms;
- the node's work outside inference (its status "overhead", core.stage_timing): < 10%;
  beside it, the floor of its receive stage (bench/receive_floor.py: the frame's bytes over
  loopback TCP with no ROS);
- the thread chooser (core.thread_choice) against fixed thread counts, as the node's
  capacity (1 / per-frame work): on the machine as it is against a fixed 2 threads, and with
  a CPU burner (one busy process this benchmark starts once the node runs, so the chooser
  has to notice it) against a fixed 1 thread: >= 0.95. Fresh nodes of each, alternated for
  ``--compare-rounds`` rounds, compared by their medians: single runs of the same node
  differ by up to 10% on a shared 2-core machine.

Timings on a shared machine mean little alone: the load average and the CPU of the node, the
feeder and the rest of the machine are printed with them. ``python -m
peppertrace.bench.skeletal_node --long-seconds 20`` shortens the long run (then its drop
figure is not the 60-s target's); ``make bench`` takes PEPPERTRACE_BENCH_NODE_SECONDS.
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from peppertrace.core import topics
from peppertrace.bench._child import print_rows
from peppertrace.bench.skeletal import REPO, _in_child, _time_each, load_frames

# (model, size, long run?): the rows.
RUNS = (("full", (1280, 720), True), ("lite", (640, 480), False), ("heavy", (1280, 720), False))
LONG_S = 60.0
BURN = "while True: pass"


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
    return (sum(v[:8]) - v[3] - v[4]) / os.sysconf("SC_CLK_TCK")


def _load():
    return "/".join(f"{x:.2f}" for x in os.getloadavg())


def inference_alone(model, imgs, threads):
    """(fps, p95 ms) of PoseEstimator.process alone on ``imgs`` (no ROS, no feeder)."""
    from peppertrace.io.pose import PoseEstimator
    with PoseEstimator(model, threads) as est:
        t = _time_each(lambda i, f: est.process(f), imgs)
    return 1.0 / float(np.mean(t)), 1000.0 * float(np.percentile(t, 95))


class Feeder:
    """This process as the camera, and as a viewer of the node's skeleton feed."""

    def __init__(self):
        import rospy
        from sensor_msgs.msg import CameraInfo, Image, JointState
        from std_msgs.msg import String
        self.rospy = rospy
        self.arrivals = []  # (arrival time, image stamp) of each JointState
        self.feed_images = 0
        self.status = {}
        rospy.Subscriber(topics.JOINT_ANGLES, JointState, lambda m: self.arrivals.append(
            (rospy.get_time(), m.header.stamp.to_sec())))
        rospy.Subscriber(topics.SKELETAL_STATUS, String,
                         lambda m: self.status.update(json.loads(m.data)))
        rospy.Subscriber(topics.SKELETON_FEED, Image, self._on_feed, queue_size=1)
        self.pub_c = rospy.Publisher(topics.COLOR_IMAGE, Image, queue_size=2)
        self.pub_d = rospy.Publisher(topics.DEPTH_IMAGE, Image, queue_size=2)
        self.pub_i = rospy.Publisher(topics.CAMERA_INFO, CameraInfo, queue_size=2)

    def _on_feed(self, msg):
        self.feed_images += 1

    def wait_for_node(self, node, timeout=90.0):
        deadline = time.monotonic() + timeout
        while (self.pub_c.get_num_connections() == 0 or self.pub_d.get_num_connections() == 0
               or not self.status):
            if time.monotonic() > deadline or node.poll() is not None:
                raise RuntimeError("the skeletal model node did not start and subscribe")
            time.sleep(0.1)

    def fresh_status(self, after):
        """The first status published after monotonic time ``after`` (1 Hz)."""
        while time.monotonic() < after:
            time.sleep(0.05)
        self.status.clear()
        deadline = time.monotonic() + 5.0
        while not self.status and time.monotonic() < deadline:
            time.sleep(0.05)
        return dict(self.status)

    def feed(self, imgs, size, fps, seconds, encoding="rgb8"):
        """Publish for ``seconds``; returns (frames sent, wall seconds, feeder CPU seconds)."""
        from ..core.depth import Intrinsics
        from ..ros.camera_publisher import camera_info_msg
        from sensor_msgs.msg import Image
        rospy = self.rospy
        w, h = size
        dmsg = Image(height=h, width=w, encoding="16UC1", is_bigendian=0, step=2 * w,
                     data=np.full((h, w), 2500, np.uint16).tobytes())
        msgs = [Image(height=h, width=w, encoding=encoding, is_bigendian=0, step=3 * w,
                      data=(f if encoding == "bgr8" else f[..., ::-1]).tobytes())
                for f in imgs]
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


def measure(feeder, node, imgs, size, fps, seconds, enc, warmup_s=2.0):
    """Feed the running node for ``seconds`` (after ``warmup_s`` not counted): a dict."""
    if warmup_s:
        feeder.feed(imgs, size, fps, warmup_s, enc)
    before = feeder.fresh_status(time.monotonic())
    busy0, node0, feed0 = _machine_busy_s(), _proc_cpu_s(node.pid), feeder.feed_images
    t_start = feeder.rospy.get_time()
    feeder.arrivals.clear()
    sent, wall, feeder_cpu = feeder.feed(imgs, size, fps, seconds, enc)
    node_cpu = _proc_cpu_s(node.pid) - node0
    others = max(0.0, _machine_busy_s() - busy0 - node_cpu - feeder_cpu)
    after = feeder.fresh_status(time.monotonic() + 1.2)  # counts of the last frames too
    d = {k: after.get(k, 0) - before.get(k, 0)
         for k in ("received", "processed", "dropped", "work_s", "inference_s")}
    t0, t1 = before.get("stage_totals_s") or {}, after.get("stage_totals_s") or {}
    stage_s = {k: (t1.get(k, 0.0) - t0.get(k, 0.0)) / max(1, t1.get("frames", 0)
                                                           - t0.get("frames", 0)) for k in t1}
    h0, h1 = before.get("hand_reads") or {}, after.get("hand_reads") or {}
    d["hand_reads"] = {k: h1.get(k, 0) - h0.get(k, 0) for k in h1}
    lat = np.array([(a - s) * 1000 for a, s in feeder.arrivals if s >= t_start])
    done = max(d["processed"], 1)
    return {"sent": sent, "wall": wall, **d, "fps": d["processed"] / wall,
            "work_ms": 1000.0 * d["work_s"] / done, "infer_ms": 1000.0 * d["inference_s"] / done,
            "lat": lat, "stage_s": stage_s, "status": after, "status_before": before,
            "feed_fps": (feeder.feed_images - feed0) / wall,
            "cpu": tuple(round(100.0 * c / wall, 1) for c in (node_cpu, feeder_cpu, others))}


def _per_frame(reads, frames):
    if not reads:
        return "off"
    n = max(frames, 1)
    return f"{reads.get('tried', 0) / n:.2f} ({reads.get('found', 0) / n:.2f})"


def _pct(lat, q):
    return round(float(np.percentile(lat, q)), 1) if len(lat) else None


def node_rows(tag, m, fps, alone, long):
    """The rows of one measured run ``m`` against inference alone ``alone`` (fps, p95, n)."""
    from peppertrace.core.stage_timing import OVERHEAD_TARGET, overhead_share
    alone_fps, alone_p95, threads = alone
    over = overhead_share(m["stage_s"]) if m["stage_s"] else {"share": None, "stages_ms": {}}
    st = m["status"]
    parts = ", ".join(f"{k} {v:.2f}" for k, v in over["stages_ms"].items() if v >= 0.005)
    return [
        (f"{tag} processed_fps (inference alone {alone_fps:.1f} fps, {threads} threads)",
         round(m["fps"], 1), "fps", None),
        (f"{tag} node / min(feed, best inference alone)",
         round(m["fps"] / min(fps, alone_fps), 3), "ratio", ">= 0.95"),
        (f"{tag} dropped (of {m['sent']} sent, {m['received']} received)", m["dropped"],
         "frames", "<= 0" if long else None),
        (f"{tag} latency_p50", _pct(m["lat"], 50), "ms", None),
        (f"{tag} latency_p95 (inference alone p95 {alone_p95:.1f} + 33)", _pct(m["lat"], 95),
         "ms", f"<= {alone_p95 + 33:.1f}"),
        (f"{tag} outside inference / inference ({parts} ms)", over["share"], "ratio",
         f"< {OVERHEAD_TARGET:g}"),
        (f"{tag} per-frame work mean (inference mean)",
         f"{m['work_ms']:.1f} ({m['infer_ms']:.1f})", "ms", None),
        (f"{tag} threads now, switches, measured ms",
         f"{st.get('inference_threads')}, {st.get('thread_switches')}, "
         f"{(st.get('thread_choice') or {}).get('measured_ms')}", "", None),
        (f"{tag} hand model reads per frame, tried (found); at most 2 / hand_crop_every",
         _per_frame(m["hand_reads"], m["processed"]), "", None),
        (f"{tag} cpu node / feeder / rest of machine; feed images",
         f"{' / '.join(map(str, m['cpu']))}; {m['feed_fps']:.1f}/s", "% core", None),
    ]


class Node:
    """One skeletal_model node process with the given private parameters.

    Each has a node name of its own: private parameters stay on the master after their node
    ends, and a chooser node started under a fixed node's name ran with its fixed count."""

    def __init__(self, env, tmp, feeder, name, *params):
        self.log = open(Path(tmp) / f"skeletal_{name}.log", "w")
        self.proc = subprocess.Popen(
            [sys.executable, str(REPO / "nodes" / "skeletal_model"), "_start_enabled:=true",
             *params, f"__name:=skeletal_model_{name}"], env=env, stdout=self.log,
            stderr=subprocess.STDOUT,
            start_new_session=True)
        self.pid = self.proc.pid
        feeder.status.clear()
        feeder.wait_for_node(self.proc)

    def poll(self):
        return self.proc.poll()

    def close(self):
        self.proc.terminate()
        try:
            self.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        self.log.close()


def _burner():
    return subprocess.Popen([sys.executable, "-c", BURN], start_new_session=True)


def _node_bench(long_seconds=LONG_S, seconds=8.0, compare_seconds=10.0, compare_rounds=3,
                fps=30.0, bgr=False, models=None):
    from peppertrace.io.pose import available_models, usable_cores
    from ._ros import private_master
    from .receive_floor import floor_row, socket_receive_ms
    installed = available_models()
    runs = [r for r in RUNS if r[0] in installed and (not models or r[0] in models)]
    cores = usable_cores()
    counts = sorted({1, cores})
    frames = {size: load_frames(int(fps * 2), size) for _, size, _ in runs}
    enc = "bgr8" if bgr else "rgb8"
    rows = [("skeletal node bench: load average 1/5/15 min at start", _load(), "", None),
            ("skeletal node bench: colour encoding sent", enc, "", None)]
    alone = {}
    floors = {size: socket_receive_ms(size, fps) for _, size, _ in runs}
    for model, size, _ in runs:
        timed = {n: inference_alone(model, frames[size][:30], n) for n in counts}
        best = max(counts, key=lambda n: timed[n][0])
        alone[model, size] = (*timed[best], best)
        rows.append((f"skeletal inference alone {model} {size[0]}x{size[1]} fps by threads",
                     ", ".join(f"{n}: {timed[n][0]:.1f} (p95 {timed[n][1]:.1f} ms)"
                               for n in counts), "", None))
    with private_master() as (env, tmp):
        env = dict(env, PYTHONPATH=os.pathsep.join(
            p for p in (str(REPO / "src"), os.environ.get("PYTHONPATH")) if p))
        import rospy
        rospy.init_node("bench_skeletal", anonymous=True, disable_signals=True)
        feeder = Feeder()
        for model, size, long in runs:
            node = Node(env, tmp, feeder, model, f"_model:={model}")
            try:
                dur = long_seconds if long else seconds
                m = measure(feeder, node, frames[size], size, fps, dur, enc)
                tag = f"skeletal node {model} {size[0]}x{size[1]} fed {fps:.0f} fps {dur:.0f} s"
                rows += node_rows(tag, m, fps, alone[model, size], long)
                rows.append(floor_row(tag, size, floors[size], m["infer_ms"]))
            finally:
                node.close()
            if long and cores > 1 and compare_seconds > 0 and compare_rounds > 0:
                rows += _compare_rows(env, tmp, feeder, frames[size], size, cores, fps,
                                      compare_seconds, compare_rounds, enc)
    rows.append(("skeletal node bench: load average 1/5/15 min at end", _load(), "", None))
    return rows


# The thread chooser against fixed counts: (condition, fixed count (0: every core), what).
COMPARISONS = (("idle", 0, "machine as it is"), ("busy", 1, "with a CPU burner"))


def _compare_run(env, tmp, feeder, imgs, size, fps, seconds, enc, name, params, busy):
    """One fresh node: as it starts on the machine as it is (the chooser picks there), then,
    when ``busy``, a CPU burner comes and the run is measured after 4 s of it."""
    node = Node(env, tmp, feeder, name, "_model:=full", *params)
    try:
        if busy:
            measure(feeder, node, imgs, size, fps, 4.0, enc)
        burner = _burner() if busy else None
        try:
            return measure(feeder, node, imgs, size, fps, seconds, enc,
                           warmup_s=4.0 if busy else 2.0)
        finally:
            if burner:
                burner.kill()
                burner.wait()
    finally:
        node.close()


def _compare_rows(env, tmp, feeder, imgs, size, cores, fps, seconds, rounds, enc):
    """Chooser and fixed-count nodes on the same frames, alternated for ``rounds`` rounds
    (one run of each is within +-10% of another of the same on this machine): the ratio of
    the medians, and each round's."""
    rows = []
    for cond, threads, what in COMPARISONS:
        threads = threads or cores
        variants = {"chooser": (), "fixed": (f"_inference_threads:={threads}",)}
        runs = {v: [] for v in variants}
        for r in range(rounds):
            for variant, params in variants.items():
                runs[variant].append(_compare_run(
                    env, tmp, feeder, imgs, size, fps, seconds, enc, f"{variant}_{cond}_{r}",
                    params, cond == "busy"))
        a, f = runs["chooser"], runs["fixed"]
        work = {k: float(np.median([m["work_ms"] for m in v])) for k, v in runs.items()}
        rate = {k: float(np.median([m["fps"] for m in v])) for k, v in runs.items()}
        tag = (f"skeletal node full {size[0]}x{size[1]} {what}: chooser vs fixed {threads}, "
               f"median of {rounds} alternated runs")
        rows += [
            (f"{tag} capacity (1 / per-frame work) {1000 / work['chooser']:.1f} vs "
             f"{1000 / work['fixed']:.1f} fps; rounds "
             + ", ".join(f"{y['work_ms'] / x['work_ms']:.2f}" for x, y in zip(a, f)),
             round(work["fixed"] / work["chooser"], 3), "ratio", ">= 0.95"),
            (f"{tag} processed fps {rate['chooser']:.1f} vs {rate['fixed']:.1f}",
             round(rate["chooser"] / max(rate["fixed"], 1e-9), 3), "ratio", ">= 0.95"),
            (f"{tag} latency p95 {_pct(np.concatenate([m['lat'] for m in a]), 95)} vs "
             f"{_pct(np.concatenate([m['lat'] for m in f]), 95)}; chooser threads at the end "
             f"{[m['status'].get('inference_threads') for m in a]}, switches in the runs "
             f"{[_during(m, 'thread_switches') for m in a]}", "", "", None),
        ]
    return rows


def _during(m, key):
    """How much a status counter grew over one measured run."""
    return (m["status"].get(key) or 0) - (m["status_before"].get(key) or 0)


def bench_skeletal_node():
    """The real node fed like a camera (module text); in a child process, as rospy allows
    one node per process and another benchmark may have made this one's."""
    long_s = float(os.environ.get("PEPPERTRACE_BENCH_NODE_SECONDS", LONG_S))
    return _in_child("node", {"long_seconds": long_s}, module=__name__, timeout=1500)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--rows"]:
        rows = {"node": _node_bench}[argv[1]](**json.loads(argv[2]))
        print_rows(rows)
        return 0
    parser = argparse.ArgumentParser(prog="python -m peppertrace.bench.skeletal_node",
                                     description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--long-seconds", type=float, default=LONG_S,
                        help="the full 1280x720 run's length (the drop target is over 60 s)")
    parser.add_argument("--seconds", type=float, default=8.0, help="the other runs' length")
    parser.add_argument("--compare-seconds", type=float, default=10.0,
                        help="each thread-chooser comparison run's length (0: none)")
    parser.add_argument("--compare-rounds", type=int, default=3,
                        help="alternated chooser/fixed runs per comparison (0: none)")
    parser.add_argument("--models", nargs="+", choices=[r[0] for r in RUNS],
                        help="only these models' rows (default: every installed one)")
    parser.add_argument("--bgr", action="store_true",
                        help="send bgr8 colour (the video driver's) instead of rgb8")
    args = parser.parse_args(argv)
    os.environ.setdefault("GLOG_minloglevel", "2")
    rows = _node_bench(args.long_seconds, args.seconds, args.compare_seconds,
                       args.compare_rounds, bgr=args.bgr, models=args.models)
    # As a table (bench.__main__), not as the rows a parent reads (_child.print_rows above):
    # a local import of the same name made the --rows branch fail with UnboundLocalError.
    from peppertrace.bench.__main__ import print_rows as print_table
    print_table(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
