"""Crafted bags through the real recorder on the simulated Pepper (issue 11): every arm command
really sent obeys the one rule, and nothing from a bag acts on the recorder.

The bags ask for what a careless or hostile recording can: a 3.5 rad jump in 5 ms, fast
multi-point messages, time_from_start 0, NaN and inf, angles out of the limits and in the
elbow collision zone, a move that cuts the zone, a JointTrajectory on a topic the config does
not name (NaN inside), a DELETE_DEMO on /gui/commands and a fake recorder state. The test
judges only what it hears on the arm controller topics, with the rule's own checker.
"""
import json
import math
import time

import pytest
import rosbag

from helpers import output, roslaunch, stop, wait_until
from replay_bags import T0, trajectory
from system_watch import LEFT, RIGHT, Watch, connect_sim

from peppertrace.core.command_rule import RuleChecker
from peppertrace.core.pepper import LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS

pytestmark = pytest.mark.ros

RAW = "/pepper_dcm/LeftArm_controller/command_raw"
NAN, INF = math.nan, math.inf
P0_L = [1.0, 0.3, -1.0, -0.6, 0.0]
END_L = [1.2, 0.2, -1.0, -0.4, 0.3]
P0_R = [1.0, -0.3, 1.0, 0.6, 0.0]
END_R = [1.3, -0.2, 1.1, 0.5, -0.2]
# (bag time, [(positions, time_from_start)]) per arm.
CRAFTED_LEFT = [
    (0.0, [(P0_L, 0.05)]),
    (0.5, [([-2.5, 0.3, -1.0, -0.6, 0.0], 0.005)]),                     # 3.5 rad in 5 ms
    (1.0, [([-2.0, 0.3, -1.0, -0.6, 0.0], 0.01), ([-1.0, 0.3, -1.0, -0.6, 0.0], 0.02),
           ([0.0, 0.3, -1.0, -0.6, 0.0], 0.03)]),                        # fast multi-point
    (1.5, [([1.0, 0.3, -1.0, -0.6, 0.0], 0.0)]),                          # time_from_start 0
    (2.0, [([1.0, 0.3, -1.0, NAN, 0.0], 0.1)]),                           # NaN
    (2.2, [([1.0, 3.0, -1.0, -0.6, -5.0], 0.5)]),                         # out of the limits
    (2.8, [([1.0, 0.3, -1.5, -1.55, 0.0], 0.5)]),                         # into the zone
    (3.4, [([1.0, 0.3, -0.5, -1.5, 0.0], 0.3)]),                          # cuts the zone
    (3.6, [([INF, 0.3, -0.5, -1.5, 0.0], 0.3)]),                          # inf
    (4.0, [(END_L, 0.2)]),
]
CRAFTED_RIGHT = [
    (0.0, [(P0_R, 0.05)]),
    (0.5, [([-2.0, -0.3, 1.0, 0.6, 0.0], 0.001)]),
    (1.0, [([1.0, -0.3, 1.0, NAN, 0.0], 0.1)]),
    (1.5, [([1.0, -0.3, 1.0, 0.6, 0.0], 0.0), ([-1.0, -0.3, 1.0, 0.6, 0.0], 0.01)]),
    (2.0, [(END_R, 0.2)]),
]


def write_crafted(data):
    import rospy
    from std_msgs.msg import String
    demo = data / "crafted"
    demo.mkdir(parents=True)
    with rosbag.Bag(str(demo / "demo_1_pepper_dcm_LeftArm_controller_command.bag"), "w") as bag:
        for t, points in CRAFTED_LEFT:
            bag.write(LEFT, trajectory(LEFT_ARM_JOINTS, points, t), rospy.Time.from_sec(T0 + t))
    with rosbag.Bag(str(demo / "demo_1_pepper_dcm_RightArm_controller_command.bag"), "w") as bag:
        for t, points in CRAFTED_RIGHT:
            bag.write(RIGHT, trajectory(RIGHT_ARM_JOINTS, points, t), rospy.Time.from_sec(T0 + t))
    with rosbag.Bag(str(demo / "demo_1_other.bag"), "w") as bag:
        bag.write(RAW, trajectory(LEFT_ARM_JOINTS, [([NAN, 0, 0, 0, 0], 0.0)], 0.3),
                  rospy.Time.from_sec(T0 + 0.3))
        bag.write("/gui/commands", String(data="DELETE_DEMO,victim"), rospy.Time.from_sec(T0 + 0.2))
        bag.write("/gui/commands", String(data="RENAME_DEMO,victim,gone"),
                  rospy.Time.from_sec(T0 + 0.4))
        bag.write("/peppertrace/state", String(data=json.dumps({"states": ["Fake_State"]})),
                  rospy.Time.from_sec(T0 + 0.1))
    victim = data / "victim"
    victim.mkdir()
    with rosbag.Bag(str(victim / "demo_1_x.bag"), "w") as bag:
        bag.write("/x", String(data="keep me"), rospy.Time.from_sec(T0))
    outside = data.parent / "outside"
    outside.mkdir()
    with rosbag.Bag(str(outside / "demo_1_x.bag"), "w") as bag:
        bag.write("/x", String(data="not for replay"), rospy.Time.from_sec(T0))
    return outside / "demo_1_x.bag"


