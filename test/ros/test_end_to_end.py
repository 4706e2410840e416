"""End to end against the simulated Pepper (issue 6) and the `make demo` report (issue 8).

The real system runs through launch/demo.launch: the video driver plays one second of the
sample video of a real person (looped), the skeletal model runs MediaPipe on it, the
demonstration recorder is driven by the demo_script node: CONNECT,sim, demonstrate, record,
stop, replay the recording, disconnect. This test listens on the topics itself, so the
tracking error it checks is computed independently of peppertrace.demo_report.
"""
import json
import math
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import rosbag

from helpers import REPO, node_env, roslaunch, stop
from peppertrace.core.pepper import ARM_JOINTS, JOINT_LIMITS, LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS
from peppertrace.core.tracking import error_stats_deg, ideal_reference

pytestmark = pytest.mark.ros
VIDEO = REPO / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"
ARMS = {"left": ("/pepper_dcm/LeftArm_controller/command", LEFT_ARM_JOINTS),
        "right": ("/pepper_dcm/RightArm_controller/command", RIGHT_ARM_JOINTS)}
# RMS bound (degrees) of /joint_states against the recorded commands during the replay.
# The simulated arm follows each command within its 20 ms step at up to the joint's maximum
# speed, and the skeletal model's safety stage keeps commands at half of that: a correct
# replay measures 0.5-4 deg here, on a busy machine too (the receive times of this test's
# subscriber jitter by some ms). Peers report 2.3-7 deg mean command-vs-measured error on
# real robots. A replay that sends the wrong joint or mirrors an arm is off by tens of degrees.
MAX_RMS_DEG = 8.0


class Listener:
    """Every message of the topics with its receive time (rospy's wall clock)."""

    def __init__(self, rospy):
        from sensor_msgs.msg import JointState
        from std_msgs.msg import String
        from trajectory_msgs.msg import JointTrajectory
        self.rospy = rospy
        self.lock = threading.Lock()
        self.got = {"left": [], "right": [], "joint_states": [], "state": [], "report": []}
        self.subs = [
            rospy.Subscriber(ARMS["left"][0], JointTrajectory, self._on, "left", queue_size=200),
            rospy.Subscriber(ARMS["right"][0], JointTrajectory, self._on, "right", queue_size=200),
            rospy.Subscriber("/joint_states", JointState, self._on, "joint_states", queue_size=200),
            rospy.Subscriber("/peppertrace/state", String, self._on, "state", queue_size=50),
            rospy.Subscriber("/pepper_sim/report", String, self._on, "report", queue_size=50),
        ]

    def _on(self, msg, key):
        with self.lock:
            self.got[key].append((self.rospy.get_time(), msg))

    def close(self):
        for s in self.subs:
            s.unregister()


def replay_window(states):
    start = end = None
    for t, msg in states:
        active = json.loads(msg.data)["states"]
        if "Player_Replaying" in active and start is None:
            start = t
        elif start is not None and "Player_Stopped" in active:
            end = t
            break
    return start, end


def arm_command(msg, joints):
    index = {n: i for i, n in enumerate(msg.joint_names)}
    p = msg.points[-1]
    return p.time_from_start.to_sec(), [p.positions[index[j]] for j in joints]


