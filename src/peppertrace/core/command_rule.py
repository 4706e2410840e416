"""PROVISIONAL stand-in for branch safety-motion's one safety rule (issue 11).

Written on branch naoqi only to the agreed interface so that the NAOqi handler can be built
and tested before safety-motion lands; when branches merge, safety-motion's module replaces
this file as a whole (take theirs).

`CommandRule(speed_fraction, joints=None).apply(names, points)` checks one
JointTrajectory's points, ``[(positions, time_from_start)]``: every value finite (else the
whole message is refused), clamped into the joint limits and the elbow collision limit, and
re-timed so that no joint moves faster than `speed_fraction` of its maximum over each
point's own gap (the first point's gap counts from the previous message's last point, or
from the pose given to `seed`).
"""
import math
from dataclasses import dataclass, field

import numpy as np

from .pepper import ARM_JOINTS, MAX_VELOCITY, REST_POSTURE, clamp_to_limits

_INDEX = {n: i for i, n in enumerate(ARM_JOINTS)}


@dataclass
class RuleResult:
    points: list = field(default_factory=list)   # [(positions list, time_from_start s)]
    refused: bool = False
    reason: str = ""
    clamped: int = 0
    retimed: bool = False
    stretch: float = 1.0


class CommandRule:
    def __init__(self, speed_fraction, joints=None):
        if not (math.isfinite(speed_fraction) and 0 < speed_fraction <= 1):
            raise ValueError(f"speed_fraction {speed_fraction} must be in (0, 1]")
        self.speed_fraction = float(speed_fraction)
        self.joints = tuple(joints or ARM_JOINTS)
        self.pose = np.array([REST_POSTURE[n] for n in ARM_JOINTS], dtype=float)

    def seed(self, pose):
        for name, value in dict(pose).items():
            if name in _INDEX and math.isfinite(float(value)):
                self.pose[_INDEX[name]] = float(value)
        self.pose = clamp_to_limits(self.pose)

    def apply(self, names, points):
        names = list(names)
        bad = [n for n in names if n not in _INDEX or n not in self.joints]
        if bad or len(set(names)) != len(names):
            return RuleResult(refused=True, reason=f"joint names {names} are not "
                              f"{', '.join(self.joints)} each once")
        idx = [_INDEX[n] for n in names]
        out, clamped, prev_in, prev_out = [], 0, 0.0, 0.0
        stretch = 1.0
        pose = self.pose.copy()
        for i, (positions, tfs) in enumerate(points, start=1):
            values = [float(v) for v in positions]
            if len(values) != len(names) or not all(map(math.isfinite, values + [float(tfs)])):
                return RuleResult(refused=True, reason=f"point {i} is not {len(names)} finite "
                                  "positions with a finite time_from_start")
            if float(tfs) < prev_in:
                return RuleResult(refused=True, reason=f"time goes backwards at point {i}")
            target = pose.copy()
            target[idx] = values
            safe = clamp_to_limits(target)
            clamped += int(np.count_nonzero(np.abs(safe[idx] - target[idx]) > 1e-12))
            vmax = np.array([MAX_VELOCITY[n] for n in ARM_JOINTS]) * self.speed_fraction
            need = float(np.max(np.abs(safe - pose) / vmax))
            gap = float(tfs) - prev_in
            given = max(gap, need)
            if need > gap + 1e-9:
                stretch = max(stretch, need / gap if gap > 0 else math.inf)
            prev_in, prev_out = float(tfs), prev_out + given
            out.append(([float(v) for v in safe[idx]], prev_out))
            pose = safe
        if not out:
            return RuleResult(points=[])
        self.pose = pose
        return RuleResult(points=out, clamped=clamped, retimed=stretch > 1.0, stretch=stretch)
