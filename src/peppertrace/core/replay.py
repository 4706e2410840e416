"""Pure parts of replaying a recording: what a recording holds, and arm poses from it.

The player (peppertrace.ros.player) streams the recorded commands per arm, as the skeletal
model does live, so a replay can be stopped at any sample and the arm then holds the last
commanded pose. Before the first recorded pose it streams a minimum-jerk lead-in from where
the arms are. Both go through the one command rule (peppertrace.core.replay_safety).
"""
from dataclasses import dataclass, field

import numpy as np

from peppertrace.core import topics
from peppertrace.core.replay_safety import ARMS


@dataclass
class Recording:
    """A resolved recording: what `Player.resolve` returns and `Player.start` takes."""
    paths: list
    topics: list
    commands_arms: bool
    duration: float
    name: str = ""
    arm_topics: dict = field(default_factory=dict)   # part (arm, head, hand) -> recorded topic
    from_joint_states: bool = False                  # arms driven from recorded /joint_states
    command_topics: list = field(default_factory=list)  # more robot command topics (checked)
    camera_recording: bool = False                   # a RealSense .bag: frames on camera topics

    @property
    def path(self):
        return str(self.paths[0]) if len(self.paths) == 1 else self.name


def arm_vectors(names, positions, parts=ARMS):
    """A JointState's (names, positions) -> {arm: 5-vector} for each arm it fully contains
    (each part of `parts`, e.g. PARTS for the head and hands too)."""
    index = {n: i for i, n in enumerate(names)}
    out = {}
    for arm, joints in parts.items():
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


TRAJECTORY = "trajectory_msgs/JointTrajectory"


def topic_plan(types, arm_topics, command_topics=(), never=(), joint_states=topics.JOINT_STATES,
               drive_arms=True):
    """What a replay does with each topic of a bag: {topic: (action, detail)}.

    `types` is {topic: message type}; `arm_topics` {arm: topic} the arm command topics;
    `command_topics` more robot command topics the rule checks; `never` topics whose
    messages would act on the recorder itself (its commands, its own outputs). Actions:
    "arm" (detail: the arm), "command" (checked by the rule, sent as recorded on the topic),
    "publish" (as recorded), "source" (read, not republished: /joint_states, which the robot
    owns) and "skip" (detail: why, for the log).
    """
    arm_of = {t: a for a, t in arm_topics.items()}
    plan = {}
    for topic, kind in sorted(types.items()):
        if topic in never:
            plan[topic] = ("skip", "a command or output of the recorder itself: replaying it "
                           "would act on the recorder (a recorded DELETE_DEMO deletes a demo)")
        elif topic == joint_states:
            plan[topic] = ("source", "")
        elif topic in arm_of or topic in command_topics:
            if kind != TRAJECTORY:
                plan[topic] = ("skip", f"a robot command topic holding {kind}, not {TRAJECTORY}")
            elif not drive_arms:
                plan[topic] = ("skip", "arm motion is not replayed now (no robot connected, "
                               "or demonstrating)")
            elif topic in arm_of:
                plan[topic] = ("arm", arm_of[topic])
            else:
                plan[topic] = ("command", "")
        elif kind == TRAJECTORY:
            plan[topic] = ("skip", f"a {TRAJECTORY} topic not in replay.command_topics: a robot "
                           "command is replayed only through the safety rule; add the topic "
                           "there to replay it")
        else:
            plan[topic] = ("publish", "")
    return plan


def replay_source(data_dir, extra_roots, what):
    """The resolved path START_REPLAY may read for `what`, or InterfaceError.

    Relative paths are taken inside data_dir; absolute and `~` paths must lie (links
    followed) inside data_dir or one of `extra_roots`: a replay republishes what it reads, so
    it must not read whatever a ROS peer names.
    """
    from pathlib import Path

    from peppertrace.core import recordings as lib
    from peppertrace.core.interfaces import InterfaceError
    shown = what if len(what) <= 80 else what[:77] + "..."
    try:
        path = Path(what).expanduser()
    except RuntimeError:
        raise InterfaceError(f"cannot expand {shown!r}: no such user; name a demo or a path "
                             "inside the data directory") from None
    if not path.is_absolute():
        return lib.inside(data_dir, path)
    try:
        resolved = path.resolve()
        roots = [Path(r).expanduser().resolve() for r in [data_dir, *extra_roots]]
    except (OSError, RuntimeError) as exc:
        raise InterfaceError(f"cannot use the path {shown!r} ({exc}): name a demo or a shorter "
                             "path inside the data directory") from None
    for root in roots:
        if resolved == root or resolved.is_relative_to(root):
            return resolved
    raise InterfaceError(f"{shown!r} is outside the data directory {roots[0]} and "
                         "replay.extra_roots: START_REPLAY reads only there; name a demo, or add "
                         "the folder to replay.extra_roots in config/demonstration_recorder.yaml")