def test_demonstrate_record_and_replay_on_the_simulated_pepper(rospy_node, roscore, tmp_path):
    assert VIDEO.exists(), "run 'make setup' (scripts/fetch_sample.py) for the sample video"
    rospy = rospy_node
    listener = Listener(rospy)
    data, result = tmp_path / "data", tmp_path / "result.json"
    proc = roslaunch(roscore, "demo.launch", f"video:={VIDEO}", "video_max_frames:=60",
                     "record_s:=2", f"data_dir:={data}", f"result:={result}")
    try:
        proc.wait(120)
    finally:
        out = stop(proc)
        time.sleep(0.2)
        listener.close()
    assert result.exists(), out[-3000:]
    outcome = json.loads(result.read_text())
    assert outcome["ok"], outcome["message"] + "\n" + out[-3000:]
    assert outcome["recording"] == "demo/demo_1"

    # The recording: commands made from the video, each feed frame stamped like its command.
    bags = [Path(p) for p in outcome["recording_paths"]]
    assert {b.name for b in bags} >= {"demo_1_pepper_dcm_LeftArm_controller_command.bag",
                                      "demo_1_peppertrace_joint_angles.bag",
                                      "demo_1_mediapipe_image_feed.bag",
                                      "demo_1_joint_states.bag"}
    recorded = {arm: [] for arm in ARMS}
    angle_stamps, feed_stamps = set(), set()
    for b in bags:
        with rosbag.Bag(str(b)) as bag:
            for topic, msg, _ in bag.read_messages():
                for arm, (name, joints) in ARMS.items():
                    if topic == name:
                        recorded[arm].append(arm_command(msg, joints)[1])
                if topic == "/peppertrace/joint_angles":
                    angle_stamps.add(msg.header.stamp.to_nsec())
                    for name, v in zip(msg.name, msg.position):
                        lo, hi = JOINT_LIMITS[name]
                        assert math.isfinite(v) and lo <= v <= hi
                if topic == "/mediapipe/image_feed":
                    feed_stamps.add(msg.header.stamp.to_nsec())
    assert all(len(recorded[a]) >= 5 for a in ARMS), {a: len(v) for a, v in recorded.items()}
    assert feed_stamps and len(feed_stamps & angle_stamps) >= len(feed_stamps) // 2

    # The replay: /joint_states follows the recorded commands.
    start, end = replay_window(listener.got["state"])
    assert start is not None and end is not None, "no complete replay seen on /peppertrace/state"
    errors = {}
    measured, reference = [], []
    for arm, (_, joints) in ARMS.items():
        sent = [(t, *arm_command(m, joints)) for t, m in listener.got[arm] if start <= t <= end]
        n = len(recorded[arm])
        assert len(sent) >= n, f"the replay sent {len(sent)} {arm} commands, recorded {n}"
        # After the lead-in, the replay sends the recording itself at its recorded pace.
        replayed = sent[-n:]
        wanted = sent[:-n] + [(t, tfs, q) for (t, tfs, _), q in zip(replayed, recorded[arm])]
        first_due = replayed[0][0] + replayed[0][1]
        cols = [ARM_JOINTS.index(j) for j in joints]
        states = []
        for t, m in listener.got["joint_states"]:
            if first_due <= t <= end:
                index = {nm: i for i, nm in enumerate(m.name)}
                states.append((m.header.stamp.to_sec(), [m.position[index[j]] for j in joints]))
        assert len(states) > 20
        ref = ideal_reference([w[0] for w in wanted], [w[1] for w in wanted],
                              [w[2] for w in wanted], [s[0] for s in states])
        measured.append(np.array([s[1] for s in states]))
        reference.append(ref)
        errors[arm] = error_stats_deg(measured[-1], ref)
        # The same joints a second late would be far off: the comparison can fail.
        late = ideal_reference([w[0] + 1.0 for w in wanted], [w[1] for w in wanted],
                               [w[2] for w in wanted], [s[0] for s in states])
        errors[arm + "_1s_late"] = error_stats_deg(measured[-1], late)
    total = error_stats_deg(np.concatenate([m.ravel() for m in measured]),
                            np.concatenate([r.ravel() for r in reference]))
    print(f"replay tracking error vs the recorded commands: RMS {total['rms']:.2f} deg, "
          f"p95 {total['p95']:.2f} deg, max {total['max']:.1f} deg over {total['samples']} "
          f"joint samples; per arm {json.dumps(errors)}")
    assert total["rms"] < MAX_RMS_DEG, errors
    # The recording moves enough for the comparison to mean something: the same commands a
    # second late are clearly further off.
    late = math.sqrt(np.mean([errors[a + "_1s_late"]["rms"] ** 2 for a in ARMS]))
    assert late > 2 * total["rms"], errors

    # The simulated robot refused and clamped nothing, during demonstration or replay.
    assert listener.got["report"], "no /pepper_sim/report"
    report = json.loads(listener.got["report"][-1][1].data)
    assert report["refused"] == 0 and report["clamped"] == 0, report


def test_quick_demo_writes_a_complete_report(tmp_path):
    """`python -m peppertrace.demo --quick`: its own roscore, every summary key, the PNGs."""
    assert VIDEO.exists(), "run 'make setup' (scripts/fetch_sample.py) for the sample video"
    out = tmp_path / "report"
    env = node_env(dict(os.environ))
    for k in [k for k in env if k.startswith("ROS_") and k != "ROS_PACKAGE_PATH"]:
        env.pop(k)
    env["PYTHONPATH"] = str(REPO / "src")
    log = tmp_path / "demo.log"
    with open(log, "w") as f:
        proc = subprocess.run([sys.executable, "-m", "peppertrace.demo", "--quick", "--headless",
                               "--out", str(out)], env=env, stdout=f, stderr=subprocess.STDOUT,
                              timeout=150, cwd=REPO)
    text = log.read_text()
    assert proc.returncode == 0, text[-3000:]
    assert text.strip().splitlines()[-1] == str(out / "summary.json")
    summary = json.loads((out / "summary.json").read_text())
    for key in ("frames", "tracked_frames", "fps", "latency_ms_p50", "latency_ms_p95",
                "commands_published", "commands_clamped", "commands_refused",
                "replay_tracking_error_deg"):
        assert isinstance(summary.get(key), (int, float)) and math.isfinite(summary[key]), key
    assert summary["tracked_frames"] > 0 and summary["commands_published"] > 0
    assert summary["commands_refused"] == 0 and summary["commands_clamped"] == 0
    assert summary["latency_ms_p50"] <= summary["latency_ms_p95"]
    for png in ("angles.png", "contact_sheet.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", png
    bags = [out / b for b in summary["recording_bags"]]
    assert bags and all(b.is_file() and b.suffix == ".bag" for b in bags)
    assert (out / "logs").is_dir() and (out / "run.bag").is_file()
