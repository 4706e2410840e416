"""Pepper's wrist yaw from the human palm: the URDF's zero, the angle, and a hold for poor hands.

Zero: at LWristYaw 0 Pepper's left palm faces the wrist frame's -z (PALM_NORMAL_AT_ZERO). This
is what the URDF says: the finger joints (LFinger*, mimicking LHand; LHand 0 = closed) turn
about the wrist frame's -y, and closing curls the fingertips toward -z. The right hand is the
same in its own frame (-z again), so in the mirrored, left-convention frame that
core.arm_ik solves the right arm in, the constant is the same. test_wrist.py derives the
normal from qibullet's pepper.urdf and checks it against this constant.

So Pepper's Stand (LElbowYaw -1.22, LWristYaw 0) has its palms toward the thighs, and a
relaxed human arm (elbow bent forward, palm toward the thigh) gives a wrist yaw near 0; a
palm turned forward or up is about a quarter turn either way. (Until issue 16 the code took
-y as the zero: every relaxed hand came out ~90 deg off, at the joint limit.)

Poor hands: MediaPipe Pose's pinky and index landmarks of a small, blurred or hidden hand are
guesses, and the palm normal from them points anywhere (often out of reach, so a wrist yaw at
a limit). `hand_confident` judges that from the landmarks' geometry (and visibility when
given); `WristHold` keeps one arm's last confident wrist yaw for such frames (0 before the
first), so a wrist never goes to a limit because its hand could not be seen.
"""
import math

import numpy as np

from .landmarks import L_ELBOW, L_INDEX, L_PINKY, L_WRIST, R_ELBOW, R_INDEX, R_PINKY, R_WRIST
from .pepper import JOINT_LIMITS

# Pepper's palm normal (out of the palm) at WristYaw 0, in the wrist frame (x along the
# forearm), left arm; the right arm's in its mirrored frame is the same vector.
PALM_NORMAL_AT_ZERO = (0.0, 0.0, -1.0)

# Hand landmarks (MediaPipe Pose world landmarks) that can tell the palm's turn: the mean of
# wrist->pinky and wrist->index between these fractions of the forearm (real hands: 0.17..0.39
# on the Pose2Sim views, 5th..95th percentile), and the angle pinky-wrist-index between these
# (real hands: 10..37 deg median range; a collapsed hand gives ~0, a wild guess > 60).
MIN_HAND_RATIO, MAX_HAND_RATIO = 0.12, 0.7
MIN_SPREAD_RAD, MAX_SPREAD_RAD = math.radians(6.0), math.radians(60.0)
# Below this (visibility of wrist, pinky and index, when visibility is given) a hand is poor.
MIN_HAND_VISIBILITY = 0.6
# The palm normal's part across the forearm (unit normal) below which its turn is not visible.
MIN_ACROSS = 0.3

_WYAW_LO, _WYAW_HI = JOINT_LIMITS["LWristYaw"]
_HAND_ROWS = {"L": (L_ELBOW, L_WRIST, L_PINKY, L_INDEX), "R": (R_ELBOW, R_WRIST, R_PINKY, R_INDEX)}
_TWO_PI = 2.0 * math.pi


def _wrap(a):
    a = math.fmod(a + math.pi, _TWO_PI)
    if a <= 0.0:
        a += _TWO_PI
    return a - math.pi


def _clamp_arc(a, lo, hi, prefer=None, tie=math.radians(0.5)):
    """The angle in [lo, hi] nearest `a` on the circle; `prefer` breaks a near-tie."""
    a = _wrap(a)
    if lo <= a <= hi:
        return a
    d_lo, d_hi = abs(_wrap(a - lo)), abs(_wrap(a - hi))
    if prefer is not None and abs(d_lo - d_hi) < tie:
        return lo if abs(prefer - lo) < abs(prefer - hi) else hi
    return lo if d_lo < d_hi else hi


def yaw_from_normal(ny, nz):
    """Wrist yaw (unclamped, (-pi, pi]) that turns PALM_NORMAL_AT_ZERO onto (0, ny, nz).

    (ny, nz): the human palm normal in the wrist-yaw joint's frame at yaw 0; the joint turns
    about x, so Rx(w) (0, 0, -1) = (0, sin w, -cos w).
    """
    return math.atan2(ny, -nz)


