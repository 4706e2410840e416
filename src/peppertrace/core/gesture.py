"""A recorded motion turned into a gesture a NAOqi app can play: trim, time-scale, keys.

`Motion` holds each commanded joint's recorded samples (seconds from the first command),
already made safe: non-finite values dropped, angles clamped into Pepper's limits and the
elbow collision limit. `build_gesture` turns it into per-joint Bezier keys (core.keyframes)
that

- start after a lead-in long enough to reach the first pose from anywhere inside the limits
  (NAOqi moves from wherever the robot is to the first key),
- strictly increase in time, each joint on its own times (angleInterpolationBezier and
  .qianim both allow that),
- follow the recording within the tolerance,
- never ask a joint for more than `speed_fraction` of its maximum speed anywhere on the
  curve: where the recording (or the time scale) is faster, the time between its samples is
  stretched, for every joint alike, and the gesture says so in `warnings`.
"""
import math
from dataclasses import dataclass, field

import numpy as np

from . import bezier, keyframes
from .pepper import COLLISION_ELBOW_ROLL, COLLISION_ELBOW_YAW, joint_limits, max_velocity

DEFAULT_TOLERANCE_DEG = 2.0
# Pairs (elbow yaw, elbow roll, sign) of Aldebaran's collision limit (core.pepper).
_COLLISION_PAIRS = (("LElbowYaw", "LElbowRoll", -1.0), ("RElbowYaw", "RElbowRoll", 1.0))
# Peak speed of a cubic Hermite move between two poses at rest is 1.5 x the mean speed.
_REST_TO_REST_PEAK = 1.5
_MARGIN = 1.001


class GestureError(ValueError):
    """A motion or option that cannot make a gesture; the message says what to do."""


@dataclass
class Motion:
    """Per joint (times, angles) in Pepper's joint names; what safety changed on reading."""
    tracks: dict
    clamped: int = 0
    refused: int = 0
    ignored: tuple = ()
    # How many commands the source holds, where it can tell exactly (the skeletal model stamps
    # both arms' messages of one command with its camera frame's stamp); None: count by time.
    commands: int = None

    @property
    def names(self):
        return list(self.tracks)

    @property
    def duration(self):
        ends = [t[-1] for t, _ in self.tracks.values() if len(t)]
        return max(ends) if ends else 0.0


def motion_from_samples(samples):
    """[(time, names, positions)] (one per command, any order) -> Motion.

    Times become seconds from the first command; unknown joint names are ignored (listed in
    `ignored`); a command's non-finite angles are dropped; the rest is clamped.
    """
    samples = sorted(samples, key=lambda s: s[0])
    if not samples:
        raise GestureError("no commands to export")
    t0 = samples[0][0]
    series, ignored = {}, set()
    clamped = refused = 0
    for t, names, positions in samples:
        values = {}
        for name, v in zip(names, positions):
            try:
                lo, hi = joint_limits(name)
            except KeyError:
                ignored.add(name)
                continue
            v = float(v)
            if not math.isfinite(v):
                refused += 1
                continue
            values[name] = min(max(v, lo), hi)
        changed = any(values[n] != float(v) for n, v in zip(names, positions) if n in values)
        changed |= _collision_clamp(values)
        clamped += bool(changed)
        for name, v in values.items():
            ts, qs = series.setdefault(name, ([], []))
            if ts and t - t0 <= ts[-1]:
                qs[-1] = v     # two commands at one stamp: the later one stands
                continue
            ts.append(t - t0)
            qs.append(v)
    order = sorted(series, key=_joint_order)
    tracks = {n: (np.array(series[n][0]), np.array(series[n][1])) for n in order}
    return Motion(tracks, clamped, refused, tuple(sorted(ignored)))


def _joint_order(name):
    from .pepper import ARM_JOINTS
    return (ARM_JOINTS.index(name), name) if name in ARM_JOINTS else (len(ARM_JOINTS), name)


def _collision_clamp(values):
    changed = False
    for yaw, roll, sign in _COLLISION_PAIRS:
        if yaw in values and roll in values and sign * values[yaw] >= COLLISION_ELBOW_YAW \
                and sign * values[roll] > COLLISION_ELBOW_ROLL:
            values[roll] = sign * COLLISION_ELBOW_ROLL
            changed = True
    return changed


