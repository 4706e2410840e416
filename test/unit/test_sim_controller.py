"""The simulated arm controllers: validation, replacement, interpolation, speed and limits."""
import math

import numpy as np
import pytest

from peppertrace.core.pepper import (ARM_JOINTS, JOINT_LIMITS, LEFT_ARM_JOINTS, MAX_VELOCITY,
                                     REST_POSTURE)
from peppertrace.core.sim_controller import SimController, TrajectoryRejected, validate_trajectory

DT = 0.02
I = {n: i for i, n in enumerate(ARM_JOINTS)}


def run(ctl, t0, t1):
    """Step at 50 Hz from t0 to t1 (inclusive); return times and positions."""
    times, out = [], []
    for k in range(int(round((t1 - t0) / DT)) + 1):
        t = t0 + k * DT
        pos, _ = ctl.step(t)
        times.append(t)
        out.append(pos)
    return np.array(times), np.array(out)


def test_starts_at_rest_and_holds():
    ctl = SimController()
    _, pos = run(ctl, 0.0, 1.0)
    rest = np.array([REST_POSTURE[n] for n in ARM_JOINTS])
    assert np.allclose(pos[:, :10], rest)      # the arm joints come first
    assert ctl.counters == {"received": 0, "accepted": 0, "refused": 0, "clamped": 0,
                            "speed_limited": 0, "collision_clamped": 0, "collision_limited": 0,
                            "head_clamped": 0, "head_limited": 0}


@pytest.mark.parametrize("names, points, words", [
    (["LShoulderPitch", "Nose"], [(1.0, [0, 0])], "unknown joint 'Nose'"),
    (["LShoulderPitch", "RShoulderPitch"], [(1.0, [0, 0])], "both arms"),
    (["LShoulderPitch", "LShoulderPitch"], [(1.0, [0, 0])], "named twice"),
    (["LShoulderPitch"], [(1.0, [0, 0])], "point 1 has 2 positions for 1 joints"),
    (["LShoulderPitch"], [(1.0, [0.1]), (2.0, [float("nan")])], "point 2: LShoulderPitch is nan"),
    (["LShoulderPitch"], [(1.0, [math.inf])], "is inf"),
    (["LShoulderPitch"], [(1.0, [0.1]), (0.5, [0.2])], "time goes backwards at point 2"),
    (["LShoulderPitch"], [(1.0, [0.1]), (1.0, [0.2])], "must increase"),
    (["LShoulderPitch"], [(-1.0, [0.1])], "negative time_from_start"),
    (["LShoulderPitch"], [(float("nan"), [0.1])], "time_from_start nan"),
    ([], [(1.0, [])], "no joint names"),
])
def test_malformed_trajectories_are_refused_with_one_message(names, points, words):
    ctl = SimController()
    ctl.step(0.0)
    before = ctl.positions.copy()
    with pytest.raises(TrajectoryRejected, match=words.replace("(", r"\(")):
        ctl.accept(names, points, now=0.0)
    assert ctl.counters["refused"] == 1 and ctl.counters["received"] == 1
    assert ctl.counters["accepted"] == 0
    assert words.split("'")[0] in ctl.report()["last_refusal"]
    _, pos = run(ctl, DT, 0.5)
    assert np.allclose(pos[-1], before), "a refused trajectory must not move anything"


def test_arm_controller_takes_only_its_arm():
    with pytest.raises(TrajectoryRejected, match="right arm joints sent to the left arm"):
        validate_trajectory(["RElbowRoll"], [(1.0, [0.5])], arm="left")
    names, times, pos = validate_trajectory(["LElbowRoll"], [(1.0, [-0.5])], arm="left")
    assert names == ("LElbowRoll",) and times.tolist() == [1.0] and pos.tolist() == [[-0.5]]


def test_reaches_each_point_on_time_and_interpolates_linearly():
    ctl = SimController()
    ctl.step(0.0)
    j = I["LShoulderPitch"]
    start = REST_POSTURE["LShoulderPitch"]
    ctl.accept(["LShoulderPitch"], [(1.0, [1.0]), (2.0, [0.5]), (3.0, [0.8])], now=0.0)
    times, pos = run(ctl, 0.0, 3.5)
    at = {round(t, 2): p[j] for t, p in zip(times, pos)}
    assert at[1.0] == pytest.approx(1.0) and at[2.0] == pytest.approx(0.5)
    assert at[3.0] == pytest.approx(0.8) and at[3.5] == pytest.approx(0.8)
    assert at[0.5] == pytest.approx((start + 1.0) / 2)       # halfway, linearly
    assert at[2.5] == pytest.approx(0.65)
    assert ctl.counters["speed_limited"] == 0 and ctl.counters["clamped"] == 0


