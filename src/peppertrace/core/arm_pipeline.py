"""Landmarks -> commanded arm angles: retargeting, then the filter, then the safety stage.

One object per stream of frames (the node, the offline command, the benchmark all use it),
so that filter state and the safety stage's last command belong to that stream. The filter
is designed from the stream's real frame rate (a filter designed for another rate cuts at
the wrong frequency), so it is built at the first frame, from ``rate_hz``; a filter that
cannot be built for that rate (a butterworth cutoff over half of it) falls back to ``none``
and says so once in ``notice``, rather than leaving the stream without commands.

The safety stage starts from the robot's measured pose when a demonstration starts (`seed`),
so even the first command after START_DEMONSTRATE moves no faster than allowed from where the
arms really are; what is sent is then timed by the one command rule (core.command_timing).
"""
import math
from collections import namedtuple

import numpy as np

StepResult = namedtuple("StepResult", "angles filtered command report")
StepResult.__doc__ = """What one frame gave.

angles: the ten retargeted angles (ARM_JOINTS order) or None when a needed landmark is
missing; filtered: after the filter (None likewise); command: after the safety stage, the
vector to publish, or None when nothing may be published; report: the safety report.
"""


def report_field(report, name, default=None):
    """A safety report's field, whether the report is an object or a mapping."""
    if report is None:
        return default
    if isinstance(report, dict):
        return report.get(name, default)
    return getattr(report, name, default)


class ArmPipeline:
    """retarget -> filter -> safety for one stream of frames.

    `retargeter` turns landmarks into the robot's joint vector and keeps its last result
    (core.retargeting.PepperRetargeter by default: the one class another robot replaces).
    """

    def __init__(self, filter_name="mean", rate_hz=15.0, filter_params=None, speed_fraction=0.5,
                 retargeter=None):
        if retargeter is None:
            from .retargeting import PepperRetargeter
            retargeter = PepperRetargeter()
        self.retargeter = retargeter
        from . import filters
        self._filters = filters
        names = list(filters.filter_names())
        if filter_name not in names:
            raise ValueError(f"unknown filter {filter_name!r}: valid filters are {', '.join(names)}")
        self.filter_name = filter_name
        self.rate_hz = float(rate_hz)
        self.filter_params = dict(filter_params or {})
        self.speed_fraction = speed_fraction
        self.counts = {"frames": 0, "tracked": 0, "clamped": 0, "speed_limited": 0, "refused": 0}
        self.notice = None
        self.reset()

    def filter_names(self):
        return list(self._filters.filter_names())

    def reset(self, rate_hz=None, pose=None):
        """Forget the past (a new demonstration): fresh filter window and safety state.

        `pose` ({joint: angle}, e.g. from /joint_states) is where the robot is now.
        """
        from .safety import SafetyStage
        if rate_hz:
            self.rate_hz = float(rate_hz)
        try:
            self.filter = self._filters.SwitchableFilter(self.filter_name, self.rate_hz,
                                                         self.filter_params)
        except ValueError as exc:
            self.notice = (f"filter {self.filter_name} cannot run at the measured "
                           f"{self.rate_hz:.1f} frames/s ({exc}): using none instead until "
                           "the next demonstration; choose another filter or cutoff")
            self.filter = self._filters.SwitchableFilter("none", self.rate_hz,
                                                         self.filter_params)
        self.safety = SafetyStage(speed_fraction=self.speed_fraction)
        self.retargeter.reset()
        self.seed(pose)

    def seed(self, pose):
        """Start the safety stage from the measured `pose` ({joint: angle}; None: nothing).

        Its first step from there is speed-limited over one frame period."""
        from .pepper import ARM_JOINTS
        if pose and all(j in pose for j in ARM_JOINTS):
            self.safety.reset([pose[j] for j in ARM_JOINTS], first_dt=1.0 / self.rate_hz)

    def set_filter(self, name):
        """Switch filter; ValueError (listing the valid names) for an unknown one."""
        self.filter.set_filter(name)
        self.filter_name = name

    def step(self, points, t):
        """One frame: (33, 3) landmarks (NaN rows missing) or None, at time t (s)."""
        self.counts["frames"] += 1
        if points is None:
            return StepResult(None, None, None, None)
        angles = self.retargeter.to_vector(points)
        if angles is None:
            return StepResult(None, None, None, None)
        angles = np.asarray(angles, dtype=float)
        filtered = np.asarray(self.filter(angles, t), dtype=float)
        command, report = self.safety.apply(filtered, t)
        if report_field(report, "clamped"):
            self.counts["clamped"] += 1
        if report_field(report, "speed_limited"):
            self.counts["speed_limited"] += 1
        if report_field(report, "refused", False) or command is None:
            self.counts["refused"] += 1
            return StepResult(angles, filtered, None, report)
        command = np.asarray(command, dtype=float)
        if not all(map(math.isfinite, command.ravel().tolist())):
            # The safety stage's job, but nothing non-finite may ever reach a robot topic.
            self.counts["refused"] += 1
            return StepResult(angles, filtered, None, report)
        self.counts["tracked"] += 1
        return StepResult(angles, filtered, command, report)
