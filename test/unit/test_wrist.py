"""Wrist yaw: Pepper's palm side at WristYaw 0 read from the URDF, the angle, the poor-hand hold."""
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from peppertrace.core import wrist
from peppertrace.core.pepper import JOINT_LIMITS, forward_kinematics_batch
from peppertrace.core.retargeting import PepperRetargeter, _palm_normal, landmarks_to_vector
from peppertrace.core.synthetic import human_landmarks, random_poses


def _rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def _axis_angle(axis, a):
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(a) * kx + (1 - math.cos(a)) * kx @ kx


@pytest.fixture(scope="module")
def urdf_joints():
    """Joints of qibullet's pepper.urdf (installed package, never copied into the repo)."""
    import qibullet
    root = ET.parse(Path(qibullet.__file__).parent / "robot_data" / "pepper.urdf").getroot()
    joints = {}
    for j in root.findall("joint"):
        origin = j.find("origin")
        axis = j.find("axis")
        mimic = j.find("mimic")
        joints[j.get("name")] = {
            "parent": j.find("parent").get("link"), "child": j.find("child").get("link"),
            "xyz": np.array([float(v) for v in origin.get("xyz").split()]),
            "rot": _rpy(*[float(v) for v in origin.get("rpy").split()]),
            "axis": np.array([float(v) for v in axis.get("xyz").split()]) if axis is not None else None,
            "mimic": (mimic.get("joint"), float(mimic.get("multiplier", 1))) if mimic is not None else None,
        }
    return joints


def _finger_tips(joints, wrist_link, hand_joint, opening):
    """Last-link origins of every finger chain under `wrist_link` (wrist frame), hand at `opening`."""
    by_parent = {}
    for name, j in joints.items():
        by_parent.setdefault(j["parent"], []).append(name)
    tips = {}

    def walk(link, rot, pos, chain):
        children = [n for n in by_parent.get(link, []) if joints[n]["mimic"] and
                    joints[n]["mimic"][0] == hand_joint]
        if not children and chain:
            tips[chain] = pos
        for n in children:
            j = joints[n]
            p = pos + rot @ j["xyz"]
            r = rot @ j["rot"] @ _axis_angle(j["axis"], j["mimic"][1] * opening)
            walk(j["child"], r, p, chain or n)

    walk(wrist_link, np.eye(3), np.zeros(3), None)
    return tips


@pytest.mark.parametrize("side", ["L", "R"])
def test_palm_normal_at_zero_is_where_the_urdf_fingers_close(urdf_joints, side):
    link = "l_wrist" if side == "L" else "r_wrist"
    hand = side + "Hand"
    # The hand joint turns about the forearm: the wrist frame's x is the WristYaw axis.
    np.testing.assert_allclose(urdf_joints[side + "WristYaw"]["axis"], [1, 0, 0])
    opened = _finger_tips(urdf_joints, link, hand, 1.0)   # LHand 1 = open
    closed = _finger_tips(urdf_joints, link, hand, 0.0)
    fingers = [n for n in opened if "Thumb" not in n]
    assert len(fingers) == 4 and len(opened) == 5  # four fingers and the thumb
    move = np.mean([closed[n] - opened[n] for n in fingers], axis=0)
    move[0] = 0.0  # only the part across the forearm tells the side WristYaw turns
    palm = move / np.linalg.norm(move)
    # Left: the constant as is. Right: reflecting y (the solver's mirror) leaves -z as it is.
    expected = np.array(wrist.PALM_NORMAL_AT_ZERO) * ([1, 1, 1] if side == "L" else [1, -1, 1])
    assert palm @ expected > math.cos(math.radians(10)), palm
    # The old convention (palm toward -y on the left) is a quarter turn off.
    assert abs(palm @ [0, 1, 0]) < 0.2


@pytest.mark.parametrize("side", ["L", "R"])
def test_human_palm_formula_matches_the_urdf_hand(urdf_joints, side):
    """_palm_normal on Pepper's own knuckles (index = Finger1 by the thumb, pinky = Finger4)
    gives the URDF palm side: the human and robot hands are mapped the same way round."""
    w = "l_wrist" if side == "L" else "r_wrist"
    index = urdf_joints[side + "Finger11"]["xyz"]
    pinky = urdf_joints[side + "Finger41"]["xyz"]
    thumb = urdf_joints[side + "Thumb1"]["xyz"]
    assert urdf_joints[side + "Finger11"]["parent"] == w
    assert abs(index[1] - thumb[1]) < abs(pinky[1] - thumb[1])  # Finger1 sits by the thumb
    n = np.array(_palm_normal(np.zeros(3), pinky, index, side == "L"))
    if side == "R":
        n = n * [1, -1, 1]  # into the mirrored frame the right arm is solved in
    assert n @ wrist.PALM_NORMAL_AT_ZERO > 0.9 * np.linalg.norm(n)