def test_other_joints_keep_still_while_one_moves():
    ctl = SimController()
    ctl.step(0.0)
    ctl.accept(["LElbowRoll"], [(0.5, [-1.0])], now=0.0)
    _, pos = run(ctl, 0.0, 1.0)
    rest = np.array([REST_POSTURE[n] for n in ARM_JOINTS])
    others = [i for i in range(10) if i != I["LElbowRoll"]]
    assert np.allclose(pos[:, others], rest[others])
    assert pos[-1, I["LElbowRoll"]] == pytest.approx(-1.0)


def test_new_trajectory_replaces_the_rest_of_the_old_from_now():
    ctl = SimController()
    ctl.step(0.0)
    j = I["LShoulderPitch"]
    ctl.accept(["LShoulderPitch"], [(2.0, [0.0])], now=0.0)
    _, pos = run(ctl, 0.0, 1.0)
    midway = pos[-1, j]
    assert midway == pytest.approx(REST_POSTURE["LShoulderPitch"] / 2)
    # The replacement starts from where the joint is now and ignores the old goal.
    ctl.accept(["LShoulderPitch"], [(1.0, [1.5])], now=1.0)
    times, pos = run(ctl, 1.0 + DT, 3.0)
    assert pos[0, j] == pytest.approx(midway + (1.5 - midway) * DT)
    assert pos[-1, j] == pytest.approx(1.5)
    assert np.all(np.diff(pos[:, j]) >= -1e-12), "the old goal (0.0) must be forgotten"


def test_replacement_of_one_joint_keeps_the_others_motion():
    ctl = SimController()
    ctl.step(0.0)
    ctl.accept(["LShoulderPitch", "LElbowYaw"], [(1.0, [0.5, -0.5])], now=0.0)
    run(ctl, DT, 0.5)
    ctl.accept(["LShoulderPitch"], [(0.5, [1.0])], now=0.5)
    _, pos = run(ctl, 0.5 + DT, 1.0)
    assert pos[-1, I["LShoulderPitch"]] == pytest.approx(1.0)
    assert pos[-1, I["LElbowYaw"]] == pytest.approx(-0.5)


def test_stamp_in_the_past_drops_points_already_due():
    ctl = SimController()
    ctl.step(0.0)
    run(ctl, DT, 1.0)
    j = I["LShoulderPitch"]
    # Stamped 0.1: the point at 0.6 s is past, the one at 2.1 s is still ahead.
    ctl.accept(["LShoulderPitch"], [(0.5, [-1.0]), (2.0, [1.0])], now=1.0, start=0.1)
    _, pos = run(ctl, 1.0 + DT, 2.1)
    assert pos[:, j].min() > 0.9, "the past point (-1.0) must not be visited"
    assert pos[-1, j] == pytest.approx(1.0)


def test_empty_trajectory_stops_the_arm_where_it_is():
    ctl = SimController()
    ctl.step(0.0)
    ctl.accept(list(LEFT_ARM_JOINTS), [(2.0, [0.0, 0.5, 0.0, -0.5, 0.0])], now=0.0)
    _, pos = run(ctl, DT, 1.0)
    here = pos[-1].copy()
    ctl.accept([], [], now=1.0, arm="left")
    _, pos = run(ctl, 1.0 + DT, 2.0)
    assert np.allclose(pos[-1], here)


def test_no_joint_moves_faster_than_its_max_velocity():
    ctl = SimController()
    ctl.step(0.0)
    # Ask the whole left arm to jump to the other end of its range at once.
    target = [JOINT_LIMITS[n][0] if REST_POSTURE[n] > sum(JOINT_LIMITS[n]) / 2
              else JOINT_LIMITS[n][1] for n in LEFT_ARM_JOINTS]
    ctl.accept(list(LEFT_ARM_JOINTS), [(0.0, target)], now=0.0)
    times, pos = run(ctl, 0.0, 1.0)
    vmax = np.array([MAX_VELOCITY[n] for n in ARM_JOINTS])
    speeds = np.abs(np.diff(pos[:, :10], axis=0)) / DT
    assert np.all(speeds <= vmax * (1 + 1e-9))
    assert speeds[:, I["LShoulderPitch"]].max() == pytest.approx(MAX_VELOCITY["LShoulderPitch"])
    assert ctl.counters["speed_limited"] > 0
    assert np.allclose(pos[-1, :5], target)   # it gets there, just not faster than allowed
    _, vel = ctl.step(1.0 + DT)
    assert np.allclose(vel, 0.0)


