"""Safety stage and minimum-jerk trajectories."""
import math

import numpy as np
import pytest

from peppertrace.core.pepper import (ARM_JOINTS, MAX_VELOCITY_VECTOR, REST_VECTOR, within_limits)
from peppertrace.core.safety import SafetyStage
from peppertrace.core.trajectory import min_jerk_duration, minimum_jerk, quintic_state


def test_clamps_to_limits_and_collision_limit():
    s = SafetyStage()
    v = REST_VECTOR.copy()
    v[0] = 3.0
    v[2], v[3] = -1.5, -1.55  # elbow yaw past -60 deg with the roll past -78 deg
    cmd, rep = s.apply(v, 0.0)
    assert within_limits(cmd)
    assert rep.clamped == ["LShoulderPitch", "LElbowRoll"] and not rep.refused
    assert cmd[3] == pytest.approx(-math.radians(78))
    assert s.counters["clamped"] == 1 and s.counters["commands"] == 1


def test_speed_limited_to_fraction_of_max():
    s = SafetyStage(speed_fraction=0.5)
    s.apply(REST_VECTOR, 0.0)
    target = REST_VECTOR.copy()
    target[0] -= 1.0
    cmd, rep = s.apply(target, 0.1)
    assert rep.speed_limited == ["LShoulderPitch"]
    assert cmd[0] == pytest.approx(REST_VECTOR[0] - 0.5 * MAX_VELOCITY_VECTOR[0] * 0.1)
    # Given enough time, it gets there.
    cmd, rep = s.apply(target, 10.0)
    assert cmd[0] == pytest.approx(target[0]) and not rep.speed_limited
    assert s.counters["speed_limited"] == 1


def test_refuses_nan_and_inf_holding_last_safe_command():
    s = SafetyStage()
    cmd, rep = s.apply(np.full(10, np.nan), 0.0)
    assert cmd is None and rep.refused and "nothing is sent" in rep.reason
    good, _ = s.apply(REST_VECTOR, 0.1)
    bad = REST_VECTOR.copy()
    bad[4] = np.inf
    cmd, rep = s.apply(bad, 0.2)
    assert rep.refused and "LWristYaw" in rep.reason
    np.testing.assert_array_equal(cmd, good)
    cmd, rep = s.apply(np.zeros(3), 0.3)
    assert rep.refused and "expected 10" in rep.reason
    cmd, rep = s.apply(["a"] * 10, 0.3)
    assert rep.refused
    cmd, rep = s.apply([0] * 10, 0.3)  # integers are angles too
    assert not rep.refused
    assert s.counters["refused"] == 4


def test_speed_step_stays_out_of_collision_zone():
    s = SafetyStage(speed_fraction=0.5)
    start = REST_VECTOR.copy()
    start[2], start[3] = -0.9, -1.5  # yaw -52 deg, roll -86 deg: allowed
    s.apply(start, 0.0)
    target = start.copy()
    target[2], target[3] = -1.6, -1.0
    t = 0.0
    for _ in range(40):
        t += 0.02
        cmd, _ = s.apply(target, t)
        assert within_limits(cmd)
        assert np.all(np.abs(cmd - start) <= 0.5 * MAX_VELOCITY_VECTOR * 0.02 + 1e-9)
        start = cmd
    np.testing.assert_allclose(cmd, target)


def test_bad_fraction_is_refused_with_a_message():
    with pytest.raises(ValueError, match="speed_fraction"):
        SafetyStage(speed_fraction=0)


def test_minimum_jerk_profile_and_vectorised():
    q0, q1 = np.zeros(10), np.arange(10.0)
    t = np.linspace(-0.5, 2.5, 301)
    q = minimum_jerk(q0, q1, 2.0, t)
    assert q.shape == (301, 10)
    np.testing.assert_allclose(q[0], q0)
    np.testing.assert_allclose(q[-1], q1)
    np.testing.assert_allclose(minimum_jerk(q0, q1, 2.0, 1.0), q1 / 2)  # symmetric
    s = 0.3
    np.testing.assert_allclose(minimum_jerk(q0, q1, 1.0, s), q1 * (10 * s**3 - 15 * s**4 + 6 * s**5))
    # Continuity: velocity is zero at both ends, the curve has no jumps.
    assert np.abs(np.diff(q, axis=0)).max() < 0.1
    p, v, a = quintic_state(q0, q0, q0, q1, 2.0, 0.7)
    np.testing.assert_allclose(p, minimum_jerk(q0, q1, 2.0, 0.7))


def test_min_jerk_duration_keeps_peak_speed_under_fraction():
    q0 = REST_VECTOR
    q1 = REST_VECTOR + np.linspace(-1, 1, 10)
    T = min_jerk_duration(q0, q1, 0.5)
    t = np.linspace(0, T, 20001)
    speed = np.abs(np.diff(minimum_jerk(q0, q1, T, t), axis=0)) / (t[1] - t[0])
    assert np.all(speed.max(0) <= 0.5 * MAX_VELOCITY_VECTOR * (1 + 1e-4))
    # ... and it is the shortest such duration: the binding joint reaches the limit.
    assert np.max(speed.max(0) / (0.5 * MAX_VELOCITY_VECTOR)) > 0.999
    assert min_jerk_duration(q0, q0) == 0.0
    # The safety stage would pass the whole move without limiting it.
    s = SafetyStage(0.5)
    s.apply(q0, 0.0)
    for tt in np.linspace(0, T, 200)[1:]:
        _, rep = s.apply(minimum_jerk(q0, q1, T, tt), tt)
        assert not rep.speed_limited, rep
    assert len(ARM_JOINTS) == 10

