"""The one command rule (core.command_rule) applied to an export, as to every path to Pepper.

- `rule_retime`: the recording's samples go through `CommandRule` one point at a time, as a
  replay would send them; where a sample comes sooner than its move allows, the rule
  stretches its gap, and every joint's samples take the same new time line;
- `curve_violations`: the gesture's Bezier curves sampled densely and judged by
  `command_rule.violations` (limits, elbow collision zone along the path, speed over each
  gap): the export writes nothing that fails it;
- `corner_samples` / `head_samples`: samples that keep the curves between keys out of the
  elbow collision zone and inside the head pitch table.
"""
import numpy as np

from . import head_limits
from .command_rule import COLLISION_PAIRS, HEAD_PITCH, HEAD_YAW, CommandRule, violations
from .pepper import COLLISION_ELBOW_ROLL, COLLISION_ELBOW_YAW, joint_limits, max_velocity

DENSE_STEP_S = 0.01


def _tables(names):
    return ({n: joint_limits(n) for n in names}, {n: max_velocity(n) for n in names})


def _grid_pose(src, names, grid):
    """Each joint's samples on the common time grid (held before its first sample)."""
    return np.column_stack([np.interp(grid, *src[n]) for n in names])


def rule_retime(src, speed_fraction):
    """(src on the rule's time line, samples the rule re-timed)."""
    names = list(src)
    grid = np.unique(np.concatenate([t for t, _ in src.values()]))
    if len(grid) < 2:
        return src, 0
    q = _grid_pose(src, names, grid)
    limits, vmax = _tables(names)
    rule = CommandRule(speed_fraction, joints=names, limits=limits, max_velocity=vmax)
    rule.seed(dict(zip(names, q[0])))
    new = [grid[0]]
    retimed = 0
    for k in range(1, len(grid)):
        result = rule.apply(names, [(q[k].tolist(), grid[k] - grid[k - 1])])
        if result.refused:    # the samples were checked on reading: this is a bug
            raise ValueError(f"the command rule refused a sample: {result.reason}")
        retimed += bool(result.retimed)
        new.append(new[-1] + result.points[-1][1])
    new = np.array(new)
    return {n: (np.interp(t, grid, new), v) for n, (t, v) in src.items()}, retimed


def corner_samples(src):
    """(src with corner samples, forced key indices per joint).

    Between two keys the curves of an elbow's yaw and roll are monotone, so they stay in the
    box the two poses span; where that box reaches into the collision zone (one pose past
    the yaw edge, the other past the roll edge), a sample at the zone's corner goes between
    them, and the three become keys: each half then stays on the allowed side.
    """
    src = dict(src)
    forced = {n: set() for n in src}
    for yaw, roll, sign in COLLISION_PAIRS:
        if yaw not in src or roll not in src:
            continue
        grid = np.unique(np.concatenate([src[yaw][0], src[roll][0]]))
        u = sign * np.interp(grid, *src[yaw])
        w = sign * np.interp(grid, *src[roll])
        past_yaw, past_roll = u >= COLLISION_ELBOW_YAW, w > COLLISION_ELBOW_ROLL
        cut = np.nonzero((past_yaw[:-1] & past_roll[1:]) | (past_roll[:-1] & past_yaw[1:]))[0]
        if not len(cut):
            continue
        times = grid[cut] + 0.5 * (grid[cut + 1] - grid[cut])
        keep = {}
        for n, corner in ((yaw, sign * COLLISION_ELBOW_YAW), (roll, sign * COLLISION_ELBOW_ROLL)):
            t = np.concatenate([grid, times])
            q = np.concatenate([np.interp(grid, *src[n]), np.full(len(times), corner)])
            order = np.argsort(t, kind="stable")
            keep[n] = (t[order], q[order])
        for n in (yaw, roll):
            src[n] = keep[n]
            t = keep[n][0]
            for a, c, b in zip(grid[cut], times, grid[cut + 1]):
                forced[n] |= {int(np.searchsorted(t, x)) for x in (a, c, b)}
    return src, forced


def head_samples(src):
    """src with each HeadPitch sample inside the range Aldebaran allows at the largest |HeadYaw|
    of it and its neighbours (core.head_limits).

    Between two consecutive keys the monotone curves stay in the box the two poses span, and
    the range narrows as |yaw| grows: a pitch allowed at the box's largest |yaw| is allowed
    everywhere in it. So where keys sit at consecutive samples (the refinement puts them there
    where a curve broke the rule), the curves keep to the table.
    """
    if HEAD_PITCH not in src:
        return src
    src = dict(src)
    t, pitch = src[HEAD_PITCH]
    if HEAD_YAW in src:
        yaw = np.abs(np.interp(t, *src[HEAD_YAW]))
        wide = np.maximum(yaw, np.maximum(np.r_[yaw[:1], yaw[:-1]], np.r_[yaw[1:], yaw[-1:]]))
    else:
        wide = np.full(len(t), np.nan)
    ranges = np.array([head_limits.pitch_range(y) for y in wide]).reshape(-1, 2)
    src[HEAD_PITCH] = (t, np.clip(pitch, ranges[:, 0], ranges[:, 1]))
    return src


def dense_points(gesture, step=DENSE_STEP_S):
    """[(positions, time from the first key)] along the curves, keys included."""
    start = min(float(t[0]) for t in gesture.times)
    grid = np.unique(np.concatenate([np.arange(start, gesture.duration, step),
                                     *gesture.times, [gesture.duration]]))
    q = np.column_stack([gesture.evaluate(n, grid) for n in gesture.names])
    return [(row.tolist(), float(t - start)) for row, t in zip(q, grid)]


def curve_violations(gesture, step=DENSE_STEP_S):
    points = dense_points(gesture, step)
    limits, vmax = _tables(gesture.names)
    return violations(gesture.names, points, gesture.speed_fraction,
                      previous=dict(zip(gesture.names, points[0][0])), joints=gesture.names,
                      limits=limits, max_velocity=vmax)