def wrist_yaw(frame_x, frame_y, frame_z, elbow_yaw, bend, n, prev):
    """Left-convention wrist yaw that turns Pepper's palm toward the human palm normal `n`.

    frame_*: the elbow-yaw joint frame's axes (body frame), elbow_yaw and bend (= -LElbowRoll)
    of the solved arm; `n` the unit palm normal (body frame) or None. Where the palm cannot
    tell (no normal, or a normal along the forearm) the result is `prev`, else 0.
    """
    fallback = prev if prev is not None else 0.0
    if n is None:
        return fallback
    nx = frame_x[0] * n[0] + frame_x[1] * n[1] + frame_x[2] * n[2]
    ny = frame_y[0] * n[0] + frame_y[1] * n[1] + frame_y[2] * n[2]
    nz = frame_z[0] * n[0] + frame_z[1] * n[1] + frame_z[2] * n[2]
    c, s = math.cos(elbow_yaw), math.sin(elbow_yaw)
    ny, nz = c * ny + s * nz, -s * ny + c * nz       # undo the elbow yaw (about x)
    c, s = math.cos(-bend), math.sin(-bend)
    ny = -s * nx + c * ny                            # undo the elbow roll (about z)
    if math.hypot(ny, nz) < MIN_ACROSS:
        return fallback
    return _clamp_arc(yaw_from_normal(ny, nz), _WYAW_LO, _WYAW_HI, prefer=prev)


def hand_confident(points, side, visibility=None):
    """True when MediaPipe's hand landmarks of arm `side` ("L"/"R") can tell the palm's turn.

    `points`: (33, 3) landmarks (NaN rows missing); `visibility`: (33,) or None. A hand is
    poor when a landmark is missing or less visible than MIN_HAND_VISIBILITY, when it is tiny
    or huge against the forearm, or when pinky and index collapse onto one line from the
    wrist (or splay wider than a real hand).
    """
    e, w, p, i = _HAND_ROWS[side]
    if visibility is not None:
        vis = np.asarray(visibility, dtype=float)
        if not (min(vis[w], vis[p], vis[i]) >= MIN_HAND_VISIBILITY):
            return False
    rows = np.asarray(points, dtype=float)[[e, w, p, i]].tolist()
    return hand_shape_ok(*rows)


def hand_shape_ok(elbow, wrist, pinky, index):
    """hand_confident's geometric part on four 3-sequences (plain floats: per-frame cost)."""
    for v in (elbow, wrist, pinky, index):
        if not (math.isfinite(v[0]) and math.isfinite(v[1]) and math.isfinite(v[2])):
            return False
    fore = math.dist(wrist, elbow)
    a = (pinky[0] - wrist[0], pinky[1] - wrist[1], pinky[2] - wrist[2])
    b = (index[0] - wrist[0], index[1] - wrist[1], index[2] - wrist[2])
    na, nb = math.hypot(*a), math.hypot(*b)
    if not (fore > 0.0 and na > 0.0 and nb > 0.0):
        return False
    ratio = 0.5 * (na + nb) / fore
    if not MIN_HAND_RATIO <= ratio <= MAX_HAND_RATIO:
        return False
    norms = na * nb
    if not norms > 0.0:     # two tiny spans (1e-200 m) underflow to 0: no hand to judge
        return False
    cos = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / norms
    spread = math.acos(max(-1.0, min(1.0, cos)))
    return MIN_SPREAD_RAD <= spread <= MAX_SPREAD_RAD


class WristHold:
    """One arm's wrist yaw through frames whose hand is poor: the last confident value, or 0.

    `update(yaw, confident)` returns `yaw` when the hand was confident (and remembers it),
    else the last confident yaw (0 before the first, or after `reset`): never a limit that a
    guessed palm would have clamped to.
    """

    def __init__(self):
        self.value = None

    def reset(self):
        self.value = None

    def update(self, yaw, confident):
        if confident and yaw is not None and math.isfinite(yaw):
            self.value = float(yaw)
            return self.value
        return self.value if self.value is not None else 0.0
