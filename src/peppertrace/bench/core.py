"""Per-frame cost of retarget + filter + safety, against a straightforward reference.

The reference does the same work the obvious way: numpy matrices per call for the
retargeting (body frame, rotation matrices, arccos), one scalar One Euro filter object per
joint, and a per-joint loop over the limits table for the safety stage.

    .venv/bin/python -m peppertrace.bench.core
"""
import math
import time

import numpy as np

from ..core.filters import make_filter
from ..core.pepper import (ARM_JOINTS, JOINT_LIMITS, MAX_VELOCITY, _rot_y,
                           _rot_z, ELBOW_OFFSET, FOREARM_PITCH, elbow_roll_limits)
from ..core.retargeting import landmarks_to_vector
from ..core.safety import SafetyStage
from ..core.synthetic import human_landmarks, random_poses

FRAMES = 10000
RATE = 30.0
TARGET_US = 50.0


# --- the straightforward reference -------------------------------------------------------

def _unit(v):
    return v / np.linalg.norm(v)


def reference_retarget(points):
    """Principal-branch analytic IK with numpy matrices, clipped to the limits."""
    p = np.asarray(points, dtype=float)
    if np.isnan(p[[11, 12, 13, 14, 15, 16, 23, 24]]).any():
        return None
    y = _unit(p[11] - p[12])
    up = (p[11] + p[12]) / 2 - (p[23] + p[24]) / 2
    z = _unit(up - np.dot(up, y) * y)
    x = np.cross(y, z)
    body = np.stack([x, y, z])
    out = []
    for sh, el, wr, sign in ((11, 13, 15, 1.0), (12, 14, 16, -1.0)):
        m = np.diag([1.0, sign, 1.0])
        u = m @ body @ _unit(p[el] - p[sh])
        f = m @ body @ _unit(p[wr] - p[el])
        a = np.array(ELBOW_OFFSET)
        na, rho = np.linalg.norm(a), np.hypot(a[0], a[1])
        roll = np.arcsin(np.clip(na * u[1] / rho, -1, 1)) - np.arctan2(a[1], a[0])
        roll = np.clip(roll, *JOINT_LIMITS["LShoulderRoll"])
        v = _rot_z(np.array(roll)) @ a
        pitch = math.remainder(np.arctan2(v[2], v[0]) - np.arctan2(u[2], u[0]), 2 * math.pi)
        pitch = np.clip(pitch, *JOINT_LIMITS["LShoulderPitch"])
        frame = _rot_y(np.array(pitch)) @ _rot_z(np.array(roll)) @ _rot_y(np.array(FOREARM_PITCH))
        fl = frame.T @ f
        bend = np.arccos(np.clip(fl[0], -1, 1))
        yaw = np.arctan2(-fl[2], -fl[1])
        yaw = np.clip(yaw, *JOINT_LIMITS["LElbowYaw"])
        lo, hi = elbow_roll_limits("L", yaw)
        eroll = np.clip(-bend, lo, hi)
        side = [pitch, roll, yaw, eroll, 0.0]
        out += side if sign > 0 else [side[0], -side[1], -side[2], -side[3], -side[4]]
    return np.array(out, dtype=float)


class _ScalarOneEuro:
    def __init__(self, min_cutoff=1.0, beta=0.5, d_cutoff=1.0):
        self.min_cutoff, self.beta, self.d_cutoff = min_cutoff, beta, d_cutoff
        self.x = self.dx = self.t = None

    @staticmethod
    def _alpha(cutoff, dt):
        return 1.0 / (1.0 + 1.0 / (2 * math.pi * cutoff) / dt)

    def __call__(self, x, t):
        if self.x is None:
            self.x, self.dx, self.t = x, 0.0, t
            return x
        dt = t - self.t if t > self.t else 1.0 / RATE
        self.t = t
        self.dx += self._alpha(self.d_cutoff, dt) * ((x - self.x) / dt - self.dx)
        self.x += self._alpha(self.min_cutoff + self.beta * abs(self.dx), dt) * (x - self.x)
        return self.x


class ReferencePipeline:
    def __init__(self, speed_fraction=0.5):
        self.filters = {j: _ScalarOneEuro() for j in ARM_JOINTS}
        self.speed_fraction = speed_fraction
        self.last = None
        self.last_t = None

    def __call__(self, points, t):
        q = reference_retarget(points)
        if q is None:
            return self.last
        angles = {j: self.filters[j](float(v), t) for j, v in zip(ARM_JOINTS, q)}
        cmd = {}
        for j in ARM_JOINTS:
            lo, hi = JOINT_LIMITS[j]
            v = min(max(angles[j], lo), hi)
            if self.last is not None:
                step = MAX_VELOCITY[j] * self.speed_fraction * (t - self.last_t)
                v = min(max(v, self.last[j] - step), self.last[j] + step)
            cmd[j] = v
        for side in ("L", "R"):
            lo, hi = elbow_roll_limits(side, cmd[side + "ElbowYaw"])
            cmd[side + "ElbowRoll"] = min(max(cmd[side + "ElbowRoll"], lo), hi)
        self.last, self.last_t = cmd, t
        return np.array([cmd[j] for j in ARM_JOINTS])


# --- ours --------------------------------------------------------------------------------

class Pipeline:
    def __init__(self, filter_name="one_euro", speed_fraction=0.5):
        self.filter = make_filter(filter_name, RATE)
        self.safety = SafetyStage(speed_fraction)
        self.prev = None

    def __call__(self, points, t):
        q = landmarks_to_vector(points, self.prev)
        if q is None:
            return self.safety.last
        self.prev = q
        cmd, _ = self.safety.apply(self.filter(q, t), t)
        return cmd


def _time_frames(step, frames):
    times = np.empty(len(frames))
    clock = time.perf_counter
    for k, pts in enumerate(frames):
        t0 = clock()
        step(pts, k / RATE)
        times[k] = clock() - t0
    return times * 1e6


def bench_core(frames=FRAMES, seed=0):
    """Rows (name, value, unit, target) for retarget + filter + safety per frame."""
    rng = np.random.default_rng(seed)
    # A slowly moving person: a random walk through poses, as a gesture would be.
    key = random_poses(frames // 50 + 2, rng)
    s = np.linspace(0, len(key) - 1, frames)
    q = np.array([np.interp(s, np.arange(len(key)), key[:, j]) for j in range(10)]).T
    lm = human_landmarks(q, rng)
    rows = []
    for name in ("one_euro", "mean", "butterworth", "biological", "none"):
        t = _time_frames(Pipeline(name), lm)
        rows.append((f"core {name}: median", float(np.median(t)), "us/frame",
                     TARGET_US if name == "one_euro" else None))
        rows.append((f"core {name}: p95", float(np.percentile(t, 95)), "us/frame", None))
    ours = _time_frames(Pipeline("one_euro"), lm)
    ref = _time_frames(ReferencePipeline(), lm)
    rows.append(("reference (numpy per call, scalar filters): median", float(np.median(ref)),
                 "us/frame", None))
    rows.append(("reference: p95", float(np.percentile(ref, 95)), "us/frame", None))
    rows.append(("speed-up over reference (median)", float(np.median(ref) / np.median(ours)),
                 "x", None))
    return rows


def main():
    rows = bench_core()
    width = max(len(r[0]) for r in rows)
    for name, value, unit, target in rows:
        goal = f"  (target <= {target:g})" if target is not None else ""
        print(f"{name:<{width}}  {value:10.1f} {unit}{goal}")
    return rows


if __name__ == "__main__":
    main()
