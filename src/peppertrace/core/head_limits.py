"""Pepper's head pitch range, which narrows as the head turns (Aldebaran's documentation).

Source: Aldebaran's Pepper joint documentation (doc.aldebaran.com, Pepper "Joints", head):
HeadPitch -40.5 .. +25.5 deg with the head straight; at |HeadYaw| >= 91.4 deg only
-35 .. +13.5 deg (the head's shell meets the shoulders). Only these two rows are documented,
so between them the bounds are interpolated linearly in |HeadYaw|: a straight line between
the two documented ranges, never wider than either end. Beyond the last row the last range
holds. More rows (if Aldebaran's table is found in full) go into HEAD_PITCH_TABLE.

The allowed set {(yaw, pitch)} is convex on each piece between two rows (and across yaw 0,
where the bounds bend the convex way), but not across a row at |yaw| > 0: a straight move from
a narrow-range pose to a wide-range one can leave the range at the row. `crossings` gives the
points of a straight move where it passes a row, so the command rule can put a waypoint there
and each leg stays inside one convex piece.
"""
import math

import numpy as np

# (|HeadYaw| deg, lowest HeadPitch deg, highest HeadPitch deg), |yaw| increasing.
HEAD_PITCH_TABLE = (
    (0.0, -40.5, 25.5),
    (91.4, -35.0, 13.5),
)

_YAW = [math.radians(r[0]) for r in HEAD_PITCH_TABLE]
_LO = [math.radians(r[1]) for r in HEAD_PITCH_TABLE]
_HI = [math.radians(r[2]) for r in HEAD_PITCH_TABLE]
# Where the bounds bend the non-convex way: the rows after the first.
BREAKS = tuple(y for y in _YAW if y > 0)
# The range that holds whatever the yaw (used when the yaw is not known).
NARROWEST = (max(_LO), min(_HI))


def _interp(x, xs, ys):
    if x <= xs[0]:
        return ys[0]
    for (x0, y0), (x1, y1) in zip(zip(xs, ys), zip(xs[1:], ys[1:])):
        if x <= x1:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    return ys[-1]


def pitch_range(yaw):
    """(lowest, highest) HeadPitch in rad allowed at HeadYaw `yaw` (rad); the narrowest range
    when `yaw` is None or not finite."""
    if yaw is None or not math.isfinite(yaw):
        return NARROWEST
    a = abs(yaw)
    return _interp(a, _YAW, _LO), _interp(a, _YAW, _HI)


def pitch_ranges(yaws, unknown=NARROWEST):
    """pitch_range over an array of HeadYaw (rad): arrays (lowest, highest), with `unknown`
    (a (low, high) pair) where a yaw is not finite. One np.interp per bound, for a plot's
    whole buffer at each redraw."""
    a = np.abs(np.asarray(yaws, dtype=float))
    known = np.isfinite(a)
    return (np.where(known, np.interp(a, _YAW, _LO), unknown[0]),
            np.where(known, np.interp(a, _YAW, _HI), unknown[1]))


def inside(yaw, pitch, tol=1e-9):
    lo, hi = pitch_range(yaw)
    return lo - tol <= pitch <= hi + tol


def clamp_pitch(yaw, pitch):
    lo, hi = pitch_range(yaw)
    return min(max(pitch, lo), hi)


def max_abs_yaw(pitch, yaw_limit):
    """The largest |HeadYaw| <= yaw_limit at which `pitch` is allowed (0 when none is)."""
    if inside(yaw_limit, pitch):
        return yaw_limit
    lo, hi = 0.0, yaw_limit
    if not inside(0.0, pitch):
        return 0.0
    # The range narrows monotonically with |yaw|: bisect for the edge.
    for _ in range(60):
        mid = (lo + hi) / 2
        if inside(mid, pitch, tol=0.0):
            lo = mid
        else:
            hi = mid
    return lo


def crossings(yaw_a, yaw_b):
    """Fractions s in (0, 1) where the straight yaw move yaw_a -> yaw_b passes |yaw| = a row
    of the table after the first, in increasing order."""
    out = []
    if yaw_a == yaw_b:
        return out
    for y in BREAKS:
        for edge in (y, -y):
            s = (edge - yaw_a) / (yaw_b - yaw_a)
            if 1e-12 < s < 1 - 1e-12:
                out.append(s)
    return sorted(out)
