"""Minimum-jerk motion (FACTS.md section 2): q(t) = q0 + (q1 - q0)(10 s^3 - 15 s^4 + 6 s^5).

Used by the biological filter and for a safe start of a replay (move from where the robot is
to the first recorded pose no faster than the safety stage would allow).
"""
import numpy as np

from .pepper import MAX_VELOCITY_VECTOR

# Peak speed of a minimum-jerk move of size d over time T is PEAK_SPEED_FACTOR * d / T.
PEAK_SPEED_FACTOR = 1.875


def minimum_jerk(q0, q1, duration, t):
    """Position at time(s) `t` of the minimum-jerk move q0 -> q1 taking `duration` seconds.

    Broadcasts: q0, q1 of shape (J,) and t scalar give (J,); t of shape (N,) gives (N, J).
    Before 0 it is q0, after `duration` q1; a zero duration jumps to q1 at t >= 0.
    """
    q0 = np.asarray(q0, dtype=float)
    q1 = np.asarray(q1, dtype=float)
    t = np.asarray(t, dtype=float)
    if duration <= 0:
        s = (t >= 0).astype(float)
    else:
        s = np.clip(t / float(duration), 0.0, 1.0)
    s = s[..., None] if s.ndim and q0.ndim else s
    shape = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
    return q0 + (q1 - q0) * shape


def min_jerk_duration(q0, q1, speed_fraction=0.5, max_velocity=None):
    """Shortest duration (s) whose minimum-jerk peak speed 1.875*|dq|/T stays, on every joint,
    within `speed_fraction` of that joint's maximum velocity (Pepper's arm joints by default).
    """
    if not 0 < speed_fraction <= 1:
        raise ValueError(f"speed_fraction {speed_fraction!r}: expected a number in (0, 1]")
    vmax = MAX_VELOCITY_VECTOR if max_velocity is None else np.asarray(max_velocity, dtype=float)
    dq = np.abs(np.asarray(q1, dtype=float) - np.asarray(q0, dtype=float))
    return float(np.max(PEAK_SPEED_FACTOR * dq / (speed_fraction * vmax)))


def quintic_state(p0, v0, a0, p1, duration, tau):
    """(position, velocity, acceleration) at `tau` of the quintic from (p0, v0, a0) to p1 at
    rest after `duration`: minimum jerk when v0 = a0 = 0, continuous when restarted midway."""
    T = float(duration)
    if tau >= T:
        z = np.zeros_like(p0)
        return p1, z, z
    tau = max(float(tau), 0.0)
    h = p1 - p0
    c3 = (20.0 * h - 12.0 * v0 * T - 3.0 * a0 * T * T) / (2.0 * T ** 3)
    c4 = (-30.0 * h + 16.0 * v0 * T + 3.0 * a0 * T * T) / (2.0 * T ** 4)
    c5 = (12.0 * h - 6.0 * v0 * T - a0 * T * T) / (2.0 * T ** 5)
    p = p0 + tau * (v0 + tau * (0.5 * a0 + tau * (c3 + tau * (c4 + tau * c5))))
    v = v0 + tau * (a0 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5)))
    a = a0 + tau * (6.0 * c3 + tau * (12.0 * c4 + 20.0 * c5 * tau))
    return p, v, a
