"""Human pose -> Pepper's ten arm angles, by analytic inverse kinematics on Pepper's real chain.

What a person sees is that Pepper's upper arm (shoulder->elbow) and forearm (elbow->wrist)
point where the human's do. Both are measured in a body frame built from the shoulders and hips
(y: right shoulder -> left shoulder, z: mid-hip -> mid-shoulder made orthogonal to y,
x = y cross z, forward), so the camera's position, the person's distance, turn and size do not
matter, and MediaPipe's image-frame landmarks (camera optical frame: x right, y down,
z forward) and its world landmarks (hip-centred, y down) go through the same call.

The solver itself is peppertrace.core.arm_ik; the landmark indices are
peppertrace.core.landmarks.
"""
import math

import numpy as np

from .arm_ik import clamp_list, solve_left
from .landmarks import REQUIRED_LANDMARKS, RETARGET_ROWS
from .pepper import ARM_JOINTS, REST_VECTOR, angles_to_vector, vector_to_angles
from .wrist import WristHold, hand_shape_ok

_REST = REST_VECTOR.tolist()
_isfinite = math.isfinite


def _unit(v, tiny):
    n = math.hypot(v[0], v[1], v[2])
    if not tiny < n < math.inf:
        return None
    return (v[0] / n, v[1] / n, v[2] / n)


def _unit_norm(v):
    n = math.hypot(v[0], v[1], v[2])
    if not 0.0 < n < math.inf:
        return None, n
    return (v[0] / n, v[1] / n, v[2] / n), n


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _to_body(v, bx, by, bz, mirror):
    y = by[0] * v[0] + by[1] * v[1] + by[2] * v[2]
    return (bx[0] * v[0] + bx[1] * v[1] + bx[2] * v[2], -y if mirror else y,
            bz[0] * v[0] + bz[1] * v[1] + bz[2] * v[2])


def _palm_normal(wrist, pinky, index, left):
    """Unit palm normal (pointing out of the palm) from MediaPipe's wrist, pinky and index."""
    a, b = _sub(pinky, wrist), _sub(index, wrist)
    if not left:
        # Mirroring the right hand onto the left flips a cross product's sign: swapping the
        # operands here makes the mirrored normal the left-convention one.
        a, b = b, a
    n = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
    return n


def _arm(shoulder, elbow, wrist, hand, bx, by, bz, scale, left, prev):
    """Solve one arm; `prev` in left-arm convention (5 angles) or None."""
    u = _unit(_to_body(_sub(elbow, shoulder), bx, by, bz, not left), scale * 1e-6)
    if u is None:
        return None  # elbow on the shoulder: nothing to follow, hold the arm
    f = _unit(_to_body(_sub(wrist, elbow), bx, by, bz, not left), scale * 1e-6)
    n = None
    if hand is not None:
        raw = _palm_normal(wrist, hand[0], hand[1], left)
        n = _unit(_to_body(raw, bx, by, bz, not left), scale * scale * 1e-9)
    return solve_left(u, f, n, prev)


def _mirror(angles):
    p, r, y, e, w = angles
    return (p, -r, -y, -e, -w)