def test_velocity_output_matches_motion():
    ctl = SimController()
    ctl.step(0.0)
    ctl.accept(["RWristYaw"], [(1.0, [1.0])], now=0.0)
    pos, vel = ctl.step(0.5)
    assert vel[I["RWristYaw"]] == pytest.approx(1.0)
    assert pos[I["RWristYaw"]] == pytest.approx(0.5)


def test_positions_beyond_limits_are_clamped_and_counted():
    ctl = SimController()
    ctl.step(0.0)
    n = ctl.accept(["LShoulderRoll", "LElbowRoll"], [(1.0, [3.0, 1.0]), (2.0, [0.5, -0.5])],
                   now=0.0)
    assert n == 2 and ctl.counters["clamped"] == 2
    _, pos = run(ctl, 0.0, 2.0)
    lower = np.array([JOINT_LIMITS[x][0] for x in ARM_JOINTS])
    upper = np.array([JOINT_LIMITS[x][1] for x in ARM_JOINTS])
    assert np.all(pos[:, :10] >= lower) and np.all(pos[:, :10] <= upper)
    k = int(round(1.0 / DT))
    assert pos[k, I["LShoulderRoll"]] == pytest.approx(JOINT_LIMITS["LShoulderRoll"][1])
    assert pos[k, I["LElbowRoll"]] == pytest.approx(JOINT_LIMITS["LElbowRoll"][1])


def test_clock_standing_still_moves_nothing():
    ctl = SimController()
    ctl.step(5.0)
    ctl.accept(["LShoulderPitch"], [(0.0, [0.0])], now=5.0)
    pos, vel = ctl.step(5.0)
    assert pos[I["LShoulderPitch"]] == pytest.approx(REST_POSTURE["LShoulderPitch"])
    assert not vel.any()
    pos, _ = ctl.step(4.0)      # a clock going back (bag loop, sim time reset)
    assert pos[I["LShoulderPitch"]] == pytest.approx(REST_POSTURE["LShoulderPitch"])


def test_collision_limit_is_enforced_and_counted_like_the_joint_limits():
    from peppertrace.core.pepper import COLLISION_ELBOW_ROLL, COLLISION_ELBOW_YAW, within_limits
    ctl = SimController()
    ctl.step(0.0)
    # Asked into the zone (yaw past -60 deg, roll past -78 deg): the roll gives way.
    names = list(LEFT_ARM_JOINTS)
    assert ctl.accept(names, [(2.0, [1.0, 0.3, -1.5, -1.55, 0.0])], now=0.0) == 1
    assert ctl.counters["collision_clamped"] == 1 and ctl.counters["clamped"] == 0
    _, pos = run(ctl, 0.0, 3.0)
    assert all(within_limits(p[:10]) for p in pos)
    assert pos[-1][I["LElbowRoll"]] == pytest.approx(-COLLISION_ELBOW_ROLL)
    # Only the roll named, the yaw already in the zone's range: clamped from the current yaw.
    assert ctl.accept(["LElbowRoll"], [(1.0, [-1.55])], now=3.0) == 1
    # Two allowed points whose straight line cuts the zone: the motion stops at its edge.
    ctl.accept(names, [(0.1, [1.0, 0.3, -0.5, -1.5, 0.0])], now=3.0)
    run(ctl, 3.02, 6.0)
    ctl.accept(names, [(0.3, [1.0, 0.3, -1.5, -1.3, 0.0])], now=6.0)
    _, pos = run(ctl, 6.02, 8.0)
    assert all(within_limits(p[:10]) for p in pos)
    assert ctl.counters["collision_limited"] > 0
    assert pos[-1][I["LElbowYaw"]] == pytest.approx(-1.5)


def test_step_lists_gives_step_s_numbers_as_lists_the_caller_may_keep():
    a, b = SimController(), SimController()
    for ctl in (a, b):
        ctl.step(0.0)
        ctl.accept(["LShoulderPitch", "LElbowRoll"], [(0.5, [1.0, -1.2])], now=0.0)
    for k in range(1, 30):
        pos, vel = a.step(k * DT)
        lpos, lvel = b.step_lists(k * DT)
        assert isinstance(lpos, list) and lpos == pos.tolist() and lvel == vel.tolist()
        lpos[0] = 99.0   # the controller's own state is not the list handed out
    assert b.positions[0] != 99.0 and b.positions.tolist() == a.positions.tolist()
