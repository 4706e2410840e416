"""A simulated Pepper's controllers (arms, head, hands): follows joint trajectories as
pepper_dcm's do.

No ROS here: the `pepper_sim` node feeds trajectories in and publishes what `step` returns.

Semantics, as ROS's joint_trajectory_controller (which pepper_dcm runs):
- a trajectory names any subset of one controller's joints (an arm, the head, a hand); its points' positions are matched to
  those names and reached at ``start + time_from_start`` (``start`` is the header stamp, or
  now when the stamp is zero);
- a new trajectory replaces, from now, what is left of the old one for the joints it names
  (joints it does not name keep their own motion), starting from where the joint is now;
  points already in the past are dropped;
- an empty trajectory (no points) stops the joints it names (all of its arm when it names
  none) where they are;
- between points the position is interpolated linearly.
On top of that the simulated robot is a safe one: positions outside Pepper's limits are clamped
(and counted), so are positions inside the elbow collision zone (`collision_clamped`), no
joint moves faster than its maximum velocity (counted too), and a motion that would enter the
collision zone between two points stops at its edge (`collision_limited`), so a command that
asks too much shows up in the report instead of on a real arm. The head likewise: a requested
HeadPitch outside the range Aldebaran documents for its HeadYaw is clamped (`head_clamped`),
and a turn that would take the held pitch out of that range waits (`head_limited`). The hip
and knee have no controller: Pepper balances on them.
"""
import math

import numpy as np

from peppertrace.core import head_limits
from peppertrace.core.command_rule import COLLISION_PAIRS
from peppertrace.core.pepper import (ALL_JOINT_LIMITS, ALL_MAX_VELOCITY, COLLISION_ELBOW_ROLL,
                                     COLLISION_ELBOW_YAW, HEAD_JOINTS, IMITATED_JOINTS,
                                     LEFT_ARM_JOINTS, OTHER_JOINTS_AT_REST, REST_POSTURE,
                                     RIGHT_ARM_JOINTS)

# The joints the simulated robot moves, in the order of `step`'s arrays (the arm joints first).
JOINTS = IMITATED_JOINTS
# Its controllers (pepper_dcm's: LeftArm, RightArm, Head, LeftHand, RightHand).
CONTROLLERS = {"left": LEFT_ARM_JOINTS, "right": RIGHT_ARM_JOINTS, "head": HEAD_JOINTS,
               "left_hand": ("LHand",), "right_hand": ("RHand",)}
ARMS = CONTROLLERS
_NAMES = {"left": ("the left arm", "LeftArm"), "right": ("the right arm", "RightArm"),
          "head": ("the head", "Head"), "left_hand": ("the left hand", "LeftHand"),
          "right_hand": ("the right hand", "RightHand")}
START = {**{n: OTHER_JOINTS_AT_REST[n] for n in JOINTS if n in OTHER_JOINTS_AT_REST},
         **REST_POSTURE}
_INDEX = {name: i for i, name in enumerate(JOINTS)}
_YAW, _PITCH = _INDEX["HeadYaw"], _INDEX["HeadPitch"]
# Rounding in the float arithmetic of a plan that is exactly at the limit is not a violation.
_SPEED_TOLERANCE = 1e-9
# (yaw index, roll index, sign) of the elbow collision limit, as the command rule has it.
_PAIRS = [(_INDEX[y], _INDEX[r], s) for y, r, s in COLLISION_PAIRS]
_EDGE = math.nextafter(COLLISION_ELBOW_YAW, 0.0)


def _in_zone(yaw, roll, sign):
    return sign * yaw >= COLLISION_ELBOW_YAW and sign * roll > COLLISION_ELBOW_ROLL + 1e-9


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
    names = tuple(str(n) for n in joint_names)
    if arm is not None and arm not in CONTROLLERS:
        raise TrajectoryRejected(f"unknown controller '{arm}': use one of "
                                 f"{', '.join(CONTROLLERS)}")
    for name in names:
        if name not in _INDEX:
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
    points = list(points)
    fast = _well_formed(names, points)
    if fast is not None:
        return (names,) + fast
    if points and not names:
        raise TrajectoryRejected(f"trajectory has {len(points)} points but no joint names: "
                                 "fill joint_names")
    times = np.empty(len(points))
    positions = np.empty((len(points), len(names)))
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
        if i > 1 and t <= times[i - 2]:
            raise TrajectoryRejected(
                f"time goes backwards at point {i} ({t:g} s after {times[i - 2]:g} s): "
                "time_from_start must increase from point to point")
        times[i - 1] = t
        positions[i - 1] = values
    return names, times, positions