def landmarks_to_vector(points, previous_vector=None, wrist_holds=None):
    """MediaPipe Pose landmarks -> np.ndarray (10,) of arm angles (ARM_JOINTS order), or None.

    `points`: (33, 3) metres in the camera's optical frame (or MediaPipe's world landmarks),
    NaN rows for landmarks not found. None when a needed landmark (shoulders, elbows, wrists,
    hips) is missing or the torso is degenerate (shoulders on top of each other, or hips and
    shoulders on one line). `previous_vector`: the last result, to resolve singularities; an
    arm whose elbow coincides with its shoulder holds it (or the rest pose).
    A hand whose landmarks cannot tell the palm's turn (core.wrist.hand_shape_ok) leaves its
    wrist yaw at the previous one (0 without); `wrist_holds`, a (left, right) pair of
    core.wrist.WristHold, instead holds each wrist at its last confident yaw.
    The result is finite and inside the limits, the elbow collision limit included.
    """
    pts = points if isinstance(points, np.ndarray) else np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or pts.shape[0] < 25:
        raise ValueError(f"landmarks have shape {pts.shape}: expected (33, 3) MediaPipe Pose "
                         "landmarks (x, y, z per row, NaN rows for landmarks not found)")
    rows = pts[RETARGET_ROWS].tolist()
    flat = [v for row in rows[:8] for v in row]
    for v in flat:
        if not _isfinite(v):
            return None
    origin = rows[0]
    big = max(map(abs, flat))
    if not 1e-100 < big < 1e100:
        if big == 0.0:
            return None
        # Rescale so huge or tiny inputs neither overflow nor underflow in the products.
        rows = [[(a - o) / big for a, o in zip(row, origin)] for row in rows]
    ls, rs, le, re, lw, rw, lh, rh = rows[:8]
    by, width = _unit_norm(_sub(ls, rs))
    if by is None:
        return None
    up = ((ls[0] + rs[0] - lh[0] - rh[0]) * 0.5, (ls[1] + rs[1] - lh[1] - rh[1]) * 0.5,
          (ls[2] + rs[2] - lh[2] - rh[2]) * 0.5)
    k = up[0] * by[0] + up[1] * by[1] + up[2] * by[2]
    bz = _unit((up[0] - k * by[0], up[1] - k * by[1], up[2] - k * by[2]), width * 1e-3)
    if bz is None:
        return None
    bx = (by[1] * bz[2] - by[2] * bz[1], by[2] * bz[0] - by[0] * bz[2], by[0] * bz[1] - by[1] * bz[0])

    prev = None
    if previous_vector is not None:
        prev = [float(v) for v in previous_vector]
        if len(prev) != 10 or not all(map(_isfinite, prev)):
            prev = None
        else:
            prev = clamp_list(prev)
    prev_l = tuple(prev[:5]) if prev is not None else None
    prev_r = _mirror(prev[5:]) if prev is not None else None
    lp, li, rp, ri = rows[8:]
    hand_l = (lp, li) if hand_shape_ok(le, lw, lp, li) else None
    hand_r = (rp, ri) if hand_shape_ok(re, rw, rp, ri) else None
    left = _arm(ls, le, lw, hand_l, bx, by, bz, width, True, prev_l)
    right = _arm(rs, re, rw, hand_r, bx, by, bz, width, False, prev_r)
    hold = prev if prev is not None else _REST
    out = list(left if left is not None else hold[:5]) + \
        list(_mirror(right) if right is not None else hold[5:])
    if not all(map(_isfinite, out)):
        return None
    if wrist_holds is not None:
        out[4] = wrist_holds[0].update(out[4], left is not None and hand_l is not None)
        out[9] = wrist_holds[1].update(out[9], right is not None and hand_r is not None)
    # Rounding at the limits only: the solver already picks reachable poses.
    return np.array(clamp_list(out))


def landmarks_to_angles(points, previous=None):
    """MediaPipe Pose landmarks -> dict of Pepper's ten arm angles (radians), or None.

    See `landmarks_to_vector`; `previous` is the last result (a dict with Pepper's joint names).
    """
    prev = angles_to_vector(previous) if previous is not None else None
    out = landmarks_to_vector(points, prev)
    return None if out is None else vector_to_angles(out)


_LAST = object()


class PepperRetargeter:
    """Retargeting for Pepper's arms: the one class to replace for another robot.

    core.arm_pipeline.ArmPipeline takes it as `retargeter` (the node, `peppertrace offline` and
    the benchmark all run through it). It keeps its last result and uses it as `previous`
    unless one is given. Another robot's retargeter offers the same `joint_names`,
    `to_vector`, `to_angles` and `reset`.
    """

    joint_names = ARM_JOINTS
    required_landmarks = REQUIRED_LANDMARKS

    def __init__(self):
        self.last = None
        self.wrist_holds = (WristHold(), WristHold())

    def reset(self):
        self.last = None
        for hold in self.wrist_holds:
            hold.reset()

    def to_vector(self, points, previous=_LAST):
        prev = self.last if previous is _LAST else previous
        if isinstance(prev, dict):
            prev = angles_to_vector(prev)
        out = landmarks_to_vector(points, prev, self.wrist_holds)
        if out is not None:
            self.last = out
        return out

    def to_angles(self, points, previous=_LAST):
        out = self.to_vector(points, previous)
        return None if out is None else vector_to_angles(out)
