"""How long each arm command gives the robot: the one rule for the node and `peppertrace offline`.

A command's time_from_start is never less than the move from the previous command (or, when
a demonstration starts, from the robot's measured pose: `seed`) needs at `speed_fraction` of
Pepper's maximum joint speeds, and at least `command_time_s` (0: one frame period at the
camera's rate). That is core.command_rule's rule, applied to all ten joints at once so both
arms' messages share one timing. The skeletal node and the offline command both ask this, so
an offline trajectory.bag holds what the node would send.

The head and hands are timed with the arms (one rule over IMITATED_JOINTS), but only the
joints sent in a frame count (`names`): a part that is not tracked is not sent, so its held
angles neither slow the others nor become the previous command.
"""
from .command_rule import CommandRule
from .pepper import ARM_JOINTS, IMITATED_JOINTS, joint_limits, max_velocity


class CommandTiming:
    def __init__(self, speed_fraction, command_time_s=0.0):
        self.speed_fraction = speed_fraction
        self.command_time_s = command_time_s
        # Without a measured pose (no robot, offline) the first command is the reference.
        self.rule = CommandRule(speed_fraction, joints=IMITATED_JOINTS,
                                limits={j: joint_limits(j) for j in IMITATED_JOINTS},
                                max_velocity={j: max_velocity(j) for j in IMITATED_JOINTS},
                                allow_unseeded=True)

    @property
    def last(self):
        """The previous command as {joint: angle} ({} before the first)."""
        return self.rule.last

    def reset(self, pose=None):
        """Forget the previous command; start from the measured `pose` ({joint: angle})."""
        self.rule.seed(pose)

    def points(self, command, rate_hz, names=ARM_JOINTS):
        """[(angles, time_from_start s)] to send for `command` (angles of `names`, by default
        the ten arm joints in ARM_JOINTS order): its point clamped and timed, after a
        waypoint round the elbow collision zone when the straight move would cut it; None
        for a command with a non-finite value, which must not be sent (and does not become
        the previous one)."""
        minimum = self.command_time_s or 1.0 / rate_hz
        res = self.rule.apply(list(names), [([float(v) for v in command], minimum)])
        return None if res.refused else res.points

    def time_from_start(self, command, rate_hz, names=ARM_JOINTS):
        """Seconds for `command` after the previous one (its last point); None when refused."""
        points = self.points(command, rate_hz, names)
        return None if points is None else points[-1][1]
