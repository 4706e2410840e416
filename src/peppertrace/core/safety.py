"""The live path's per-frame safety stage: limits, the elbow collision limit, speed, NaN refusal.

`SafetyStage.apply(vector10, t)` returns the command to send and a SafetyReport saying what
it changed. Order: refuse non-finite input, clamp to the limits (collision limit included,
with the one command rule's clamp: peppertrace.core.command_rule), then limit each joint's
speed to `speed_fraction` of its maximum over the image time since the last command, keeping
the speed-limited step out of the collision zone. Limiting the position (not the time) is
what a live stream needs: the next frame's command would replace a re-timed one anyway. What
is published then still goes through CommandRule.apply (ArmPipeline.trajectories), which
gives each message the time its move needs from the previous command or the measured pose.

Refused input (NaN/inf anywhere) holds the last safe command. Before any safe command exists
there is nothing safe to hold, so the stage answers None for the command (and says so in the
report): the caller sends nothing, which is what the robot's own controllers do best. We do
not invent REST_POSTURE here, because jumping to it from wherever the arm really is could
be the fastest move of the session; the replay helper moves there with a minimum-jerk
trajectory (peppertrace.core.trajectory) when it is wanted.
"""
import math
from dataclasses import dataclass, field

import numpy as np

from .command_rule import CommandRule
from .pepper import (ARM_JOINTS, COLLISION_ELBOW_ROLL, COLLISION_ELBOW_YAW,
                     MAX_VELOCITY_VECTOR, clamp_to_limits)

_EDGE = COLLISION_ELBOW_YAW - 1e-6
_isfinite = math.isfinite


def _keep_out_of_collision(v, last):
    """A speed-limited step may enter the collision zone (elbow yaw past 60 deg while the
    roll is still past 78 deg): then the yaw waits at the zone's edge until the roll is out,
    instead of the roll jumping (both moves stay within their speed steps)."""
    for yaw, roll, sign in ((2, 3, -1.0), (7, 8, 1.0)):
        if sign * v[yaw] >= COLLISION_ELBOW_YAW and sign * v[roll] > COLLISION_ELBOW_ROLL:
            if sign * last[yaw] < COLLISION_ELBOW_YAW:
                v[yaw] = sign * _EDGE
            else:
                v[roll] = sign * COLLISION_ELBOW_ROLL


@dataclass
class SafetyReport:
    """What one `apply` changed. Joint lists use Pepper's names."""

    clamped: list = field(default_factory=list)
    speed_limited: list = field(default_factory=list)
    refused: bool = False
    reason: str = ""

    @property
    def changed(self):
        return self.refused or bool(self.clamped) or bool(self.speed_limited)


class SafetyStage:
    """Clamp, speed-limit and refuse; counts what it did in `counters`."""

    def __init__(self, speed_fraction=0.5, max_velocity=None):
        if not 0 < speed_fraction <= 1:
            raise ValueError(f"safety.speed_fraction = {speed_fraction!r}: expected a number "
                             "in (0, 1] (the fraction of each joint's maximum speed)")
        self.speed_fraction = float(speed_fraction)
        self.rule = CommandRule(speed_fraction, allow_unseeded=True)
        vmax = MAX_VELOCITY_VECTOR if max_velocity is None else np.asarray(max_velocity, float)
        self.max_step_speed = vmax * self.speed_fraction
        self._max_step_speed = self.max_step_speed.tolist()
        self._limits = [self.rule.limits[j] for j in ARM_JOINTS]
        self.last_list = None
        self.last = None
        self.last_t = None
        self._first_dt = None
        self.counters = {"commands": 0, "refused": 0, "clamped": 0, "speed_limited": 0}

    def reset(self, last_command=None, t=None, first_dt=None):
        """Start again; with `last_command`, from where the robot is (e.g. its joint states).

        `t` is the time of `last_command` on the frames' clock; when it is not known (a
        measured pose), `first_dt` is taken as the time before the first command (e.g. one
        frame period), so that the first step from the measured pose is speed-limited too.
        """
        self.last = None
        self.last_t = None
        self._first_dt = None
        if last_command is not None:
            v = np.array(last_command, dtype=float)
            if v.shape == (10,) and np.all(np.isfinite(v)):
                self.last = clamp_to_limits(v)
                self.last_list = self.last.tolist()
                self.last_t = t
                self._first_dt = first_dt if t is None else None

    def apply(self, vector, t):
        """(command 10-vector or None, SafetyReport) for the wanted angles `vector` at time t."""
        report = SafetyReport()
        # Plain floats: for one 10-vector a Python loop beats a dozen numpy calls.
        try:
            if isinstance(vector, np.ndarray) and vector.dtype == np.float64:
                x = vector.ravel().tolist()
            else:
                x = [float(v) for v in np.ravel(vector)]
        except (TypeError, ValueError):
            x = []
        if len(x) != 10 or not all(map(_isfinite, x)):
            return self._refuse(x, report)
        c = self._clamp(x)
        report.clamped = [j for j, a, b in zip(ARM_JOINTS, x, c) if a != b]
        dt = None
        if self.last is not None and self.last_t is not None:
            dt = float(t) - self.last_t
        elif self.last is not None and self._first_dt is not None:
            dt = self._first_dt
        if dt is not None:
            dt = dt if dt > 0.0 else 0.0
            last = self.last_list
            limited = []
            for v, l, vmax in zip(c, last, self._max_step_speed):
                step = vmax * dt
                limited.append(l - step if v < l - step else (l + step if v > l + step else v))
            _keep_out_of_collision(limited, last)
            report.speed_limited = [j for j, a, b in zip(ARM_JOINTS, c, limited) if a != b]
            c = limited
        self.last_list = c
        self.last = np.array(c)
        self.last_t = float(t)
        self.counters["commands"] += 1
        self.counters["clamped"] += bool(report.clamped)
        self.counters["speed_limited"] += bool(report.speed_limited)
        return self.last.copy(), report

    def _clamp(self, x):
        """The command rule's clamp (CommandRule.clamp: limits, then the elbow collision limit,
        the roll giving way) on the ten angles as a list: its dicts cost more per frame."""
        c = [min(max(v, lo), hi) for v, (lo, hi) in zip(x, self._limits)]
        if -c[2] >= COLLISION_ELBOW_YAW and -c[3] > COLLISION_ELBOW_ROLL:
            c[3] = -COLLISION_ELBOW_ROLL
        if c[7] >= COLLISION_ELBOW_YAW and c[8] > COLLISION_ELBOW_ROLL:
            c[8] = COLLISION_ELBOW_ROLL
        return c

    def _refuse(self, x, report):
        report.refused = True
        if len(x) == 10:
            bad = [j for j, v in zip(ARM_JOINTS, x) if not _isfinite(v)]
            report.reason = f"refused non-finite angles ({', '.join(bad)})"
        else:
            report.reason = (f"refused a vector of {len(x)} numbers: expected 10 angles "
                             "in ARM_JOINTS order")
        if self.last is None:
            report.reason += "; no safe command yet, so nothing is sent"
        else:
            report.reason += "; holding the last safe command"
        self.counters["refused"] += 1
        return (None if self.last is None else self.last.copy()), report

