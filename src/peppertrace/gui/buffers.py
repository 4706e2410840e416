"""Bounded, locked buffers that ROS callbacks fill and the Qt redraw timer reads.

No Qt and no ROS here (numpy only): the callbacks run in rospy's threads, the timer in Qt's
main thread, and the lock below is the only thing they share.
"""
import threading

import numpy as np

from peppertrace.core import head_limits


class JointBuffer:
    """Ring buffer of (time, 10-vector) samples with a fixed capacity.

    Appending never grows memory: the oldest sample is overwritten. `version` increases with
    every append so a reader can tell whether anything new arrived since its last look.
    """

    def __init__(self, capacity, width):
        if capacity < 2:
            raise ValueError(f"buffer capacity {capacity} is too small: use at least 2")
        self.capacity = int(capacity)
        self.width = int(width)
        self._t = np.zeros(self.capacity)
        self._v = np.full((self.capacity, self.width), np.nan)
        self._next = 0
        self._count = 0
        self.version = 0
        self._lock = threading.Lock()

    def __len__(self):
        with self._lock:
            return self._count

    def append(self, t, values):
        values = np.asarray(values, dtype=float)
        if values.shape != (self.width,):
            raise ValueError(f"expected {self.width} values, got shape {values.shape}")
        with self._lock:
            self._t[self._next] = t
            self._v[self._next] = values
            self._next = (self._next + 1) % self.capacity
            self._count = min(self._count + 1, self.capacity)
            self.version += 1

    def snapshot(self, since=None):
        """Copies `(times, values)` oldest first, optionally only samples with t >= since."""
        with self._lock:
            n = self._count
            if n < self.capacity:
                t = self._t[:n].copy()
                v = self._v[:n].copy()
            else:
                order = np.r_[self._next:self.capacity, 0:self._next]
                t = self._t[order]
                v = self._v[order]
        if since is not None and len(t):
            first = int(np.searchsorted(t, since))
            t, v = t[first:], v[first:]
        return t, v

    def latest(self):
        """The newest 10-vector, or None when empty."""
        with self._lock:
            if not self._count:
                return None
            return self._v[(self._next - 1) % self.capacity].copy()

    def clear(self):
        with self._lock:
            self._next = 0
            self._count = 0
            self.version += 1


class LatestSlot:
    """Holds only the newest item (for camera frames): a slow reader just skips frames."""

    def __init__(self):
        self._item = None
        self.version = 0
        self._lock = threading.Lock()

    def put(self, item):
        with self._lock:
            self._item = item
            self.version += 1

    def get(self):
        """`(version, item)`; the version tells the reader whether the item is new."""
        with self._lock:
            return self.version, self._item


class NameMapper:
    """Maps JointState name lists onto a fixed joint order, caching the index per name list.

    `/joint_states` carries all of Pepper's joints in any order; the plots want ARM_JOINTS.
    Joints missing from a message come out as NaN, which the plots leave as gaps.
    """

    def __init__(self, joints):
        self.joints = tuple(joints)
        self._cache = {}

    def vector(self, names, positions):
        key = tuple(names)
        index = self._cache.get(key)
        if index is None:
            where = {n: i for i, n in enumerate(key)}
            index = np.array([where.get(j, -1) for j in self.joints])
            if len(self._cache) > 64:  # a publisher that changes its names every message
                self._cache.clear()
            self._cache[key] = index
        positions = np.asarray(positions, dtype=float)
        out = np.full(len(self.joints), np.nan)
        ok = (index >= 0) & (index < len(positions))
        out[ok] = positions[index[ok]]
        return out


def at_limit(values, lows, highs, margin):
    """Boolean per joint: the value is within `margin` of (or beyond) either limit."""
    values = np.asarray(values, dtype=float)
    with np.errstate(invalid="ignore"):
        return (values <= np.asarray(lows) + margin) | (values >= np.asarray(highs) - margin)


def limits_in_force(values, joints, lows, highs):
    """`(lows, highs)` per joint for samples `values` (last axis: `joints`, one sample or
    many): HeadPitch's range narrowed by the same sample's HeadYaw (core.head_limits, where
    Pepper clamps the pitch), the plain `lows` / `highs` otherwise and where the yaw is not
    known. Without both head joints in `joints`, just the plain limits."""
    values = np.asarray(values, dtype=float)
    lows = np.broadcast_to(np.asarray(lows, dtype=float), values.shape).copy()
    highs = np.broadcast_to(np.asarray(highs, dtype=float), values.shape).copy()
    if "HeadPitch" in joints and "HeadYaw" in joints:
        p, y = joints.index("HeadPitch"), joints.index("HeadYaw")
        lo, hi = head_limits.pitch_ranges(values[..., y], unknown=(-np.inf, np.inf))
        lows[..., p] = np.maximum(lows[..., p], lo)
        highs[..., p] = np.minimum(highs[..., p], hi)
    return lows, highs


def buffer_capacity(window_s, max_rate_hz):
    """Samples needed to keep `window_s` seconds at up to `max_rate_hz`, with headroom."""
    return max(2, int(np.ceil(window_s * max_rate_hz * 1.5)))
