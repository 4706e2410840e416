"""Soak (`make soak`): the video driver loops a real video at 30 fps into the enabled skeletal
model and pepper_sim for PEPPERTRACE_SOAK_S seconds (default 600).

Checked between the end of the warm-up and the end of the run:
- the skeletal model's resident memory (VmRSS from /proc) grows by less than 20 MB;
- nothing queues up: frames received but neither processed nor dropped do not grow
  (the node queues at most `frame_queue` frames), and the share of dropped frames in the
  last window is not above the first's by more than 0.15 (drops are by design when
  inference is slower than 30 fps; a growing share would mean the node slows down);
- latency (image stamp -> /peppertrace/joint_angles received here) of the last window
  (a minute at full length) against the first: the median within 1.5 x + 15 ms. Why that
  tolerance: the machine's 2 cores are shared with other work, so a fixed factor covers a
  neighbour's load and the 15 ms floor covers one extra scheduling slice at 30 fps (33 ms);
  a leak or a queue that grows shows as a trend far beyond it.
- pepper_sim refused nothing and every command was finite.
The video is cam01.mp4 of pose2sim (a man moving his arms, 1080x1920) resized to 540x960
once into the test's folder: the same real frames at a quarter of the pixels, so that the
run measures the node, not the copying of 6 MB images on two cores.
"""
import json
import os
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from helpers import roslaunch, stop, wait_until

SOAK_S = float(os.environ.get("PEPPERTRACE_SOAK_S", "600"))
# The suite's 300 s per-test limit would cut a 10-minute soak short: allow its length plus
# start-up and the final measurement.
pytestmark = [pytest.mark.ros, pytest.mark.soak, pytest.mark.timeout(SOAK_S + 300)]

REPO = Path(__file__).resolve().parents[2]
VIDEO = REPO / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"
RSS_GROWTH_MB = 20.0


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    raise AssertionError(f"no VmRSS for {pid}")


def find_node(launch_pid, name):
    parents = {}
    for e in os.listdir("/proc"):
        if e.isdigit():
            try:
                with open(f"/proc/{e}/stat") as f:
                    parents[int(e)] = int(f.read().rsplit(")", 1)[1].split()[1])
                with open(f"/proc/{e}/cmdline", "rb") as f:
                    if f"__name:={name}".encode() not in f.read().split(b"\0"):
                        continue
            except OSError:
                continue
            p = int(e)
            while p in parents and p != launch_pid:
                p = parents.get(p, 0)
            if p == launch_pid:
                return int(e)
    return None


