"""Pure parts of replaying a recording to the arms: lead-in motion and command sanitising.

The player (peppertrace.ros.player) streams one single-point command per arm per recorded
message, as the skeletal model does live, so a replay can be stopped at any sample and the
arm then holds the last commanded pose. Before the first recorded pose it streams a
minimum-jerk lead-in from where the arms are, slow enough that no joint exceeds a fraction of
its maximum speed: the robot never jumps.

The minimum-jerk profile itself is `peppertrace.core.trajectory`'s.
"""
import math
from dataclasses import dataclass, field

import numpy as np

from peppertrace.core.pepper import (ARM_JOINTS, LEFT_ARM_JOINTS, MAX_VELOCITY, REST_VECTOR,
                                     RIGHT_ARM_JOINTS, clamp_to_limits)
from peppertrace.core.trajectory import min_jerk_duration as trajectory_duration
from peppertrace.core.trajectory import minimum_jerk

ARMS = {"left": LEFT_ARM_JOINTS, "right": RIGHT_ARM_JOINTS}

@dataclass
class Recording:
    """A resolved recording: what `Player.resolve` returns and `Player.start` takes."""
    paths: list
    topics: list
    commands_arms: bool
    duration: float
    name: str = ""
    arm_topics: dict = field(default_factory=dict)   # arm -> recorded command topic
    from_joint_states: bool = False                  # arms driven from recorded /joint_states
    camera_recording: bool = False                   # a RealSense .bag: frames on camera topics

    @property
    def path(self):
        return str(self.paths[0]) if len(self.paths) == 1 else self.name


def lead_in_duration(q0, q1, speed_fraction, joints=None, min_duration=0.5):
    """The lead-in's duration: trajectory.min_jerk_duration over `joints`' maximum speeds
    (unit speeds when no joints are named), at least `min_duration`."""
    vmax = [MAX_VELOCITY[j] for j in joints] if joints else np.ones(np.shape(q0))
    return max(min_duration, trajectory_duration(q0, q1, speed_fraction, max_velocity=vmax))


def lead_in(q_now, q_first, duration, rate_hz):
    """Samples (times, positions) of the lead-in, one per 1/rate_hz, the last exactly q_first.

    Times start at one period, so the first command is already a (tiny) step from q_now.
    """
    n = max(1, math.ceil(duration * rate_hz - 1e-9))
    times = np.arange(1, n + 1) * (duration / n)
    positions = minimum_jerk(q_now, q_first, duration, times)
    return times, positions


def lead_in_for_arms(q_now, q_first, speed_fraction, rate_hz, min_duration=0.5):
    """Lead-in per arm, all arms sharing the slowest arm's duration so they arrive together.

    `q_now` and `q_first` map arm -> 5-vector; returns (times, {arm: (n, 5) positions}).
    """
    duration = max(lead_in_duration(q_now[a], q_first[a], speed_fraction, ARMS[a], min_duration)
                   for a in q_first)
    samples = {}
    times = None
    for arm in q_first:
        times, samples[arm] = lead_in(q_now[arm], q_first[arm], duration, rate_hz)
    return times, samples


def arm_vectors(names, positions):
    """A JointState's (names, positions) -> {arm: 5-vector} for each arm it fully contains."""
    index = {n: i for i, n in enumerate(names)}
    out = {}
    for arm, joints in ARMS.items():
        if all(j in index and index[j] < len(positions) for j in joints):
            q = np.array([positions[index[j]] for j in joints], float)
            if np.all(np.isfinite(q)):
                out[arm] = q
    return out


def joint_states_to_arm_trajectories(samples):
    """A /joint_states recording [(t, names, positions)] -> {arm: (times, (n, 5) positions)}.

    Messages that lack an arm's joints or hold NaN are skipped for that arm.
    """
    per_arm = {arm: ([], []) for arm in ARMS}
    for t, names, positions in samples:
        for arm, q in arm_vectors(names, positions).items():
            per_arm[arm][0].append(t)
            per_arm[arm][1].append(q)
    return {arm: (np.array(ts), np.array(qs)) for arm, (ts, qs) in per_arm.items() if ts}


def sanitise(joints, positions, previous=None, dt=None, speed_fraction=1.0):
    """Clamp to joint limits and limit the speed from `previous`; None when not finite.

    No NaN and no out-of-limit angle may reach a robot topic, whatever a bag holds.
    """
    q = np.asarray(positions, float)
    if q.shape != (len(joints),) or not np.all(np.isfinite(q)):
        return None
    q = _clamp(joints, q)
    if previous is not None and dt is not None and dt > 0:
        step = np.array([MAX_VELOCITY[j] for j in joints]) * speed_fraction * dt
        # The speed step starts from a safe pose, so clamping again keeps both rules.
        q = _clamp(joints, np.clip(q, previous - step, previous + step))
    return q


def _clamp(joints, q):
    """Pepper's limits with the elbow collision limit, for any subset of the ten joints."""
    full = REST_VECTOR.copy()
    index = [ARM_JOINTS.index(j) for j in joints]
    full[index] = q
    return clamp_to_limits(full)[index]
