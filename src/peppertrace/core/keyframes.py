"""Keyframe reduction and re-timing of one joint's samples on NAOqi's Bezier curve.

`reduce` is a Ramer-Douglas-Peucker by insertion measured on the curve NAOqi really plays
(core.bezier), not on straight lines: start with the first and last sample as keys, add the
sample farthest from the curve, and repeat until every sample is within the tolerance (or
until `max_keys` keys). Keys are always recorded samples, so they are inside the limits the
recording was clamped to.

`time_warp` stretches the time between samples wherever the curve between two keys would be
faster than allowed; every joint shares the warp, so the joints stay in step.
"""
import numpy as np

from . import bezier


def curve(times, values, keys):
    """(key times, key values, slopes) for the key sample indices `keys`."""
    kt, kq = times[keys], values[keys]
    return kt, kq, bezier.slopes(kt, kq)


def reduce(times, values, tolerance, max_keys=None, forced=()):
    """Sorted sample indices of the keys; `forced` indices are keys whatever the error."""
    t = np.asarray(times, float)
    q = np.asarray(values, float)
    n = len(t)
    if n <= 2:
        return np.arange(n)
    keys = sorted({0, n - 1, *(int(i) for i in forced if 0 <= i < n)})
    limit = n if max_keys is None else max(2, min(int(max_keys), n))
    while len(keys) < limit:
        k = np.array(keys)
        err = np.abs(bezier.evaluate(*curve(t, q, k), t) - q)
        err[k] = 0.0
        worst = int(np.argmax(err))
        if max_keys is None and err[worst] <= tolerance:
            break
        if err[worst] == 0.0:
            break
        keys = sorted(keys + [worst])
    return np.array(keys)


def max_error(times, values, keys):
    t = np.asarray(times, float)
    q = np.asarray(values, float)
    if len(t) == 0:
        return 0.0
    return float(np.max(np.abs(bezier.evaluate(*curve(t, q, np.asarray(keys)), t) - q)))


def speed_ratios(times, values, keys, vmax):
    """Peak curve speed over `vmax` for each segment between consecutive keys."""
    kt, kq, m = curve(np.asarray(times, float), np.asarray(values, float), np.asarray(keys))
    return bezier.segment_peak_speeds(kt, kq, m) / vmax


def time_warp(grid, stretches):
    """New times for the sorted time `grid` when each (a, b, factor) stretches [a, b].

    Overlapping stretches take the largest factor on each gap of the grid.
    """
    grid = np.asarray(grid, float)
    if len(grid) < 2:
        return grid.copy()
    factor = np.ones(len(grid) - 1)
    mids = 0.5 * (grid[1:] + grid[:-1])
    for a, b, f in stretches:
        inside = (mids > a) & (mids < b)
        factor[inside] = np.maximum(factor[inside], f)
    return np.concatenate([[grid[0]], grid[0] + np.cumsum(np.diff(grid) * factor)])