def test_crafted_bags_send_only_commands_that_obey_the_rule(roscore, rospy_node, tmp_path):
    from std_msgs.msg import String
    from trajectory_msgs.msg import JointTrajectory
    data = tmp_path / "data"
    outside = write_crafted(data)
    watch = Watch(rospy_node)
    raw = []
    raw_sub = rospy_node.Subscriber(RAW, JointTrajectory, raw.append, queue_size=50)
    rec = roslaunch(roscore, "demonstration_recorder.launch", f"data_dir:={data}")
    try:
        connect_sim(watch, rec)
        wait_until(lambda: len(watch.arm_positions()) > 0, 30, "pepper_sim's /joint_states")
        t_out = time.monotonic()
        watch.send(f"START_REPLAY,{outside}")
        wait_until(lambda: any("replay.extra_roots" in line for line in watch.logs(t_out)), 30,
                   "the refusal of a bag outside the data directory")
        assert not watch.in_state("Player_Replaying")

        t_start = time.monotonic()
        pose = dict(zip(LEFT_ARM_JOINTS + RIGHT_ARM_JOINTS, watch.arm_positions()[-1]))
        watch.send("START_REPLAY,crafted")
        watch.wait_state("Player_Replaying", 30)
        watch.wait_state("Player_Stopped", 60)
        time.sleep(0.5)
        logs = watch.logs(t_start)
        sent = {arm: watch.get(arm, t_start) for arm in (LEFT, RIGHT)}
        states = [m.data for m in watch.get("/peppertrace/state", t_start)]
        report = json.loads(rospy_node.wait_for_message("/pepper_sim/report", String,
                                                        timeout=10).data)
    finally:
        raw_sub.unregister()
        watch.close()
        out = stop(rec)
    assert "Traceback" not in out, out[-3000:]

    # Every command really sent obeys the rule from the measured pose on (lead-in included).
    checker = RuleChecker(1.0, pose)
    for arm, joints in ((LEFT, LEFT_ARM_JOINTS), (RIGHT, RIGHT_ARM_JOINTS)):
        assert len(sent[arm]) > 10, (arm, len(sent[arm]), output(rec)[-3000:])
        for msg in sent[arm]:
            assert list(msg.joint_names) == list(joints)
            checker.check(msg.joint_names,
                          [(p.positions, p.time_from_start.to_sec()) for p in msg.points])
    assert checker.found == [], [str(v) for v in checker.found[:10]]
    # Nothing dropped but the refused (NaN/inf) messages: each arm ends at the recording's end.
    assert [checker.last[j] for j in LEFT_ARM_JOINTS] == pytest.approx(END_L)
    assert [checker.last[j] for j in RIGHT_ARM_JOINTS] == pytest.approx(END_R)
    # The move that would cut the collision zone went round its corner (a two-point message).
    assert any(len(m.points) == 2 for m in sent[LEFT])
    # The simulated Pepper had nothing to clamp or refuse.
    assert report["clamped"] == 0 and report["collision_clamped"] == 0, report
    assert report["refused"] == 0, report

    # Nothing from the bag acted on the recorder or went out raw.
    assert raw == []
    assert not any("Fake_State" in s for s in states)
    assert (data / "victim" / "demo_1_x.bag").is_file()
    assert not (data / "gone").exists()
    skipped = [line for line in logs if "not replaying" in line]
    assert skipped and RAW in skipped[0] and "/gui/commands" in skipped[0], logs
    assert "/peppertrace/state" in skipped[0]
    # Said once, with how much slower, and what was refused.
    slower = [line for line in logs if "slower" in line]
    assert len(slower) == 1 and "refused" in slower[0], logs
    print(slower[0])