def test_round_trip_recovers_wrist_yaw_with_urdf_hands():
    q = random_poses(400, np.random.default_rng(3))
    pts = human_landmarks(q, np.random.default_rng(4), noise_m=0.0)
    fk = forward_kinematics_batch(q)
    for i in range(len(q)):
        out = landmarks_to_vector(pts[i])
        got = forward_kinematics_batch(out[None])
        for side in "LR":
            # Pepper's palm (URDF -z) points where the synthetic person's does.
            want = fk[side + "WristFrame"][i] @ [0, 0, -1]
            have = got[side + "WristFrame"][0] @ [0, 0, -1]
            fore = fk[side + "WristFrame"][i][:, 0]
            if abs(want @ fore) < 0.9:
                assert have @ want > math.cos(math.radians(1.0)), (i, side)


def test_yaw_from_normal_quarter_turns():
    assert wrist.yaw_from_normal(0.0, -1.0) == pytest.approx(0.0)
    assert wrist.yaw_from_normal(1.0, 0.0) == pytest.approx(math.pi / 2)
    assert wrist.yaw_from_normal(-1.0, 0.0) == pytest.approx(-math.pi / 2)


def _hand(points, side, scale):
    """Shrink one hand towards its wrist (scale < 1: a tiny, unreadable hand)."""
    w, p, i = (15, 17, 19) if side == "L" else (16, 18, 20)
    out = points.copy()
    for k in (p, i):
        out[k] = out[w] + scale * (out[k] - out[w])
    return out


def test_hand_confident_refuses_missing_tiny_and_collapsed_hands():
    pts = human_landmarks(random_poses(1, np.random.default_rng(5)), noise_m=0.0)[0]
    assert wrist.hand_confident(pts, "L") and wrist.hand_confident(pts, "R")
    assert not wrist.hand_confident(_hand(pts, "L", 0.2), "L")
    assert wrist.hand_confident(_hand(pts, "L", 0.2), "R")
    gone = pts.copy()
    gone[19] = np.nan
    assert not wrist.hand_confident(gone, "L")
    collapsed = pts.copy()
    collapsed[17] = collapsed[15] + 1.02 * (collapsed[19] - collapsed[15])
    assert not wrist.hand_confident(collapsed, "L")
    vis = np.ones(33)
    vis[17] = 0.3
    assert not wrist.hand_confident(pts, "L", vis) and wrist.hand_confident(pts, "R", vis)


def test_wrist_hold_keeps_last_confident_value_or_zero():
    h = wrist.WristHold()
    assert h.update(1.8, False) == 0.0
    assert h.update(0.4, True) == 0.4
    assert h.update(-1.8, False) == 0.4
    assert h.update(float("nan"), True) == 0.4
    h.reset()
    assert h.update(1.8, False) == 0.0


def test_retargeter_holds_the_wrist_while_the_hand_is_tiny():
    q = random_poses(2, np.random.default_rng(8))
    q[:, 4], q[:, 9] = 0.5, -0.7
    q[1, 4], q[1, 9] = -1.7, 1.7  # what the tiny hands "show" in the second frame
    pts = human_landmarks(q, np.random.default_rng(9), noise_m=0.0)
    r = PepperRetargeter()
    first = r.to_vector(pts[0])
    assert first[4] == pytest.approx(0.5, abs=1e-6) and first[9] == pytest.approx(-0.7, abs=1e-6)
    tiny = _hand(_hand(pts[1], "L", 0.1), "R", 0.1)
    second = r.to_vector(tiny)
    assert second[4] == pytest.approx(0.5) and second[9] == pytest.approx(-0.7)
    r.reset()
    third = r.to_vector(tiny)
    assert third[4] == 0.0 and third[9] == 0.0
    lo, hi = JOINT_LIMITS["LWristYaw"]
    assert lo < third[4] < hi


def test_a_hand_too_small_to_measure_is_not_confident_and_never_raises():
    """Spans of 1e-170 m are finite and non-zero, but their product underflows to 0: the
    cosine between them would divide by zero (hypothesis found it through landmarks_to_vector)."""
    tiny = 1e-170
    elbow, wrist_pt = (0.0, 0.0, 0.0), (tiny, 0.0, 0.0)
    pinky, index = (1.3 * tiny, 0.1 * tiny, 0.0), (1.3 * tiny, -0.1 * tiny, 0.0)
    assert wrist.hand_shape_ok(elbow, wrist_pt, pinky, index) is False
    # The same hand at a human scale is judged on its shape.
    m = 0.25 / tiny              # a 25 cm forearm
    assert wrist.hand_shape_ok(elbow, [c * m for c in wrist_pt], [c * m for c in pinky],
                               [c * m for c in index]) is True
