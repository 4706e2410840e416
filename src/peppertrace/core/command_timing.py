"""How long each arm command gives the robot: the one rule for the node and `peppertrace offline`.

A command's time_from_start is never less than the move from the previous command needs at
`speed_fraction` of Pepper's maximum joint speeds (safety.step_duration), and at least
`command_time_s` (0: one frame period at the camera's rate). The skeletal node and the
offline command both ask this, so an offline trajectory.bag holds what the node would send.
"""
import numpy as np

from .safety import step_duration


class CommandTiming:
    def __init__(self, speed_fraction, command_time_s=0.0):
        self.speed_fraction = speed_fraction
        self.command_time_s = command_time_s
        self.last = None

    def reset(self):
        self.last = None

    def time_from_start(self, command, rate_hz):
        """Seconds for `command` (10 angles) after the previous one; None for a command with a
        non-finite value, which must not be sent (and does not become the previous one)."""
        if not np.all(np.isfinite(command)):
            return None
        seconds = step_duration(self.last, command, self.speed_fraction,
                                self.command_time_s or 1.0 / rate_hz)
        self.last = np.array(command, dtype=float)
        return seconds
