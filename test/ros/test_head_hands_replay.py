"""Crafted head and hand commands (issue 16 item 2) through the real recorder's replay onto
the simulated Pepper: what really reaches the head and hand controller topics obeys the one
rule (limits, speeds, the head pitch table), /joint_states stays inside them, and pepper_sim
itself clamps and refuses what is sent to it raw.

The bags ask for too-fast moves, angles out of the limits, a raised head turned past 91.4 deg
(allowed straight ahead, not turned), a turn whose straight line leaves the pitch table, NaN
and inf. The test judges only what it hears on the topics, with the rule's own checker.
"""
import json
import math
import threading
import time

import pytest
import rosbag
from helpers import roslaunch, stop, wait_until
from replay_bags import T0, trajectory
from system_watch import Watch, connect_sim

from peppertrace.core import head_limits, topics
from peppertrace.core.command_rule import RuleChecker
from peppertrace.core.pepper import JOINT_GROUPS, joint_limits

pytestmark = pytest.mark.ros
NAN, INF = math.nan, math.inf
HEAD, LHAND, RHAND = topics.HEAD_COMMAND, topics.LEFT_HAND_COMMAND, topics.RIGHT_HAND_COMMAND
JOINTS = {HEAD: ("HeadYaw", "HeadPitch"), LHAND: ("LHand",), RHAND: ("RHand",)}
END = {HEAD: [2.0, 0.235], LHAND: [0.7], RHAND: [0.3]}
CRAFTED = {
    HEAD: [
        (0.0, [([0.0, 0.0], 0.05)]),
        (0.5, [([1.9, 0.40], 0.005)]),         # too fast, and raised too high for the turn
        (1.0, [([NAN, 0.0], 0.1)]),
        (1.5, [([3.0, -1.0], 0.3)]),           # beyond both limits
        (2.0, [([0.5, 0.44], 0.2)]),
        (2.6, [(END[HEAD], 0.5)]),             # the straight line leaves the table at 91.4 deg
    ],
    LHAND: [(0.0, [([0.5], 0.05)]), (0.5, [([1.0], 0.001)]), (1.0, [([-0.5], 0.2)]),
            (1.5, [([INF], 0.1)]), (2.0, [(END[LHAND], 0.3)])],
    RHAND: [(0.0, [([0.5], 0.05)]), (0.7, [([0.0], 0.0)]), (1.2, [(END[RHAND], 0.4)])],
}


class Heard:
    def __init__(self, rospy):
        from trajectory_msgs.msg import JointTrajectory
        self.lock = threading.Lock()
        self.msgs = {t: [] for t in JOINTS}
        self.subs = [rospy.Subscriber(t, JointTrajectory, self._cb, callback_args=t,
                                      queue_size=500) for t in JOINTS]

    def _cb(self, msg, topic):
        with self.lock:
            self.msgs[topic].append(msg)

    def close(self):
        for sub in self.subs:
            sub.unregister()


def write_bags(data):
    import rospy
    demo = data / "heads"
    demo.mkdir(parents=True)
    for topic, rows in CRAFTED.items():
        name = "demo_1_" + topic.strip("/").replace("/", "_") + ".bag"
        with rosbag.Bag(str(demo / name), "w") as bag:
            for t, points in rows:
                bag.write(topic, trajectory(JOINTS[topic], points, t), rospy.Time.from_sec(T0 + t))


def head_and_hands(msg):
    named = dict(zip(msg.name, msg.position))
    return {n: named[n] for n in ("HeadYaw", "HeadPitch", "LHand", "RHand") if n in named}


def assert_safe_states(states):
    assert states
    for q in states:
        for n, v in q.items():
            lo, hi = joint_limits(n)
            assert lo - 1e-9 <= v <= hi + 1e-9, (n, v)
        assert head_limits.inside(q["HeadYaw"], q["HeadPitch"], 1e-6), q


