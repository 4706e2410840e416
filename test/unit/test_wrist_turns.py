"""Wrist yaw on real MediaPipe hands turned about the person's own forearm (test/data/pose2sim_*).

No registry package searched holds a real photo of a whole person with palms forward or up
(test/data/README.md, "Searched for, not found"). So, as test_head.py does for the head, the
real hand landmarks (pinky, index, thumb) of Pose2Sim's cam01 are turned rigidly about the
real forearm (elbow -> wrist) until the palm faces the thigh, forward, back, up or down, and
the whole pipeline (core.retargeting) runs on them. Pepper's palm is read back through the
forward kinematics and the URDF's palm side (core.wrist.PALM_NORMAL_AT_ZERO, itself checked
against pepper.urdf in test_wrist.py), not through the wrist-yaw formula under test.

Frames: `still` 0 (both arms hanging, elbows bent 25..38 deg forward in MediaPipe's world
landmarks) and `moving` 27 (the right forearm forward, near level, elbow bent ~54 deg).
"""
import math
from pathlib import Path

import numpy as np
import pytest

from peppertrace.core.head import body_frame
from peppertrace.core.pepper import JOINT_LIMITS, forward_kinematics_batch
from peppertrace.core.retargeting import landmarks_to_vector
from peppertrace.core.wrist import PALM_NORMAL_AT_ZERO

DATA = Path(__file__).resolve().parents[1] / "data"
ROWS = {"L": (13, 15, 17, 19, 21), "R": (14, 16, 18, 20, 22)}  # elbow, wrist, pinky, index, thumb
YAW = {"L": 4, "R": 9}
LIMIT = JOINT_LIMITS["LWristYaw"][1]


def _frame(name, i):
    world = np.load(DATA / f"pose2sim_cam01_{name}_world.npy").astype(float)[i]
    vis = np.load(DATA / f"pose2sim_cam01_{name}_visibility.npy").astype(float)[i]
    world[~(vis >= 0.5)] = np.nan
    return world


def _rot(axis, a):
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(a) * kx + (1 - math.cos(a)) * kx @ kx


def _forearm(pts, side):
    e, w = ROWS[side][:2]
    f = pts[w] - pts[e]
    return f / np.linalg.norm(f)


def _human_palm(pts, side):
    """The person's palm normal (out of the palm; left: pinky x index, mirrored on the right)."""
    w, p, i = ROWS[side][1:4]
    a, b = pts[p] - pts[w], pts[i] - pts[w]
    n = np.cross(a, b) if side == "L" else np.cross(b, a)
    return n / np.linalg.norm(n)


def _turn_hand(pts, side, angle):
    """The real hand turned rigidly by `angle` about the forearm (elbow -> wrist)."""
    w = ROWS[side][1]
    out = pts.copy()
    rot = _rot(_forearm(pts, side), angle)
    for k in ROWS[side][2:]:
        out[k] = (pts[k] - pts[w]) @ rot.T + pts[w]
    return out


def _face(pts, side, target):
    """The real hand turned about the forearm until its palm faces `target` (body frame)."""
    f = _forearm(pts, side)
    t = np.array(body_frame(pts)).T @ np.asarray(target, float)
    n = _human_palm(pts, side)
    n, t = n - (n @ f) * f, t - (t @ f) * f
    return _turn_hand(pts, side, math.atan2(np.cross(n, t) @ f, n @ t))


def _solve(pts, side):
    """(wrist yaw, Pepper's palm, the person's palm), both palms in the body frame."""
    out = landmarks_to_vector(pts)
    assert out is not None
    body = np.array(body_frame(pts))
    pepper = forward_kinematics_batch(out[None])[side + "WristFrame"][0] @ PALM_NORMAL_AT_ZERO
    return out[YAW[side]], pepper, body @ _human_palm(pts, side)


def _deg(a, b):
    return math.degrees(math.acos(np.clip(a @ b, -1.0, 1.0)))


@pytest.mark.parametrize("side", ["L", "R"])
def test_turning_the_real_hand_turns_the_wrist_by_the_same_angle(side):
    """Both URDF wrist axes are +x along the forearm (towards the hand): a turn of the hand by
    +a about elbow -> wrist is +a of WristYaw on either arm."""
    pts = _frame("still", 0)
    yaw0 = _solve(pts, side)[0]
    for deg in (-60, -30, 30, 60):
        a = math.radians(deg)
        assert abs(yaw0 + a) < LIMIT  # inside the range: no clamp in the way
        yaw = _solve(_turn_hand(pts, side, a), side)[0]
        assert yaw - yaw0 == pytest.approx(a, abs=math.radians(1.0)), (side, deg)


# Hanging arm: the palm toward the thigh, forward or back (body frame, per arm).
HANGING = {"thigh": {"L": (0, -1, 0), "R": (0, 1, 0)}, "forward": {"L": (1, 0, 0), "R": (1, 0, 0)},
           "back": {"L": (-1, 0, 0), "R": (-1, 0, 0)}}
# Pepper's Stand has its palms toward the thighs at WristYaw 0; forward is - on the left
# arm and + on the right, back the other way.
QUARTER_SIGN = {("forward", "L"): -1, ("forward", "R"): 1, ("back", "L"): 1, ("back", "R"): -1}


@pytest.mark.parametrize("side", ["L", "R"])
@pytest.mark.parametrize("palm", sorted(HANGING))
def test_hanging_arm_palm_toward_thigh_forward_and_back(side, palm):
    yaw, pepper, human = _solve(_face(_frame("still", 0), side, HANGING[palm][side]), side)
    if palm == "thigh":
        assert abs(yaw) < math.radians(30), f"{side}: {math.degrees(yaw):.0f} deg"
    else:
        # a quarter turn (60 deg and more) the right way; a sign error shows as the other way
        turn = QUARTER_SIGN[(palm, side)] * yaw
        assert turn > math.radians(60), f"{palm} {side}: {math.degrees(yaw):.0f} deg"
    # measured: within 8 deg; a quarter-turn convention error shows as 90
    off = _deg(pepper, human)
    assert off < 15, f"{palm} {side}: Pepper's palm {off:.0f} deg off"


def test_forearm_forward_palm_down_and_up():
    """The right forearm forward and near level (moving frame 27): palm down a turn one way of
    the palm toward the body, palm up the other way. Pepper's right wrist reaches the palm down
    (measured 14 deg off) but not quite the palm up: its range (+-104.5 deg) ends first
    (measured: RWristYaw at the limit, palm 32 deg short, still facing up)."""
    pts = _frame("moving", 27)
    side = "R"
    yaw_in, pepper_in, human_in = _solve(_face(pts, side, (0, 1, 0)), side)
    yaw_down, pepper_down, human_down = _solve(_face(pts, side, (0, 0, -1)), side)
    yaw_up, pepper_up, _ = _solve(_face(pts, side, (0, 0, 1)), side)
    assert _deg(pepper_in, human_in) < 25 and _deg(pepper_down, human_down) < 25
    assert yaw_down < yaw_in - math.radians(60) and yaw_up > yaw_in + math.radians(45)
    assert pepper_down[2] < -0.9 and pepper_up[2] > 0.7
