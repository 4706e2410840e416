"""The trajectories a simulated Pepper's controllers take: which joints each controller
(pepper_dcm's LeftArm, RightArm, Head, LeftHand, RightHand) has, and the checks a trajectory
must pass before it moves anything (TrajectoryRejected names the first problem and the fix).
"""
import math

import numpy as np

from peppertrace.core.pepper import HEAD_JOINTS, IMITATED_JOINTS, LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS

# The joints the simulated robot moves, in the order of `step`'s arrays (the arm joints first).
JOINTS = IMITATED_JOINTS
# Its controllers (pepper_dcm's: LeftArm, RightArm, Head, LeftHand, RightHand).
CONTROLLERS = {"left": LEFT_ARM_JOINTS, "right": RIGHT_ARM_JOINTS, "head": HEAD_JOINTS,
               "left_hand": ("LHand",), "right_hand": ("RHand",)}
ARMS = CONTROLLERS
_NAMES = {"left": ("the left arm", "LeftArm"), "right": ("the right arm", "RightArm"),
          "head": ("the head", "Head"), "left_hand": ("the left hand", "LeftHand"),
          "right_hand": ("the right hand", "RightHand")}
# Each joint's place in JOINTS.
JOINT_INDEX = {name: i for i, name in enumerate(JOINTS)}


class TrajectoryRejected(ValueError):
    """A malformed trajectory; the message says what is wrong and what to send instead."""


def _arm_of(name):
    for arm, joints in ARMS.items():
        if name in joints:
            return arm
    return None


def validate_trajectory(joint_names, points, arm=None):
    """Check a trajectory; return (names tuple, times (n,), positions (n, k)) as floats.

    `points` is a sequence of ``(time_from_start_seconds, positions)``. `arm` (a key of
    CONTROLLERS), when given, is the controller that received it: its joints only.
    Raises TrajectoryRejected with one message naming the first problem found.
    """
    names, times, rows = check_trajectory(joint_names, points, arm)
    return names, np.array(times, dtype=float), np.array(rows, dtype=float).reshape(
        len(times), len(names))


def check_trajectory(joint_names, points, arm):
    """validate_trajectory's checks: (names tuple, times list, rows list of lists)."""
    names = _checked_names(joint_names, arm)
    points = list(points)
    fast = _well_formed(len(names), points)
    if fast is not None:
        return (names,) + fast
    if points and not names:
        raise TrajectoryRejected(f"trajectory has {len(points)} points but no joint names: "
                                 "fill joint_names")
    times, rows = [], []
    for i, point in enumerate(points, start=1):
        t, values = point
        values = list(values)
        if len(values) != len(names):
            raise TrajectoryRejected(f"point {i} has {len(values)} positions for {len(names)} "
                                     f"joints: give one position per joint name")
        try:
            t = float(t)
            values = [float(v) for v in values]
        except (TypeError, ValueError) as exc:
            raise TrajectoryRejected(f"point {i} holds a value that is not a number ({exc})") from None
        if not math.isfinite(t):
            raise TrajectoryRejected(f"point {i} has time_from_start {t}: use finite seconds")
        if t < 0:
            raise TrajectoryRejected(f"point {i} has negative time_from_start {t:g} s: times "
                                     "count from the trajectory's start")
        for name, value in zip(names, values):
            if not math.isfinite(value):
                raise TrajectoryRejected(f"point {i}: {name} is {value}: send finite angles "
                                         "in radians")
        if i > 1 and t <= times[-1]:
            raise TrajectoryRejected(
                f"time goes backwards at point {i} ({t:g} s after {times[-1]:g} s): "
                "time_from_start must increase from point to point")
        times.append(t)
        rows.append(values)
    return names, times, rows


# (joint names, controller) already found right: a stream names the same joints 30 times a
# second. Bounded: only right combinations enter, and there are few.
_GOOD_NAMES = {}


def _checked_names(joint_names, arm):
    try:
        key = (tuple(joint_names), arm)
        names = _GOOD_NAMES.get(key)
    except TypeError:   # an unhashable name: the checks below say what is wrong
        key, names = None, None
    if names is None:
        names = _check_names(joint_names, arm)
        if key is not None and len(_GOOD_NAMES) < 1024:
            _GOOD_NAMES[key] = names
    return names


def _check_names(joint_names, arm):
    names = tuple(str(n) for n in joint_names)
    if arm is not None and arm not in CONTROLLERS:
        raise TrajectoryRejected(f"unknown controller '{arm}': use one of "
                                 f"{', '.join(CONTROLLERS)}")
    for name in names:
        if name not in JOINT_INDEX:
            raise TrajectoryRejected(
                f"unknown joint '{name}': the controllers take {', '.join(JOINTS)} (the hip "
                "and knee are never commanded: Pepper balances on them)")
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise TrajectoryRejected(f"joint {', '.join(dup)} named twice: name each joint once")
    arms = {_arm_of(n) for n in names}
    if len(arms) > 1:
        parts = ("both arms" if arms == {"left", "right"} else
                 " and ".join(_NAMES[a][0] for a in sorted(arms)))
        raise TrajectoryRejected(
            f"joints of {parts} in one trajectory: send each part's joints to its own "
            f"controller ({', '.join(_NAMES[a][1] + '_controller' for a in sorted(arms))})")
    if arm is not None and arms and arms != {arm}:
        other = arms.pop()
        if {other, arm} <= {"left", "right"}:
            raise TrajectoryRejected(
                f"{other} arm joints sent to the {arm} arm controller: send them to the "
                f"{_NAMES[other][1]}_controller")
        raise TrajectoryRejected(
            f"joints of {_NAMES[other][0]} sent to the {_NAMES[arm][1]}_controller: send them "
            f"to the {_NAMES[other][1]}_controller")
    return names


def _well_formed(k, points):
    """(times, rows) as float lists when every point is right (150 commands a second go
    through here, mostly of one point: plain floats, numpy's per-call cost was most of the
    time); None sends the trajectory to the point-by-point checks, which name the first
    problem."""
    if not points or not k:
        return None
    times, rows = [], []
    try:
        for t, values in points:
            t = float(t)
            row = [float(v) for v in values]
            # Comparisons with nan are false: a nan time or position fails here too.
            in_order = times[-1] < t if times else 0.0 <= t
            if (len(row) != k or not in_order or t == math.inf
                    or not all(-math.inf < v < math.inf for v in row)):
                return None
            times.append(t)
            rows.append(row)
    except (TypeError, ValueError):
        return None
    return times, rows