def _well_formed(names, points):
    """(times, positions) when every point is right, checked as whole arrays (50 commands a
    second go through here); None sends the trajectory to the point-by-point checks, which
    name the first problem."""
    if not points or not names:
        return None
    try:
        times = np.array([float(t) for t, _ in points])
        positions = np.array([tuple(v) for _, v in points], dtype=float)
    except (TypeError, ValueError):
        return None
    if (positions.shape != (len(points), len(names)) or not np.isfinite(times).all()
            or not np.isfinite(positions).all() or times[0] < 0
            or (len(times) > 1 and not (np.diff(times) > 0).all())):
        return None
    return times, positions


class SimController:
    """The arm, head and hand joints of a simulated Pepper (JOINTS).

    ``accept`` takes trajectories (raising TrajectoryRejected for malformed ones, which
    change nothing but the counters); ``step(now)`` moves the joints toward where the
    trajectories want them at `now` and returns (positions, velocities), each a (14,) array
    in JOINTS order (the ten arm joints first). Times are seconds on any one clock (the node uses ROS time).
    """

    def __init__(self, start=START, limits=ALL_JOINT_LIMITS, max_velocity=ALL_MAX_VELOCITY):
        start = {**START, **start}
        self.lower = np.array([limits[n][0] for n in JOINTS])
        self.upper = np.array([limits[n][1] for n in JOINTS])
        self.max_velocity = np.array([max_velocity[n] for n in JOINTS], dtype=float)
        self.positions = np.clip(np.array([start[n] for n in JOINTS], dtype=float),
                                 self.lower, self.upper)
        self.positions[_PITCH] = head_limits.clamp_pitch(self.positions[_YAW],
                                                         self.positions[_PITCH])
        self.velocities = np.zeros(len(JOINTS))
        # Per joint: knot times and positions of its plan; None while holding still.
        self._plans = [None] * len(JOINTS)
        self._holds = self.positions.copy()
        self._last = None
        self.counters = {"received": 0, "accepted": 0, "refused": 0, "clamped": 0,
                         "speed_limited": 0, "collision_clamped": 0, "collision_limited": 0,
                         "head_clamped": 0, "head_limited": 0}
        self.last_refusal = None

    def report(self):
        """What was asked and what the robot did about it (JSON-ready)."""
        out = dict(self.counters)
        out["last_refusal"] = self.last_refusal
        return out

    def accept(self, joint_names, points, now, start=None, arm=None):
        """Take a trajectory received at `now`; `start` is its stamp (None or 0: now).

        Returns the number of requested positions that had to be clamped to the limits.
        """
        self.counters["received"] += 1
        try:
            names, times, positions = validate_trajectory(joint_names, points, arm)
        except TrajectoryRejected as exc:
            self.counters["refused"] += 1
            self.last_refusal = str(exc)
            raise
        self.counters["accepted"] += 1
        now = float(now)
        start = now if not start else float(start)
        if not names and not len(times):
            names = CONTROLLERS[arm] if arm else ()
            positions = np.empty((0, len(names)))
        idx = [_INDEX[n] for n in names]
        clamped = np.clip(positions, self.lower[idx], self.upper[idx])
        n_clamped = int(np.count_nonzero(clamped != positions))
        self.counters["clamped"] += n_clamped
        n_collision = self._collision_clamp(idx, clamped)
        self.counters["collision_clamped"] += n_collision
        n_head = self._head_clamp(idx, clamped)
        self.counters["head_clamped"] += n_head
        n_clamped += n_collision + n_head
        absolute = start + times
        future = absolute > now
        if not future.any():
            # Stop here (empty trajectory), or go to the last point already due.
            for col, j in enumerate(idx):
                self._plans[j] = None
                self._holds[j] = clamped[-1, col] if len(times) else self.positions[j]
            return n_clamped
        # Plain float lists: 150 commands a second each plan a few joints, and numpy's
        # per-call cost on arrays this small was most of the simulator's time.
        knot_t = [now] + absolute[future].tolist()
        for j, column in zip(idx, clamped[future].T.tolist()):
            self._plans[j] = (knot_t, [float(self.positions[j])] + column)
        return n_clamped

    def _collision_clamp(self, idx, rows):
        """Pepper's elbow collision limit on requested points (rows of joints `idx`), in
        place, a missing half of a pair taken from the current position; returns how many
        positions it changed. As on the robot, the roll gives way; the yaw only when the
        trajectory does not name the roll."""
        col = {j: c for c, j in enumerate(idx)}
        changed = 0
        for y, r, sign in _PAIRS:
            if y not in col and r not in col:
                continue
            for row in rows:
                yaw = row[col[y]] if y in col else self.positions[y]
                roll = row[col[r]] if r in col else self.positions[r]
                if _in_zone(yaw, roll, sign):
                    if r in col:
                        row[col[r]] = sign * COLLISION_ELBOW_ROLL
                    else:
                        row[col[y]] = sign * _EDGE
                    changed += 1
        return changed

    def _head_clamp(self, idx, rows):
        """HeadPitch of requested points into the range of their HeadYaw (the current yaw when
        the trajectory does not name it), in place; returns how many it changed."""
        if _PITCH not in idx:
            return 0
        cp = idx.index(_PITCH)
        cy = idx.index(_YAW) if _YAW in idx else None
        changed = 0
        for row in rows:
            yaw = row[cy] if cy is not None else self.positions[_YAW]
            pitch = head_limits.clamp_pitch(yaw, row[cp])
            if pitch != row[cp]:
                row[cp] = pitch
                changed += 1
        return changed

    def desired(self, now):
        """Where the trajectories want each joint at `now` (within limits), as a JOINTS array."""
        out = self._holds.copy()
        for j, plan in enumerate(self._plans):
            if plan is None:
                continue
            knot_t, knot_p = plan
            if len(knot_t) == 2:   # one point ahead, as every live command: a straight line
                (t0, t1), (p0, p1) = knot_t, knot_p
                out[j] = p1 if now >= t1 else p0 + (p1 - p0) * max(0.0, now - t0) / (t1 - t0)
            else:
                out[j] = np.interp(now, knot_t, knot_p)
            if now >= knot_t[-1]:
                # Finished: hold the last point from now on (and forget the plan).
                self._holds[j] = knot_p[-1]
                self._plans[j] = None
        return out

    def step(self, now):
        """Advance to `now`; return (positions, velocities) copies in JOINTS order."""
        now = float(now)
        target = self.desired(now)
        if self._last is None or now <= self._last:
            # No time has passed (first step, or a clock that stood still): nothing may move.
            self._last = now if self._last is None else self._last
            self.velocities = np.zeros(len(JOINTS))
            return self.positions.copy(), self.velocities.copy()
        dt = now - self._last
        self._last = now
        wanted = target - self.positions
        reach = self.max_velocity * dt
        limited = np.abs(wanted) > reach * (1 + _SPEED_TOLERANCE) + _SPEED_TOLERANCE
        if limited.any():
            self.counters["speed_limited"] += 1
        moved = np.clip(wanted, -reach, reach)
        new = np.clip(self.positions + moved, self.lower, self.upper)
        # Each joint moving on its own at its own speed can take the forearm into the torso
        # between two allowed points: the yaw waits at the zone's edge until the roll is out.
        for y, r, sign in _PAIRS:
            if not _in_zone(new[y], new[r], sign):
                continue
            self.counters["collision_limited"] += 1
            if sign * self.positions[y] < COLLISION_ELBOW_YAW:
                new[y] = sign * _EDGE
            elif sign * self.positions[r] <= COLLISION_ELBOW_ROLL:
                new[r] = sign * COLLISION_ELBOW_ROLL
            else:
                # Started inside the zone (a start pose): the roll moves out at its speed.
                out = min(float(reach[r]), sign * self.positions[r] - COLLISION_ELBOW_ROLL)
                new[r] = self.positions[r] - sign * out
        self._head_step(new, reach)
        self.velocities = (new - self.positions) / dt
        self.positions = new
        return self.positions.copy(), self.velocities.copy()

    def _head_step(self, new, reach):
        """Keep the head inside the pitch table while it moves: the pitch follows the range
        where its speed allows, else the turn waits (the old pose was inside its range)."""
        if head_limits.inside(new[_YAW], new[_PITCH]):
            return
        self.counters["head_limited"] += 1
        pitch = head_limits.clamp_pitch(new[_YAW], new[_PITCH])
        if abs(pitch - self.positions[_PITCH]) <= reach[_PITCH]:
            new[_PITCH] = pitch
        else:
            new[_YAW] = self.positions[_YAW]
            new[_PITCH] = head_limits.clamp_pitch(new[_YAW], new[_PITCH])

    def positions_dict(self):
        return {name: float(v) for name, v in zip(JOINTS, self.positions)}
