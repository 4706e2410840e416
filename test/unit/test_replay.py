"""Replay helpers: minimum-jerk lead-in at safe speed, /joint_states -> arm trajectories."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from peppertrace.core.pepper import (ARM_JOINTS, JOINT_LIMITS, LEFT_ARM_JOINTS, MAX_VELOCITY,
                                     REST_POSTURE, RIGHT_ARM_JOINTS)
from peppertrace.core.replay import (joint_states_to_arm_trajectories, lead_in, lead_in_for_arms,
                                     lead_in_duration, sanitise)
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


poses = st.lists(st.floats(0, 1), min_size=5, max_size=5).map(
    lambda u: LO_L + np.array(u) * (HI_L - LO_L))


@settings(max_examples=60, deadline=None)
@given(poses, poses, st.sampled_from([0.1, 0.25, 0.5]), st.sampled_from([20.0, 50.0, 100.0]))
def test_lead_in_starts_at_current_pose_and_stays_under_speed(q_now, q_first, fraction, rate):
    T = lead_in_duration(q_now, q_first, fraction, LEFT_ARM_JOINTS)
    times, qs = lead_in(q_now, q_first, T, rate)
    assert np.allclose(qs[-1], q_first) and times[-1] == pytest.approx(T)
    path = np.vstack([q_now, qs])
    dt = np.diff(np.concatenate([[0.0], times]))
    speed = np.abs(np.diff(path, axis=0)) / dt[:, None]
    assert np.all(speed <= VMAX_L * fraction + 1e-9)
    assert np.all((qs >= np.minimum(q_now, q_first) - 1e-12) & (qs <= np.maximum(q_now, q_first) + 1e-12))


def test_duration_has_a_minimum_and_grows_with_distance():
    q = np.zeros(5)
    assert lead_in_duration(q, q, 0.2, LEFT_ARM_JOINTS) == 0.5
    far = q.copy()
    far[0] = 2.0
    assert lead_in_duration(q, far, 0.2, LEFT_ARM_JOINTS) == pytest.approx(1.875 * 2 / (7.34 * 0.2))
    with pytest.raises(ValueError):
        lead_in_duration(q, far, 0.0)


def test_both_arms_arrive_together():
    now = {"left": np.zeros(5), "right": np.zeros(5)}
    first = {"left": np.full(5, 0.1), "right": np.array([1.5, 0, 0, 0, 0])}
    times, samples = lead_in_for_arms(now, first, 0.25, 50.0)
    assert samples["left"].shape == samples["right"].shape == (len(times), 5)
    assert math.isclose(times[-1], 1.875 * 1.5 / (7.34 * 0.25))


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


def test_sanitise_clamps_refuses_nan_and_limits_speed():
    assert sanitise(LEFT_ARM_JOINTS, [0, 0, 0, float("nan"), 0]) is None
    assert sanitise(LEFT_ARM_JOINTS, [0, 0, 0]) is None
    q = sanitise(LEFT_ARM_JOINTS, [9, -9, 0, 0, 0])
    assert q[0] == HI_L[0] and q[1] == LO_L[1] and q[3] == HI_L[3]
    prev = sanitise(LEFT_ARM_JOINTS, [0, 0.5, 0, -0.5, 0])
    step = sanitise(LEFT_ARM_JOINTS, [2, 0.5, 0, -0.5, 0], prev, 0.02, 0.5)
    assert step[0] == pytest.approx(7.34 * 0.5 * 0.02)


def test_sanitise_keeps_the_elbow_collision_limit():
    from peppertrace.core.pepper import LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS, elbow_roll_limits

    # Elbow yaw past -60 deg with the roll at -89 deg is inside Pepper's collision zone.
    q = sanitise(LEFT_ARM_JOINTS, [0.0, 0.5, -1.5, -1.55, 0.0])
    lo, hi = elbow_roll_limits("L", -1.5)
    assert lo - 1e-9 <= q[3] <= hi + 1e-9
    q = sanitise(RIGHT_ARM_JOINTS, [0.0, -0.5, 1.5, 1.55, 0.0])
    lo, hi = elbow_roll_limits("R", 1.5)
    assert lo - 1e-9 <= q[3] <= hi + 1e-9