def trim_and_scale(motion, start=None, end=None, speed=1.0):
    """The part [start, end] (seconds from the first command) played `speed` times faster,
    its times again from 0."""
    if speed is None:
        speed = 1.0
    if not (isinstance(speed, (int, float)) and math.isfinite(speed) and speed > 0):
        raise GestureError(f"--speed {speed}: expected a number above 0 (2 = twice as fast)")
    start = 0.0 if start is None else float(start)
    end = motion.duration if end is None else float(end)
    if not (math.isfinite(start) and math.isfinite(end)) or start < 0:
        raise GestureError(f"--start {start:g}: expected seconds from the first command (>= 0)")
    if start >= end:
        raise GestureError(f"--start {start:g} is not before --end {end:g}: the part to export "
                           f"is empty (the recording lasts {motion.duration:.2f} s)")
    if start > motion.duration:
        raise GestureError(f"--start {start:g} is after the end of the recording "
                           f"({motion.duration:.2f} s)")
    tracks = {}
    for name, (t, q) in motion.tracks.items():
        sel = (t >= start - 1e-9) & (t <= end + 1e-9)
        if sel.any():
            tracks[name] = ((t[sel] - start) / speed, q[sel].copy())
    if not tracks:
        raise GestureError(f"no command between --start {start:g} and --end {end:g} s")
    # Times again from the first kept command, so the lead-in is the only pause before it.
    first = min(t[0] for t, _ in tracks.values())
    tracks = {n: (t - first, q) for n, (t, q) in tracks.items()}
    return Motion(tracks, motion.clamped, motion.refused, motion.ignored)


@dataclass
class Gesture:
    """Per joint key times (s, > 0), angles and slopes; `source` is the recording on the
    gesture's time line (after lead-in and any re-timing), for checks and plots."""
    names: list
    times: list
    angles: list
    slopes: list
    lead_in_s: float
    speed_fraction: float
    tolerance: float
    source: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)
    stretch: float = 1.0
    errors: dict = field(default_factory=dict)

    @property
    def duration(self):
        return max(float(t[-1]) for t in self.times)

    def handles(self, i):
        """(left, right) handle arrays, (keys, 2) each: (dt, dA) relative to each key."""
        return bezier.handles(self.times[i], self.slopes[i])

    def evaluate(self, name, t):
        i = self.names.index(name)
        return bezier.evaluate(self.times[i], self.angles[i], self.slopes[i], t)

    def key_count(self):
        return sum(len(t) for t in self.times)


def lead_in_time(names, speed_fraction):
    """Seconds to reach any pose from any other inside the limits, at rest at both ends."""
    need = [_REST_TO_REST_PEAK * (joint_limits(n)[1] - joint_limits(n)[0])
            / (max_velocity(n) * speed_fraction) for n in names]
    return math.ceil(max(need) * 20.0) / 20.0


def build_gesture(motion, tolerance=math.radians(DEFAULT_TOLERANCE_DEG), max_keys=None,
                  speed_fraction=1.0, lead_in=None):
    """Keys for every joint of `motion`; `max_keys` per joint instead of the tolerance."""
    from .gesture_rule import (corner_samples, curve_violations, dense_points, head_samples,
                               rule_retime)

    if not 0 < speed_fraction <= 1:
        raise GestureError(f"speed fraction {speed_fraction!r}: expected a number in (0, 1]")
    if max_keys is not None and max_keys < 1:
        raise GestureError(f"--keyframes {max_keys}: expected auto or a number of keys >= 1")
    names = motion.names
    if not names:
        raise GestureError("the motion commands no joint of Pepper's")
    lead = lead_in_time(names, speed_fraction) if lead_in is None else float(lead_in)
    if lead <= 0:
        raise GestureError(f"lead-in {lead:g} s: expected more than 0 (keys start after 0)")
    src = {n: (t + lead, q) for n, (t, q) in motion.tracks.items()}
    planned = max(t[-1] for t, _ in src.values())
    src, _ = rule_retime(head_samples(src), speed_fraction)
    src, forced = corner_samples(src)
    for attempt in range(6):
        src, keys = _fit(src, names, tolerance, max_keys, speed_fraction, forced, lead)
        g = _gesture(src, keys, names, lead, speed_fraction, tolerance)
        bad = curve_violations(g)
        if not bad:
            break
        if any(v.kind == "speed" for v in bad):
            src = {n: (lead + (t - lead) * 1.02, q) for n, (t, q) in src.items()}
            continue
        times = [p[1] for p in dense_points(g)]
        start = min(float(t[0]) for t in g.times)
        for v in bad:
            _force_near(src, forced, _pair_of(v.joint), start + times[max(v.point - 1, 0)],
                        0.1 * 2 ** attempt)
    else:
        raise GestureError("the gesture still breaks the command rule after refining: "
                           + "; ".join(str(v) for v in bad[:3]))
    final = max(t[-1] for t, _ in src.values())
    g.stretch = (final - lead) / (planned - lead) if planned > lead else 1.0
    if g.stretch > 1.0 + 1e-6:
        g.warnings.append(f"the motion is faster than {speed_fraction:g} x Pepper's maximum "
                          f"joint speed in places: re-timed those parts, {planned - lead:.2f} s"
                          f" -> {final - lead:.2f} s (play it slower with --speed below 1)")
    worst = max(g.errors.values())
    if worst > tolerance + 1e-9:
        g.warnings.append(f"{max_keys} keys per joint follow the recording within "
                          f"{math.degrees(worst):.1f} deg, more than the "
                          f"{math.degrees(tolerance):g} deg tolerance: use --keyframes auto or "
                          "more keys")
    return g


