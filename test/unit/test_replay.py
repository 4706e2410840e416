"""Replay helpers: the rule on lead-in and recorded commands, the topic plan, path confinement."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from peppertrace.core.pepper import (ARM_JOINTS, JOINT_LIMITS, LEFT_ARM_JOINTS, MAX_VELOCITY,
                                     REST_POSTURE, RIGHT_ARM_JOINTS)
from peppertrace.core.command_rule import RuleChecker, violations
from peppertrace.core.interfaces import InterfaceError
from peppertrace.core.pepper import COLLISION_ELBOW_ROLL, COLLISION_ELBOW_YAW
from peppertrace.core.replay import joint_states_to_arm_trajectories, replay_source, topic_plan
from peppertrace.core.replay_safety import ReplaySafety
from peppertrace.core.trajectory import minimum_jerk

VMAX_L = np.array([MAX_VELOCITY[j] for j in LEFT_ARM_JOINTS])
LO_L = np.array([JOINT_LIMITS[j][0] for j in LEFT_ARM_JOINTS])
HI_L = np.array([JOINT_LIMITS[j][1] for j in LEFT_ARM_JOINTS])


def test_min_jerk_ends_and_middle():
    q0, q1 = np.zeros(2), np.array([1.0, -2.0])
    assert np.allclose(minimum_jerk(q0, q1, 2.0, 0.0), q0)
    assert np.allclose(minimum_jerk(q0, q1, 2.0, 2.0), q1)
    assert np.allclose(minimum_jerk(q0, q1, 2.0, 1.0), (q0 + q1) / 2)
    assert np.allclose(minimum_jerk(q0, q1, 2.0, 5.0), q1)


def test_joint_states_become_one_trajectory_per_arm():
    names = list(ARM_JOINTS) + ["HeadYaw"]
    rest = [REST_POSTURE[j] for j in ARM_JOINTS] + [0.0]
    nan_right = list(rest)
    nan_right[7] = float("nan")
    samples = [(0.0, names, rest), (0.02, names, nan_right),
               (0.04, list(LEFT_ARM_JOINTS), rest[:5]), (0.06, ["HeadYaw"], [0.1])]
    traj = joint_states_to_arm_trajectories(samples)
    assert list(traj["left"][0]) == [0.0, 0.02, 0.04]
    assert list(traj["right"][0]) == [0.0]
    assert np.allclose(traj["right"][1][0], [REST_POSTURE[j] for j in RIGHT_ARM_JOINTS])
    assert joint_states_to_arm_trajectories([]) == {}


REST = dict(REST_POSTURE)
LEFT = list(LEFT_ARM_JOINTS)
poses = st.lists(st.floats(0, 1), min_size=5, max_size=5).map(
    lambda u: LO_L + np.array(u) * (HI_L - LO_L))
# Measured poses may be a little outside the limits (sensor noise, a robot pushed by hand).
measured = st.lists(st.floats(-0.05, 1.05), min_size=5, max_size=5).map(
    lambda u: LO_L + np.array(u) * (HI_L - LO_L))


def sent_lead_in(safety, times, steps, arm="left"):
    return [(res.points, t) for t, step in zip(times, steps) for res in [step[arm]]]


@settings(max_examples=80, deadline=None)
@given(measured, poses, st.sampled_from([0.1, 0.25, 0.5]), st.sampled_from([20.0, 50.0]))
def test_lead_in_keeps_the_rule_from_the_measured_pose(q_now, q_first, fraction, rate):
    pose = dict(REST, **dict(zip(LEFT, q_now)))
    safety = ReplaySafety(1.0, fraction, pose)
    times, steps = safety.lead_in({"left": q_first}, rate, 0.5)
    checker = RuleChecker(fraction, pose)
    for step in steps:
        res = step["left"]
        assert not res.refused
        assert checker.check(LEFT, res.points) == []
    # It ends at the first pose (clamped, also out of the collision zone), and the replay's
    # rule goes on from there.
    last = steps[-1]["left"].points[-1][0]
    assert violations(LEFT, [(last, 10.0)], 1.0) == []
    assert safety.rule.last == safety.lead_rule.last
    assert times[-1] >= 0.5


def test_lead_in_goes_round_the_collision_zone():
    pose = dict(REST, LElbowYaw=-0.5, LElbowRoll=-1.5)
    first = np.array([1.0, 0.3, -1.5, -1.3, 0.0])
    safety = ReplaySafety(1.0, 0.5, pose)
    times, steps = safety.lead_in({"left": first}, 50.0, 0.5)
    path = [steps[k]["left"].points[-1][0] for k in range(len(steps))]
    # The samples pass the zone's corner instead of cutting through it.
    assert any(abs(q[2] + COLLISION_ELBOW_YAW) < 1e-6 and abs(q[3] + COLLISION_ELBOW_ROLL) < 1e-6
               for q in path)
    checker = RuleChecker(0.5, pose)
    for step in steps:
        assert checker.check(LEFT, step["left"].points) == []
    np.testing.assert_allclose(path[-1], first)


def test_recorded_commands_are_retimed_and_the_replay_clock_waits():
    safety = ReplaySafety(0.5, 0.2, REST)
    jump = [REST[j] for j in LEFT]
    jump[0] -= 2.0
    res = safety.command("/l", LEFT, [(jump, 0.005)], t=1.0)
    need = 2.0 / (0.5 * 7.34)
    assert res.points[0][1] == pytest.approx(need, rel=1e-4)
    # The other arm's message at the same instant does not wait; later messages do.
    assert safety.delay_at(1.0) == 0.0
    assert safety.delay_at(1.01) == pytest.approx(need - 0.005, rel=1e-4)
    nan = list(jump)
    nan[2] = math.nan
    assert safety.command("/l", LEFT, [(nan, 0.1)], t=1.1).refused
    assert safety.command("/l", list(RIGHT_ARM_JOINTS), [(jump, 0.1)], t=1.2,
                          joints=LEFT_ARM_JOINTS).refused
    note = safety.summary(10.0)
    assert "1 of 3 robot commands" in note and "slower" in note and "2 command(s) on /l refused" in note
    assert ReplaySafety(0.5, 0.2, REST).summary(1.0) is None


def test_topic_plan_replays_robot_commands_only_through_the_rule():
    types = {"/l": "trajectory_msgs/JointTrajectory", "/raw": "trajectory_msgs/JointTrajectory",
             "/extra": "trajectory_msgs/JointTrajectory", "/gui/commands": "std_msgs/String",
             "/joint_states": "sensor_msgs/JointState", "/angles": "sensor_msgs/JointState",
             "/r": "std_msgs/String"}
    plan = topic_plan(types, {"left": "/l"}, {"/l", "/r", "/extra"}, {"/gui/commands"})
    assert plan["/l"] == ("arm", "left")
    assert plan["/extra"] == ("command", "")
    assert plan["/raw"][0] == "skip" and "replay.command_topics" in plan["/raw"][1]
    assert plan["/gui/commands"][0] == "skip" and "DELETE_DEMO" in plan["/gui/commands"][1]
    assert plan["/r"][0] == "skip" and "std_msgs/String" in plan["/r"][1]
    assert plan["/joint_states"][0] == "source" and plan["/angles"][0] == "publish"
    off = topic_plan(types, {}, {"/l"}, (), drive_arms=False)
    assert off["/l"][0] == "skip" and "no robot" in off["/l"][1]


def test_replay_reads_only_inside_data_dir_and_extra_roots(tmp_path):
    data, extra, other = tmp_path / "data", tmp_path / "offline", tmp_path / "elsewhere"
    for d in (data, extra, other):
        d.mkdir()
    (data / "link").symlink_to(other)
    assert replay_source(data, [], "demo/demo_1_x.bag") == (data / "demo/demo_1_x.bag").resolve()
    assert replay_source(data, [extra], str(extra / "a.bag")) == (extra / "a.bag").resolve()
    for bad in (str(other / "a.bag"), "/", str(data / "link" / "a.bag"), str(extra / "a.bag")):
        with pytest.raises(InterfaceError, match="replay.extra_roots"):
            replay_source(data, [], bad)
    with pytest.raises(InterfaceError, match="no such user"):
        replay_source(data, [], "~nosuchuser_pt/x.bag")
    with pytest.raises(InterfaceError):
        replay_source(data, [], "/" + "a" * 300 + ".bag")
    with pytest.raises(InterfaceError, match="outside"):
        replay_source(data, [extra], "../offline/a.bag")
