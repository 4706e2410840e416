"""End to end against the simulated Pepper (issue 6) and the `make demo` report (issue 8).

The real system runs through launch/demo.launch: the video driver plays one second of the
sample video of a real person (looped), the skeletal model runs MediaPipe on it, the
demonstration recorder is driven by the demo_script node: CONNECT,sim, demonstrate, record,
stop, replay the recording, disconnect. This test listens on the topics itself, so the
tracking error it checks is computed independently of peppertrace.showcase.report.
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
from peppertrace.core.pepper import (LEFT_ARM_JOINTS, MAX_VELOCITY, RIGHT_ARM_JOINTS,
                                     joint_limits)
from peppertrace.core import skeletal_config
from peppertrace.core.recorder_config import load as load_recorder_config
from peppertrace.core.command_rule import RuleChecker
from peppertrace.core.tracking import error_stats_deg, ideal_reference
from peppertrace.ros.bag_info import message_count

pytestmark = pytest.mark.ros
VIDEO = REPO / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"
ARMS = {"left": ("/pepper_dcm/LeftArm_controller/command", LEFT_ARM_JOINTS),
        "right": ("/pepper_dcm/RightArm_controller/command", RIGHT_ARM_JOINTS)}
# RMS bound (degrees) of /joint_states against the commands the replay sent. The simulated
# arm follows each command within its 20 ms step, at up to the joint's maximum speed; the
# commands keep to it (the replay's speed rule), so a correct replay measures 0.5-3 deg here,
# on a busy machine too (this test's receive times jitter by some ms). Peers report 2.3-7 deg
# mean command-vs-measured error on real robots. A replay that drives the wrong joint,
# mirrors an arm or runs late is off by tens of degrees.
MAX_RMS_DEG = 8.0
SKELETAL_SPEED_FRACTION = skeletal_config.load(
    REPO / "config" / "skeletal_model.yaml")["speed_fraction"]
REPLAY_SPEED_FRACTION = load_recorder_config(
    REPO / "config" / "demonstration_recorder.yaml")["replay"]["speed_fraction"]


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
    reach = {arm: [] for arm in ARMS}
    angle_stamps, feed_stamps = set(), set()
    for b in bags:
        with rosbag.Bag(str(b)) as bag:
            for topic, msg, t in bag.read_messages():
                for arm, (name, joints) in ARMS.items():
                    if topic == name:
                        tfs, q = arm_command(msg, joints)
                        recorded[arm].append((t.to_sec(), q))
                        reach[arm].append(tfs)
                if topic == "/peppertrace/joint_angles":
                    angle_stamps.add(msg.header.stamp.to_nsec())
                    for name, v in zip(msg.name, msg.position):
                        lo, hi = joint_limits(name)
                        assert math.isfinite(v) and lo <= v <= hi
                if topic == "/mediapipe/image_feed":
                    feed_stamps.add(msg.header.stamp.to_nsec())
    assert all(len(recorded[a]) >= 5 for a in ARMS), {a: len(v) for a, v in recorded.items()}
    assert feed_stamps and len(feed_stamps & angle_stamps) >= len(feed_stamps) // 2
    # Each command leaves the arm the time its move needs at the configured half speed, so a
    # late frame after a processing stall never asks for more than the arm can do.
    for arm, (_, joints) in ARMS.items():
        vmax = np.array([MAX_VELOCITY[j] for j in joints]) * SKELETAL_SPEED_FRACTION
        q = np.array([r[1] for r in recorded[arm]])
        need = (np.abs(np.diff(q, axis=0)) / vmax).max(axis=1)
        assert np.all(np.array(reach[arm][1:]) >= need - 1e-6)

    # The replay: it sends the recorded commands, and /joint_states follows them.
    start, end = replay_window(listener.got["state"])
    assert start is not None and end is not None, "no complete replay seen on /peppertrace/state"
    errors = {}
    measured, vs_sent, vs_recorded = [], [], []
    for arm, (_, joints) in ARMS.items():
        sent = [(t, *arm_command(m, joints)) for t, m in listener.got[arm] if start <= t <= end]
        rec = recorded[arm]
        n = len(rec)
        assert len(sent) >= n, f"the replay sent {len(sent)} {arm} commands, recorded {n}"
        # After the lead-in, the replay sends the recorded poses; the command rule may only
        # take more time for a step that asks for more than replay.speed_fraction of the
        # joints' maximum speed (a processing stall in the skeletal model makes such steps).
        replayed = sent[-n:]
        got = np.array([c[2] for c in replayed])
        expected = np.array([q for _, q in rec])
        assert np.allclose(got, expected, atol=1e-9), np.degrees(np.abs(got - expected)).max()
        checker = RuleChecker(REPLAY_SPEED_FRACTION, dict(zip(joints, sent[0][2])))
        for t, m in listener.got[arm]:
            if start <= t <= end:
                checker.check(m.joint_names, [(p.positions, p.time_from_start.to_sec())
                                              for p in m.points])
        assert checker.found == [], [str(v) for v in checker.found[:5]]
        first_due = replayed[0][0] + replayed[0][1]
        states = []
        for t, m in listener.got["joint_states"]:
            if first_due <= t <= end:
                index = {nm: i for i, nm in enumerate(m.name)}
                states.append((m.header.stamp.to_sec(), [m.position[index[j]] for j in joints]))
        assert len(states) > 20
        times = [s[0] for s in states]
        measured.append(np.array([s[1] for s in states]))
        vs_sent.append(ideal_reference([c[0] for c in sent], [c[1] for c in sent],
                                       [c[2] for c in sent], times))
        wanted = sent[:-n] + [(c[0], c[1], q) for c, (_, q) in zip(replayed, rec)]
        vs_recorded.append(ideal_reference([w[0] for w in wanted], [w[1] for w in wanted],
                                           [w[2] for w in wanted], times))
        errors[arm] = error_stats_deg(measured[-1], vs_sent[-1])
        # The same commands a second late are far off: the comparison can fail.
        errors[arm + "_1s_late"] = error_stats_deg(measured[-1], ideal_reference(
            [c[0] + 1.0 for c in sent], [c[1] for c in sent], [c[2] for c in sent], times))
    flat = np.concatenate([m.ravel() for m in measured])
    total = error_stats_deg(flat, np.concatenate([r.ravel() for r in vs_sent]))
    raw = error_stats_deg(flat, np.concatenate([r.ravel() for r in vs_recorded]))
    print(f"replay tracking error: RMS {total['rms']:.2f} deg (p95 {total['p95']:.2f}, max "
          f"{total['max']:.1f}) against the replayed commands, RMS {raw['rms']:.2f} deg against "
          f"the recorded ones before the speed rule; {total['samples']} joint samples; "
          f"{json.dumps(errors)}")
    assert total["rms"] < MAX_RMS_DEG, errors
    late = math.sqrt(np.mean([errors[a + "_1s_late"]["rms"] ** 2 for a in ARMS]))
    assert late > 1.5 * total["rms"], errors

    # The simulated robot refused and clamped nothing, during demonstration or replay.
    assert listener.got["report"], "no /pepper_sim/report"
    report = json.loads(listener.got["report"][-1][1].data)
    assert report["refused"] == 0 and report["clamped"] == 0, report


def receipt_times(bag_path):
    with rosbag.Bag(str(bag_path)) as bag:
        return [t.to_sec() for _, _, t in bag.read_messages()]


def assert_commands_grouped_by_frame(parts, angles_bag):
    """The report's grouping of the parts' messages into commands, against the frames they
    came from: the skeletal model sends one /peppertrace/joint_angles message per command,
    stamped with its camera frame. Compared where every bag was recording, a margin inside."""
    from peppertrace.core.quality import command_times
    from peppertrace.ros.gesture_source import motion_of_paths
    times = [receipt_times(b) for b in [*parts, angles_bag]]
    windows = [(t[0], t[-1]) for t in times]
    lo, hi = max(w[0] for w in windows) + 0.1, min(w[1] for w in windows) - 0.1
    frames = [t for t in times[-1] if lo <= t <= hi]
    assert len(frames) >= 5, windows     # the recorders' starts ate most of the recording
    motion, _ = motion_of_paths(parts)
    start = min(w[0] for w in windows[:-1])     # the motion's times count from its first
    commands = [t for t in command_times(motion.tracks) + start if lo <= t <= hi]
    # A command at either edge can fall on the other side of it in the other stream.
    assert abs(len(commands) - len(frames)) <= 2, (len(commands), len(frames))


@pytest.mark.parametrize("robot", ["sim", "naoqi"])
def test_quick_demo_writes_a_complete_report(tmp_path, robot):
    """`python -m peppertrace.showcase.run --quick`: its own roscore, every summary key, the PNGs;
    with --robot naoqi the same run through the NAOqi face and the naoqi robot handler."""
    assert VIDEO.exists(), "run 'make setup' (scripts/fetch_sample.py) for the sample video"
    out = tmp_path / "report"
    env = node_env(dict(os.environ))
    for k in [k for k in env if k.startswith("ROS_") and k != "ROS_PACKAGE_PATH"]:
        env.pop(k)
    env["PYTHONPATH"] = str(REPO / "src")
    log = tmp_path / "demo.log"
    with open(log, "w") as f:
        proc = subprocess.run([sys.executable, "-m", "peppertrace.showcase.run", "--quick", "--headless",
                               "--out", str(out), "--robot", robot], env=env, stdout=f,
                              stderr=subprocess.STDOUT,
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
    for png in ("angles.png", "contact_sheet.png", "quality.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", png
    # The recording's quality figures, as `peppertrace report` gives them.
    quality = json.loads((out / "quality.json").read_text())
    assert summary["quality"]["duration_s"] == quality["duration_s"] > 0
    assert 0 < quality["tracked_share"] <= 1
    # The live commands carry stamp 0 (pepper_dcm: start now), so the report groups the parts'
    # messages (arms, head, hands) by time. Every part's bag is a `rosbag record` of its own,
    # and each starts once it is connected: under load up to half a second apart, so the
    # recording holds more commands than its busiest part (some of its first commands have
    # only the parts that were connected early).
    parts = [out / b for b in summary["recording_bags"] if "_controller_command" in b]
    counts = [message_count(b) for b in parts]
    assert len(counts) >= 2 and max(counts) <= quality["commands"] <= sum(counts), counts
    angles = [out / b for b in summary["recording_bags"] if "joint_angles" in b]
    assert len(angles) == 1, summary["recording_bags"]
    assert_commands_grouped_by_frame(parts, angles[0])
    bags = [out / b for b in summary["recording_bags"]]
    assert bags and all(b.is_file() and b.suffix == ".bag" for b in bags)
    assert (out / "logs").is_dir() and (out / "run.bag").is_file()
    assert summary["robot"] == robot
    # Beside MediaPipe alone on the same frames, and each node's CPU from /proc.
    perf = summary["performance"]
    alone = perf["mediapipe_alone"]
    assert alone["rate"] == 30 and 0 < alone["fps"] <= 30 and alone["frames_done"] > 0
    assert perf["imitation"]["fps_ratio"] > 0
    assert perf["imitation"]["latency_p95_result"] in ("MET", "MISSED")
    for node in ("video_driver", "skeletal_model", "recorder"):
        assert perf["cpu"][node]["percent_core"] >= 0, perf["cpu"]
    assert perf["cpu"]["window"] == "demonstrating"
    if robot == "naoqi":   # ALMotion moved the face's arm, then DISCONNECT restored it
        face = summary["naoqi_face"]
        assert face["accepted"] > summary["commands_published"]
        assert face["life"] == "solitary" and face["awake"] is True and face["awareness"]
