"""The curve NAOqi plays between two keys of angleInterpolationBezier and of a .qianim.

A key is (time, angle) with a left and a right handle; between keys i and i+1 NAOqi follows
the cubic Bezier P0 = key i, P1 = key i + its right handle, P2 = key i+1 + its left handle,
P3 = key i+1. With every handle a third of the gap to the neighbouring key in time (as
Choregraphe writes them), time is linear in the Bezier parameter and the curve is the cubic
Hermite curve through the keys with slope m at each key: handle = (+-gap/3, +-m*gap/3).

Slopes are PCHIP's (Fritsch-Butland weighted harmonic mean of the neighbouring secants, zero
at extrema and at both ends): the curve is monotone between keys, so it never leaves the
range of its two keys (keys inside the joint limits keep the whole curve inside them), and
the gesture starts and ends at rest.
"""
import numpy as np


def slopes(times, values):
    """PCHIP slopes (value units per second) at each key; 0 at the first and the last."""
    t = np.asarray(times, float)
    q = np.asarray(values, float)
    m = np.zeros_like(q)
    if len(t) < 3:
        return m
    h = np.diff(t)
    d = np.diff(q) / h
    h0, h1, d0, d1 = h[:-1], h[1:], d[:-1], d[1:]
    same = (d0 * d1) > 0
    w1, w2 = 2 * h1 + h0, h1 + 2 * h0
    with np.errstate(divide="ignore", invalid="ignore"):
        inner = (w1 + w2) / (w1 / d0 + w2 / d1)
    m[1:-1] = np.where(same, inner, 0.0)
    return m


def handles(times, slope):
    """((left dt, left dA), (right dt, right dA)) per key, relative to the key.

    The first key's left handle spans the gap from time 0 (NAOqi starts from where the robot
    is); the last key's right handle mirrors its left gap (nothing follows it).
    """
    t = np.asarray(times, float)
    m = np.asarray(slope, float)
    left_gap = np.diff(np.concatenate([[0.0], t]))
    right_gap = np.concatenate([np.diff(t), left_gap[-1:]]) if len(t) else left_gap
    left = np.stack([-left_gap / 3.0, -m * left_gap / 3.0], -1)
    right = np.stack([right_gap / 3.0, m * right_gap / 3.0], -1)
    return left, right


def evaluate(times, values, slope, t):
    """The curve at time(s) `t`; before the first key it holds the first value, after the
    last the last (the segment from the robot's own pose is NAOqi's, not ours)."""
    kt = np.asarray(times, float)
    kq = np.asarray(values, float)
    km = np.asarray(slope, float)
    t = np.asarray(t, float)
    if len(kt) == 1:
        return np.full_like(t, kq[0])
    i = np.clip(np.searchsorted(kt, t, side="right") - 1, 0, len(kt) - 2)
    h = kt[i + 1] - kt[i]
    s = np.clip((t - kt[i]) / h, 0.0, 1.0)
    s2, s3 = s * s, s * s * s
    return ((2 * s3 - 3 * s2 + 1) * kq[i] + (s3 - 2 * s2 + s) * h * km[i]
            + (-2 * s3 + 3 * s2) * kq[i + 1] + (s3 - s2) * h * km[i + 1])


def segment_peak_speeds(times, values, slope):
    """Peak |d angle / dt| on each segment between keys (len(times) - 1 values).

    The derivative of a cubic Hermite segment is a quadratic in s: its largest magnitude on
    [0, 1] is at an end or at the vertex.
    """
    t = np.asarray(times, float)
    q = np.asarray(values, float)
    m = np.asarray(slope, float)
    if len(t) < 2:
        return np.zeros(0)
    h = np.diff(t)
    d = np.diff(q) / h
    m0, m1 = m[:-1], m[1:]
    # v(s) = a s^2 + b s + c (rad/s)
    a = 3 * (m0 + m1) - 6 * d
    b = 6 * d - 4 * m0 - 2 * m1
    c = m0
    peak = np.maximum(np.abs(m0), np.abs(m1))
    with np.errstate(divide="ignore", invalid="ignore"):
        sv = np.where(a != 0, -b / (2 * a), -1.0)
    inside = (sv > 0) & (sv < 1)
    vv = a * sv * sv + b * sv + c
    return np.where(inside, np.maximum(peak, np.abs(vv)), peak)
