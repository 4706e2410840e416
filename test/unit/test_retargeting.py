"""Retargeting: round trip through human landmarks, singular and broken inputs, reach."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from peppertrace.core.pepper import ARM_JOINTS, REST_VECTOR, forward_kinematics, within_limits
from peppertrace.core.retargeting import (PepperRetargeter, landmarks_to_angles,
                                          landmarks_to_vector)
from peppertrace.core.synthetic import arm_directions, human_landmarks, random_poses

N_POSES = 10000
SHOULDER_AXIS_DEG = 4.73  # the elbow's 0.015 m offset: latitude = |roll| + this


def angle_deg(a, b):
    return np.degrees(np.arccos(np.clip((a * b).sum(-1), -1.0, 1.0)))


def retarget_all(landmarks):
    return np.array([landmarks_to_vector(p) for p in landmarks])


@pytest.fixture(scope="module")
def poses():
    return random_poses(N_POSES, np.random.default_rng(11))


def test_round_trip_exact_without_noise(poses):
    q = poses[:2000]
    out = retarget_all(human_landmarks(q, np.random.default_rng(1), noise_m=0.0))
    assert all(within_limits(v) for v in out)
    assert angle_deg(arm_directions(q), arm_directions(out)).max() < 1e-4
    # Joint angles too, except where two shoulder branches reach the same directions
    # (roll past 81 deg) or the arm is straight (elbow yaw free).
    for side in (0, 5):
        ok = (np.abs(q[:, side + 1]) < math.radians(80)) & (np.abs(q[:, side + 3]) > 0.02)
        assert ok.mean() > 0.8
        err = np.abs(out[ok, side:side + 5] - q[ok, side:side + 5])
        assert err.max() < 1e-6


def test_round_trip_with_noise_camera_distance_and_turn(poses):
    """10,000 poses, both arms; people 1.5-3.5 m away, turned up to 30 deg, 1 mm noise."""
    rng = np.random.default_rng(2)
    landmarks = human_landmarks(poses, rng, distance=(1.5, 3.5), max_turn_deg=30.0,
                                noise_m=1e-3)
    out = retarget_all(landmarks)
    assert all(within_limits(v) for v in out)
    err = angle_deg(arm_directions(poses), arm_directions(out))  # (N, 4)
    p99 = np.percentile(err, 99, axis=0)
    assert np.all(p99 < 1.0), p99
    # Joint angles, away from singular poses: upper arm at least 40 deg from the shoulder
    # axis (pitch is ill-conditioned near it) and elbow bent at least 45 deg (elbow yaw is).
    for side in (0, 5):
        lat = np.degrees(np.abs(poses[:, side + 1])) + SHOULDER_AXIS_DEG
        bend = np.degrees(np.abs(poses[:, side + 3]))
        ok = (lat < 50) & (bend > 45)
        assert ok.sum() > 1000
        jerr = np.degrees(np.abs(out[ok, side:side + 4] - poses[ok, side:side + 4]))
        assert np.all(np.percentile(jerr, 99, axis=0) < 1.0), np.percentile(jerr, 99, axis=0)
        # Wrist yaw comes from the pinky and index landmarks, 8 cm apart: 1 mm of noise is
        # worth about 1.4 deg there, so its bound is looser.
        werr = np.degrees(np.abs(out[ok, side + 4] - poses[ok, side + 4]))
        assert np.percentile(werr, 99) < 2.5


def test_world_landmarks_same_result(poses):
    q = poses[:300]
    world = human_landmarks(q, np.random.default_rng(3), noise_m=0.0, world=True)
    out = retarget_all(world)
    assert angle_deg(arm_directions(q), arm_directions(out)).max() < 1e-4


def test_previous_resolves_straight_arm_yaw_and_scale_invariance():
    q = np.zeros(10)
    q[[0, 5]] = 0.3
    q[[1, 6]] = 0.4, -0.4
    q[[3, 8]] = -0.00873, 0.00873  # straight arms: elbow yaw is free
    lm = human_landmarks(q, np.random.default_rng(4), noise_m=0.0)[0]
    prev = REST_VECTOR.copy()
    out = landmarks_to_vector(lm, prev)
    assert out[2] == pytest.approx(prev[2]) and out[7] == pytest.approx(prev[7])
    for scale in (1e-9, 1e-3, 1e3, 1e9, 1e150):
        assert np.allclose(landmarks_to_vector(lm * scale, prev), out, atol=1e-6)


def test_hand_landmarks_optional_wrist_holds_previous():
    q = random_poses(1, np.random.default_rng(5))[0]
    lm = human_landmarks(q, np.random.default_rng(5), noise_m=0.0, hands=False)[0]
    prev = q.copy()
    prev[[4, 9]] = 0.7, -0.3
    out = landmarks_to_vector(lm, prev)
    assert out[4] == pytest.approx(0.7) and out[9] == pytest.approx(-0.3)
    assert landmarks_to_vector(lm)[4] == 0.0


def test_t_pose_and_arms_along_shoulder_line():
    # Exact T-pose: upper arms and forearms on the shoulder line.
    lm = np.full((33, 3), np.nan)
    lm[11], lm[12] = (0.2, -0.5, 2.0), (-0.2, -0.5, 2.0)
    lm[13], lm[14] = (0.5, -0.5, 2.0), (-0.5, -0.5, 2.0)
    lm[15], lm[16] = (0.75, -0.5, 2.0), (-0.75, -0.5, 2.0)
    lm[23], lm[24] = (0.1, 0.0, 2.0), (-0.1, 0.0, 2.0)
    for prev in (None, REST_VECTOR):
        out = landmarks_to_vector(lm, prev)
        assert within_limits(out)
        fk = forward_kinematics(dict(zip(ARM_JOINTS, out)))
        up = fk["LElbow"] - fk["LShoulder"]
        assert angle_deg(up / np.linalg.norm(up), np.array([0, 1, 0])) < 0.5
    # Pitch stays where it was: the T-pose leaves it free.
    assert landmarks_to_vector(lm, REST_VECTOR)[0] == pytest.approx(REST_VECTOR[0])


def test_missing_landmarks_give_none():
    lm = human_landmarks(np.zeros(10), np.random.default_rng(6))[0]
    assert landmarks_to_angles(lm) is not None
    for k in (11, 12, 13, 14, 15, 16, 23, 24):
        broken = lm.copy()
        broken[k, 1] = np.nan
        assert landmarks_to_angles(broken) is None
    assert landmarks_to_angles(np.full((33, 3), np.nan)) is None
    broken = lm.copy()
    broken[17:23] = np.nan  # hands are optional
    assert landmarks_to_angles(broken) is not None
    with pytest.raises(ValueError, match="expected \\(33, 3\\)"):
        landmarks_to_angles(np.zeros((33, 2)))


def test_out_of_reach_gives_closest_reachable_pose():
    # Left arm crossing the body toward the right: the roll stops at its lower limit and
    # the pitch still follows (arm forward at shoulder height, pointing 30 deg inward).
    lm = np.full((33, 3), np.nan)
    lm[11], lm[12] = (0.2, -0.5, 2.0), (-0.2, -0.5, 2.0)
    lm[23], lm[24] = (0.1, 0.0, 2.0), (-0.1, 0.0, 2.0)
    d = np.array([-math.sin(math.radians(30)), 0.0, -math.cos(math.radians(30))])
    lm[13] = lm[11] + 0.3 * d
    lm[15] = lm[13] + 0.25 * d
    lm[14], lm[16] = lm[12] + (0, 0.3, 0), lm[12] + (0, 0.55, 0)
    out = landmarks_to_angles(lm)
    assert out["LShoulderRoll"] == pytest.approx(0.00873)
    assert abs(out["LShoulderPitch"]) < 0.01
    # Elbow bent past its limit (forearm folded back): the bend stops at the limit, in the
    # forearm's plane.
    lm2 = lm.copy()
    lm2[13] = lm[11] + (0.3, 0, 0)             # upper arm sideways
    lm2[15] = lm2[13] + (-0.1, 0.0, 0.05)      # forearm back toward the shoulder, a bit down
    out = landmarks_to_vector(lm2)
    assert within_limits(out)
    assert out[3] == pytest.approx(-1.56207, abs=1e-6) or out[3] == pytest.approx(
        -math.radians(78), abs=1e-6)


def test_retargeter_class_keeps_previous():
    r = PepperRetargeter()
    assert r.joint_names == ARM_JOINTS
    q = random_poses(3, np.random.default_rng(8))
    lm = human_landmarks(q, np.random.default_rng(8), noise_m=0.0)
    a = r.to_angles(lm[0])
    assert set(a) == set(ARM_JOINTS)
    assert r.to_vector(np.full((33, 3), np.nan)) is None
    np.testing.assert_allclose(r.last, landmarks_to_vector(lm[0]))  # a miss keeps the last
    r.reset()
    assert r.last is None


coord = st.one_of(st.floats(-10.0, 10.0), st.floats(), st.sampled_from([0.0, 1.0, math.nan]))


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(coord, coord, coord), min_size=33, max_size=33),
       st.booleans())
def test_arbitrary_points_never_raise_nan_or_leave_limits(rows, use_prev):
    out = landmarks_to_vector(np.array(rows), REST_VECTOR if use_prev else None)
    assert out is None or within_limits(out)


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from(["coincide", "collinear", "straight"]))
def test_degenerate_geometry(seed, kind):
    rng = np.random.default_rng(seed)
    lm = human_landmarks(random_poses(1, rng), rng)[0]
    if kind == "coincide":
        i, j = rng.choice([11, 12, 13, 14, 15, 16, 23, 24], 2, replace=False)
        lm[i] = lm[j]
    elif kind == "collinear":
        lm[23], lm[24] = lm[11] * 2 - lm[12], lm[12] * 2 - lm[11]  # hips on the shoulder line
    else:
        lm[15] = lm[13] + (lm[13] - lm[11])
        lm[16] = lm[14] + (lm[14] - lm[12])
    for prev in (None, REST_VECTOR):
        out = landmarks_to_vector(lm, prev)
        assert out is None or within_limits(out)