def small_copy(tmp_path):
    import cv2
    cap = cv2.VideoCapture(str(VIDEO))
    fps = cap.get(cv2.CAP_PROP_FPS) or 60.0
    out_path = tmp_path / "cam01_540x960.mp4"
    out = None
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        small = cv2.resize(frame, (frame.shape[1] // 2, frame.shape[0] // 2),
                           interpolation=cv2.INTER_AREA)
        if out is None:
            out = cv2.VideoWriter(str(out_path), cv2.VideoWriter_fourcc(*"mp4v"), fps,
                                  (small.shape[1], small.shape[0]))
        out.write(small)
    cap.release()
    assert out is not None, f"{VIDEO} gave no frames: run scripts/fetch_sample.py"
    out.release()
    return out_path


def test_soak_video_at_30_fps(roscore, rospy_node, tmp_path):
    from sensor_msgs.msg import JointState
    from std_msgs.msg import String
    rospy = rospy_node
    duration = SOAK_S
    assert VIDEO.exists(), f"{VIDEO} is missing: run scripts/fetch_sample.py (make setup)"
    warmup = min(30.0, duration / 6)
    window = min(60.0, (duration - warmup) / 3)
    video = small_copy(tmp_path)

    lock = threading.Lock()
    latency = []      # (receive monotonic, seconds from image stamp)
    statuses = []     # (monotonic, status dict)
    report = {}

    def on_angles(msg):
        lat = rospy.get_time() - msg.header.stamp.to_sec()
        with lock:
            latency.append((time.monotonic(), lat, bool(np.all(np.isfinite(msg.position)))))

    def on_status(msg):
        with lock:
            statuses.append((time.monotonic(), json.loads(msg.data)))

    def on_report(msg):
        report.update(json.loads(msg.data))

    subs = [rospy.Subscriber("/peppertrace/joint_angles", JointState, on_angles, queue_size=100),
            rospy.Subscriber("/skeletal_model/status", String, on_status, queue_size=10),
            rospy.Subscriber("/pepper_sim/report", String, on_report, queue_size=10)]
    sim = roslaunch(roscore, "pepper_sim.launch")
    skel = roslaunch(roscore, "skeletal_model.launch", f"video:={video}", "video_fps:=30",
                     "video_loop:=true", "start_enabled:=true")
    rss = []
    try:
        wait_until(lambda: latency, 120, "the first command")
        pid = find_node(skel.pid, "skeletal_model")
        assert pid, "skeletal_model node not found"
        t0 = time.monotonic()
        t_warm, t_end = t0 + warmup, t0 + duration
        while time.monotonic() < t_end:
            assert skel.poll() is None and sim.poll() is None, "a node died"
            if time.monotonic() >= t_warm:
                rss.append((time.monotonic(), rss_mb(pid)))
            time.sleep(1.0)
        rss.append((time.monotonic(), rss_mb(pid)))
    finally:
        for s in subs:
            s.unregister()
        out = stop(skel)
        stop(sim)

    with lock:
        lat = list(latency)
        st = list(statuses)

    def in_window(rows, a, b):
        return [r for r in rows if a <= r[0] < b]

    first = (t_warm, t_warm + window)
    last = (t_end - window, t_end)
    lat_first = np.array([r[1] for r in in_window(lat, *first)])
    lat_last = np.array([r[1] for r in in_window(lat, *last)])

    def counters(a, b):
        rows = in_window(st, a, b)
        s0, s1 = rows[0][1], rows[-1][1]
        recv = s1["received"] - s0["received"]
        return {"received": recv, "dropped": s1["dropped"] - s0["dropped"],
                "processed": s1["processed"] - s0["processed"],
                "drop_share": (s1["dropped"] - s0["dropped"]) / max(recv, 1),
                "backlog": max(r[1]["received"] - r[1]["processed"] - r[1]["dropped"]
                               for r in rows)}

    c_first, c_last = counters(*first), counters(*last)
    growth = rss[-1][1] - rss[0][1]
    numbers = {
        "duration_s": duration, "warmup_s": warmup, "window_s": window,
        "rss_mb_after_warmup": round(rss[0][1], 1), "rss_mb_end": round(rss[-1][1], 1),
        "rss_growth_mb": round(growth, 2), "rss_max_mb": round(max(r[1] for r in rss), 1),
        "latency_p50_ms_first": round(1000 * np.median(lat_first), 1),
        "latency_p95_ms_first": round(1000 * np.percentile(lat_first, 95), 1),
        "latency_p50_ms_last": round(1000 * np.median(lat_last), 1),
        "latency_p95_ms_last": round(1000 * np.percentile(lat_last, 95), 1),
        "commands_first": len(lat_first), "commands_last": len(lat_last),
        "first": c_first, "last": c_last, "pepper_sim": report,
    }
    print("SOAK", json.dumps(numbers))
    (tmp_path / "soak.json").write_text(json.dumps(numbers, indent=1))

    assert all(r[2] for r in lat), "a non-finite command"
    assert len(lat_first) > 10 and len(lat_last) > 10, numbers
    assert growth < RSS_GROWTH_MB, numbers
    # The backlog is a constant (frames seen before world mode was chosen, the frame queue).
    assert c_last["backlog"] <= c_first["backlog"] + 2, numbers
    assert c_last["drop_share"] <= c_first["drop_share"] + 0.15, numbers
    assert np.median(lat_last) <= 1.5 * np.median(lat_first) + 0.015, numbers
    assert report.get("refused", 0) == 0, numbers
    assert "Traceback" not in out, out[-3000:]
