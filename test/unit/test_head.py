"""Head yaw and pitch on real MediaPipe landmarks (test/data/pose2sim_cam01_*: see README)."""
import math
from pathlib import Path

import numpy as np
import pytest

from peppertrace.core import head
from peppertrace.core.head import HEAD_PITCH_RANGE, HEAD_YAW_RANGE, body_frame, head_angles

DATA = Path(__file__).resolve().parents[1] / "data"


def _load(name):
    return (np.load(DATA / f"pose2sim_cam01_{name}_world.npy").astype(float),
            np.load(DATA / f"pose2sim_cam01_{name}_visibility.npy").astype(float))


def _rot(axis, a):
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(a) * kx + (1 - math.cos(a)) * kx @ kx


def _turn_head(pts, axis_name, angle):
    """The real face landmarks turned rigidly on the neck (mid-shoulder) about a body axis."""
    bx, by, bz = body_frame(pts)
    axis = {"x": bx, "y": by, "z": bz}[axis_name]
    neck = 0.5 * (pts[11] + pts[12])
    out = pts.copy()
    out[:11] = (pts[:11] - neck) @ _rot(axis, angle).T + neck
    return out


def test_turning_left_is_positive_yaw_and_looking_down_positive_pitch():
    world, vis = _load("still")
    pts = world[0]
    yaw0, pitch0 = head_angles(pts, vis[0])
    for a in (-0.6, -0.3, 0.3, 0.6):
        # About the body's up axis, + turns the face to the person's left: Pepper's HeadYaw +.
        yaw, pitch = head_angles(_turn_head(pts, "z", a), vis[0])
        assert yaw - yaw0 == pytest.approx(a, abs=1e-6)
        assert pitch == pytest.approx(pitch0, abs=0.05)
    for a in (-0.2, 0.2):
        # About the body's left axis, + tips the face down: Pepper's HeadPitch + (URDF axis y).
        yaw, pitch = head_angles(_turn_head(pts, "y", a), vis[0])
        assert pitch - pitch0 == pytest.approx(a, abs=0.03)
        assert yaw == pytest.approx(yaw0, abs=0.05)


def test_whole_body_turn_does_not_turn_the_head():
    world, vis = _load("moving")
    for i in range(0, len(world), 10):
        pts = world[i]
        base = head_angles(pts, vis[i])
        turned = pts @ _rot([0, 1, 0], 0.7).T  # the person turns on the spot (camera y down)
        got = head_angles(turned, vis[i])
        assert got == pytest.approx(base, abs=1e-9)


def test_outputs_stay_inside_documented_ranges_and_clip():
    world, vis = _load("moving")
    seen = 0
    for pts, v in zip(world, vis):
        got = head_angles(pts, v)
        if got is None:
            continue
        seen += 1
        assert HEAD_YAW_RANGE[0] <= got[0] <= HEAD_YAW_RANGE[1]
        assert HEAD_PITCH_RANGE[0] <= got[1] <= HEAD_PITCH_RANGE[1]
    assert seen > 0.9 * len(world)
    pts = world[0]
    yaw0, _ = head_angles(pts, vis[0])
    # Near facing away the result is None, never a wrapped or unclipped angle.
    far = head_angles(_turn_head(pts, "z", math.pi - yaw0 - 0.2), vis[0])
    assert far is None or HEAD_YAW_RANGE[0] <= far[0] <= HEAD_YAW_RANGE[1]
    yaw, pitch = head_angles(_turn_head(pts, "y", 1.2), vis[0])
    assert pitch == HEAD_PITCH_RANGE[1]


def test_still_person_head_jitter_is_small():
    world, vis = _load("still")
    got = np.array([head_angles(p, v) for p, v in zip(world, vis)], dtype=float)
    assert np.all(np.isfinite(got))
    spread = np.degrees(np.percentile(got, 95, axis=0) - np.percentile(got, 5, axis=0))
    # MediaPipe's own face jitter on a still man (measured: yaw 7.2, pitch 2.0 deg, 5th..95th
    # percentile); the filter smooths it like the arms' jitter.
    assert spread[0] < 10.0 and spread[1] < 5.0, spread


def test_none_without_face_body_or_visibility():
    world, vis = _load("still")
    pts, v = world[0], vis[0]
    assert head_angles(pts, v) is not None
    no_face = pts.copy()
    no_face[[head.L_EYE_OUTER, head.R_EYE_OUTER]] = np.nan
    assert head_angles(no_face, v) is None
    no_hips = pts.copy()
    no_hips[[23, 24]] = np.nan
    assert head_angles(no_hips, v) is None
    dim = v.copy()
    dim[:11] = 0.2
    assert head_angles(pts, dim) is None
    away = pts.copy()
    away[:, 2] *= -1.0  # the same person seen through the back of the camera: face away
    away[:, 0] *= -1.0
    assert head_angles(away, v) is None
    with pytest.raises(ValueError, match="expected \\(33, 3\\)"):
        head_angles(np.zeros((5, 3)))