def test_replayed_head_and_hands_obey_the_rule_and_pepper_sim_clamps_raw_ones(
        roscore, rospy_node, tmp_path):
    from std_msgs.msg import String
    from trajectory_msgs.msg import JointTrajectory
    data = tmp_path / "data"
    write_bags(data)
    watch = Watch(rospy_node)
    heard = Heard(rospy_node)
    rec = roslaunch(roscore, "demonstration_recorder.launch", f"data_dir:={data}")
    try:
        connect_sim(watch, rec)
        wait_until(lambda: any("HeadYaw" in m.name for m in watch.get("/joint_states")), 30,
                   "pepper_sim's /joint_states with the head")
        pose = head_and_hands(watch.get("/joint_states")[-1])
        t_start = time.monotonic()
        watch.send("START_REPLAY,heads")
        watch.wait_state("Player_Replaying", 30)
        watch.wait_state("Player_Stopped", 60)
        time.sleep(0.5)
        states = [head_and_hands(m) for m in watch.get("/joint_states", t_start)]
        report = json.loads(rospy_node.wait_for_message(topics.SIM_REPORT, String,
                                                        timeout=10).data)
        with heard.lock:
            sent = {t: list(m) for t, m in heard.msgs.items()}
        logs = watch.logs(t_start)

        # Raw, past the rule: pepper_sim itself clamps (the pitch table too) and refuses NaN.
        raw = {t: rospy_node.Publisher(t, JointTrajectory, queue_size=10) for t in JOINTS}
        for pub in raw.values():
            wait_until(lambda p=pub: p.get_num_connections() > 0, 10, "pepper_sim subscribed")
        t_raw = time.monotonic()
        raw[HEAD].publish(trajectory(JOINTS[HEAD], [([1.9, 0.42], 1.0)], 0.0))
        raw[LHAND].publish(trajectory(["LHand"], [([1.5], 0.5)], 0.0))
        raw[RHAND].publish(trajectory(["RHand"], [([NAN], 0.5)], 0.0))
        raw[HEAD].publish(trajectory(["HipPitch"], [([0.2], 0.5)], 0.0))

        def raw_report():
            got = json.loads(rospy_node.wait_for_message(topics.SIM_REPORT, String,
                                                         timeout=10).data)
            return got if got["refused"] >= report["refused"] + 2 else None
        wait_until(raw_report, 20, "pepper_sim's report of the raw commands")
        after = raw_report()
        wait_until(lambda: abs(head_and_hands(watch.get("/joint_states")[-1])["HeadYaw"] - 1.9)
                   < 1e-3, 20, "the head turned")
        raw_states = [head_and_hands(m) for m in watch.get("/joint_states", t_raw)]
    finally:
        heard.close()
        watch.close()
        out = stop(rec)
    assert "Traceback" not in out, out[-3000:]

    checker = RuleChecker(1.0, pose)
    for topic, joints in JOINTS.items():
        assert sent[topic], (topic, logs)
        for msg in sent[topic]:
            assert tuple(msg.joint_names) == joints
            checker.check(msg.joint_names,
                          [(p.positions, p.time_from_start.to_sec()) for p in msg.points])
        # Nothing dropped but the refused (NaN/inf) messages: each part ends where the bag does.
        assert [checker.last[j] for j in joints] == pytest.approx(END[topic])
    assert checker.found == [], [str(v) for v in checker.found[:10]]
    # The turn that would leave the pitch table went through a waypoint at 91.4 deg.
    assert any(len(m.points) == 2 for m in sent[HEAD])
    assert_safe_states(states)
    assert report["clamped"] == 0 and report["head_clamped"] == 0 and report["refused"] == 0
    assert any("refused" in line and HEAD in line for line in logs), logs

    assert after["head_clamped"] >= report["head_clamped"] + 1
    assert after["clamped"] >= report["clamped"] + 1
    assert_safe_states(raw_states)
    assert raw_states[-1]["HeadPitch"] == pytest.approx(math.radians(13.5), abs=1e-6)
    assert raw_states[-1]["LHand"] == pytest.approx(0.98)
    assert set(JOINT_GROUPS) >= {"head", "left_hand", "right_hand"}
