"""How well a robot followed the arm commands it was sent (the demo's replay tracking error).

The reference is what an ideal joint_trajectory_controller with unlimited speed would do with
the same commands: from where it is when a command arrives, linearly to the command's
position by its time_from_start, then hold it until the next command. Measured joint
positions are compared with that reference at their own times, so the error holds the
robot's speed limits and lag, not the staircase of commands arriving at frame rate.
"""
import math

import numpy as np


def ideal_reference(cmd_times, cmd_reach_s, cmd_positions, sample_times, start=None):
    """Reference positions (m, k) at `sample_times` (m,) for commands received at `cmd_times`.

    `cmd_reach_s` (n,) is each command's time_from_start and `cmd_positions` (n, k) its
    target; before the first command the reference is `start` (default: the first target).
    Times must be sorted; everything in seconds on one clock.
    """
    t_cmd = np.asarray(cmd_times, float)
    reach = np.maximum(np.asarray(cmd_reach_s, float), 0.0)
    q = np.asarray(cmd_positions, float)
    ts = np.asarray(sample_times, float)
    if q.ndim != 2 or len(t_cmd) != len(q) or len(reach) != len(q) or not len(q):
        raise ValueError("ideal_reference needs n command times, reach times and (n, k) "
                         "positions, n > 0")
    out = np.empty((len(ts), q.shape[1]))
    from_q = np.asarray(q[0] if start is None else start, float)
    k = -1
    for i, t in enumerate(ts):
        while k + 1 < len(t_cmd) and t_cmd[k + 1] <= t:
            # A command replaces the old one from where the ideal arm is when it arrives.
            if k >= 0:
                from_q = _at(t_cmd[k + 1], t_cmd[k], reach[k], from_q, q[k])
            k += 1
        out[i] = from_q if k < 0 else _at(t, t_cmd[k], reach[k], from_q, q[k])
    return out


def _at(t, t0, reach, q_from, q_to):
    if reach <= 0 or t >= t0 + reach:
        return q_to
    s = (t - t0) / reach
    return q_from + (q_to - q_from) * s


def error_stats_deg(measured, reference):
    """{'rms', 'p95', 'max', 'samples'} of |measured - reference| over every joint, degrees."""
    err = np.degrees(np.abs(np.asarray(measured, float) - np.asarray(reference, float)))
    err = err[np.isfinite(err)]
    if not err.size:
        return {"rms": None, "p95": None, "max": None, "samples": 0}
    return {"rms": float(math.sqrt(np.mean(err ** 2))), "p95": float(np.percentile(err, 95)),
            "max": float(err.max()), "samples": int(err.size)}