def _fit(src, names, tolerance, max_keys, speed_fraction, forced, lead):
    """Keys per joint, the time line stretched until no curve segment is too fast."""
    vmax = {n: max_velocity(n) * speed_fraction for n in names}
    keys = {}
    for _ in range(8):
        keys = {n: keyframes.reduce(*src[n], tolerance, max_keys, forced[n]) for n in names}
        stretches = []
        for n in names:
            t, _ = src[n]
            r = keyframes.speed_ratios(*src[n], keys[n], vmax[n])
            k = keys[n]
            stretches += [(t[k[i]], t[k[i + 1]], ri * _MARGIN) for i, ri in enumerate(r) if ri > 1]
        if not stretches:
            return src, keys
        src = _warp(src, stretches)
    # Still too fast after refining: one uniform stretch keeps the shape and the errors.
    worst = max(float(np.max(keyframes.speed_ratios(*src[n], keys[n], vmax[n]), initial=0))
                for n in names)
    if worst > 1:
        src = {n: (lead + (t - lead) * worst * _MARGIN, q) for n, (t, q) in src.items()}
    return src, keys


def _gesture(src, keys, names, lead, speed_fraction, tolerance):
    g = Gesture(names, [], [], [], lead, speed_fraction, tolerance, src)
    for n in names:
        kt, kq, m = keyframes.curve(*src[n], keys[n])
        g.times.append(kt)
        g.angles.append(kq)
        g.slopes.append(m)
        g.errors[n] = keyframes.max_error(*src[n], keys[n])
    return g


def _pair_of(joint):
    for yaw, roll, _ in _COLLISION_PAIRS + (("HeadYaw", "HeadPitch", 0.0),):
        if joint in (yaw, roll):
            return (yaw, roll)
    return (joint,)


def _force_near(src, forced, joints, when, window):
    """Every sample within `window` s of `when` becomes a key of `joints`: between keys
    that are consecutive samples, with corners inserted (core.gesture_rule.corner_samples),
    the monotone curves cannot cut the collision zone."""
    for n in joints:
        if n in src:
            t = src[n][0]
            near = np.nonzero(np.abs(t - when) <= window)[0].tolist()
            i = int(np.argmin(np.abs(t - when)))
            forced[n] |= {max(i - 1, 0), i, min(i + 1, len(t) - 1), *near}


def _warp(src, stretches):
    grid = np.unique(np.concatenate([t for t, _ in src.values()]))
    new = keyframes.time_warp(grid, stretches)
    return {n: (np.interp(t, grid, new), q) for n, (t, q) in src.items()}


def check(gesture, tol=1e-9):
    """Problems that would make NAOqi refuse the gesture or Pepper unsafe ([] when none)."""
    problems = []
    for n, t, q, m in zip(gesture.names, gesture.times, gesture.angles, gesture.slopes):
        lo, hi = joint_limits(n)
        if len(t) == 0:
            problems.append(f"{n}: no key")
            continue
        if t[0] <= 0 or np.any(np.diff(t) <= 0):
            problems.append(f"{n}: key times must start after 0 and strictly increase")
        if np.any(q < lo - tol) or np.any(q > hi + tol) or not np.all(np.isfinite(q)):
            problems.append(f"{n}: a key is outside [{lo}, {hi}]")
        peak = bezier.segment_peak_speeds(t, q, m)
        vmax = max_velocity(n) * gesture.speed_fraction
        if np.any(peak > vmax * (1 + 1e-6)):
            problems.append(f"{n}: {float(np.max(peak)):.2f} rad/s between keys, over "
                            f"{vmax:.2f} rad/s")
    return problems
