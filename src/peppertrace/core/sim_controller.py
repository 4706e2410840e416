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
                                     COLLISION_ELBOW_YAW, OTHER_JOINTS_AT_REST, REST_POSTURE)
# The controllers, their joints and the trajectory checks (re-exported: the node and the
# naoqi simulation take them from here).
from peppertrace.core.sim_trajectory import (  # noqa: F401
    ARMS, CONTROLLERS, JOINT_INDEX, JOINTS, TrajectoryRejected, check_trajectory,
    validate_trajectory)

START = {**{n: OTHER_JOINTS_AT_REST[n] for n in JOINTS if n in OTHER_JOINTS_AT_REST},
         **REST_POSTURE}
_YAW, _PITCH = JOINT_INDEX["HeadYaw"], JOINT_INDEX["HeadPitch"]
# Rounding in the float arithmetic of a plan that is exactly at the limit is not a violation.
_SPEED_TOLERANCE = 1e-9
# (yaw index, roll index, sign) of the elbow collision limit, as the command rule has it.
_PAIRS = [(JOINT_INDEX[y], JOINT_INDEX[r], s) for y, r, s in COLLISION_PAIRS]
_EDGE = math.nextafter(COLLISION_ELBOW_YAW, 0.0)


def _in_zone(yaw, roll, sign):
    return sign * yaw >= COLLISION_ELBOW_YAW and sign * roll > COLLISION_ELBOW_ROLL + 1e-9


class SimController:
    """The arm, head and hand joints of a simulated Pepper (JOINTS).

    ``accept`` takes trajectories (raising TrajectoryRejected for malformed ones, which
    change nothing but the counters); ``step(now)`` moves the joints toward where the
    trajectories want them at `now` and returns (positions, velocities), each a (14,) array
    in JOINTS order (the ten arm joints first); ``step_lists`` the same as float lists.
    Times are seconds on any one clock (the node uses ROS time).

    The state is plain float lists: 50 steps and 150 commands a second on 14 joints, where
    numpy's cost per call was most of the simulator's time.
    """

    def __init__(self, start=START, limits=ALL_JOINT_LIMITS, max_velocity=ALL_MAX_VELOCITY):
        start = {**START, **start}
        self.lower = [float(limits[n][0]) for n in JOINTS]
        self.upper = [float(limits[n][1]) for n in JOINTS]
        self.max_velocity = [float(max_velocity[n]) for n in JOINTS]
        pos = [min(max(float(start[n]), lo), hi)
               for n, lo, hi in zip(JOINTS, self.lower, self.upper)]
        pos[_PITCH] = head_limits.clamp_pitch(pos[_YAW], pos[_PITCH])
        self._pos = pos
        self._vel = [0.0] * len(JOINTS)
        # Per joint: knot times and positions of its plan; None while holding still.
        self._plans = [None] * len(JOINTS)
        self._holds = list(pos)
        self._last = None
        self._layouts = {}
        self.counters = {"received": 0, "accepted": 0, "refused": 0, "clamped": 0,
                         "speed_limited": 0, "collision_clamped": 0, "collision_limited": 0,
                         "head_clamped": 0, "head_limited": 0}
        self.last_refusal = None

    @property
    def positions(self):
        return np.array(self._pos)

    @property
    def velocities(self):
        return np.array(self._vel)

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
            names, times, rows = check_trajectory(joint_names, points, arm)
        except TrajectoryRejected as exc:
            self.counters["refused"] += 1
            self.last_refusal = str(exc)
            raise
        self.counters["accepted"] += 1
        now = float(now)
        start = now if not start else float(start)
        if not names and not times:
            names = CONTROLLERS[arm] if arm else ()
        idx, bounds, pairs, head = self._layouts.get(names) or self._layout(names)
        n_clamped = 0
        clamped = []
        for row in rows:
            out = [min(max(v, lo), hi) for v, (lo, hi) in zip(row, bounds)]
            if out != row:
                n_clamped += sum(a != b for a, b in zip(out, row))
            clamped.append(out)
        self.counters["clamped"] += n_clamped
        n_collision = self._collision_clamp(pairs, clamped) if pairs else 0
        self.counters["collision_clamped"] += n_collision
        n_head = self._head_clamp(head, clamped) if head else 0
        self.counters["head_clamped"] += n_head
        n_clamped += n_collision + n_head
        future = [i for i, t in enumerate(times) if start + t > now]
        if not future:
            # Stop here (empty trajectory), or go to the last point already due.
            for col, j in enumerate(idx):
                self._plans[j] = None
                self._holds[j] = clamped[-1][col] if times else self._pos[j]
            return n_clamped
        knot_t = [now] + [start + times[i] for i in future]
        for col, j in enumerate(idx):
            self._plans[j] = (knot_t, [self._pos[j]] + [clamped[i][col] for i in future])
        return n_clamped

    def _layout(self, names):
        """For trajectories naming `names` (checked): their joints' indices, limits, the
        collision pairs they touch as (yaw index, roll index, sign, yaw column or None, roll
        column or None) and the head's (pitch column, yaw column or None) or None. Kept: a
        stream names the same joints each time."""
        idx = [JOINT_INDEX[n] for n in names]
        col = {j: c for c, j in enumerate(idx)}
        pairs = [(y, r, sign, col.get(y), col.get(r)) for y, r, sign in _PAIRS
                 if y in col or r in col]
        head = (col[_PITCH], col.get(_YAW)) if _PITCH in col else None
        layout = (idx, [(self.lower[j], self.upper[j]) for j in idx], pairs, head)
        if len(self._layouts) < 1024:   # only checked names come here, and they are few
            self._layouts[names] = layout
        return layout

    def _collision_clamp(self, pairs, rows):
        """Pepper's elbow collision limit on requested points (rows of a trajectory touching
        the collision `pairs`, as _layout gives them), in place, a missing half of a pair taken
        from the current position; returns how many positions it changed. As on the robot,
        the roll gives way; the yaw only when the trajectory does not name the roll."""
        changed = 0
        for y, r, sign, cy, cr in pairs:
            for row in rows:
                yaw = row[cy] if cy is not None else self._pos[y]
                roll = row[cr] if cr is not None else self._pos[r]
                if _in_zone(yaw, roll, sign):
                    if cr is not None:
                        row[cr] = sign * COLLISION_ELBOW_ROLL
                    else:
                        row[cy] = sign * _EDGE
                    changed += 1
        return changed

    def _head_clamp(self, head, rows):
        """HeadPitch of requested points into the range of their HeadYaw (the current yaw when
        the trajectory does not name it), in place; `head` is (pitch column, yaw column or
        None). Returns how many it changed."""
        cp, cy = head
        changed = 0
        for row in rows:
            yaw = row[cy] if cy is not None else self._pos[_YAW]
            pitch = head_limits.clamp_pitch(yaw, row[cp])
            if pitch != row[cp]:
                row[cp] = pitch
                changed += 1
        return changed

    def desired(self, now):
        """Where the trajectories want each joint at `now` (within limits), in JOINTS order."""
        out = list(self._holds)
        for j, plan in enumerate(self._plans):
            if plan is None:
                continue
            knot_t, knot_p = plan
            if len(knot_t) == 2:   # one point ahead, as every live command: a straight line
                (t0, t1), (p0, p1) = knot_t, knot_p
                out[j] = p1 if now >= t1 else p0 + (p1 - p0) * max(0.0, now - t0) / (t1 - t0)
            else:
                out[j] = float(np.interp(now, knot_t, knot_p))
            if now >= knot_t[-1]:
                # Finished: hold the last point from now on (and forget the plan).
                self._holds[j] = knot_p[-1]
                self._plans[j] = None
        return out

    def step(self, now):
        """Advance to `now`; return (positions, velocities) arrays in JOINTS order."""
        pos, vel = self.step_lists(now)
        return np.array(pos), np.array(vel)

    def step_lists(self, now):
        """Advance to `now`; return (positions, velocities) as new float lists."""
        now = float(now)
        target = self.desired(now)
        if self._last is None or now <= self._last:
            # No time has passed (first step, or a clock that stood still): nothing may move.
            self._last = now if self._last is None else self._last
            self._vel = [0.0] * len(JOINTS)
            return list(self._pos), list(self._vel)
        dt = now - self._last
        self._last = now
        old = self._pos
        reach = [v * dt for v in self.max_velocity]
        new = []
        limited = False
        for want, p, r, lo, hi in zip(target, old, reach, self.lower, self.upper):
            move = want - p
            if move > r or move < -r:
                limited = limited or abs(move) > r * (1 + _SPEED_TOLERANCE) + _SPEED_TOLERANCE
                move = r if move > 0 else -r
            new.append(min(max(p + move, lo), hi))
        if limited:
            self.counters["speed_limited"] += 1
        # Each joint moving on its own at its own speed can take the forearm into the torso
        # between two allowed points: the yaw waits at the zone's edge until the roll is out.
        for y, r, sign in _PAIRS:
            if not _in_zone(new[y], new[r], sign):
                continue
            self.counters["collision_limited"] += 1
            if sign * old[y] < COLLISION_ELBOW_YAW:
                new[y] = sign * _EDGE
            elif sign * old[r] <= COLLISION_ELBOW_ROLL:
                new[r] = sign * COLLISION_ELBOW_ROLL
            else:
                # Started inside the zone (a start pose): the roll moves out at its speed.
                out = min(reach[r], sign * old[r] - COLLISION_ELBOW_ROLL)
                new[r] = old[r] - sign * out
        self._head_step(new, old, reach)
        self._vel = [(a - b) / dt for a, b in zip(new, old)]
        self._pos = new
        return list(new), list(self._vel)

    def _head_step(self, new, old, reach):
        """Keep the head inside the pitch table while it moves: the pitch follows the range
        where its speed allows, else the turn waits (the old pose was inside its range)."""
        if head_limits.inside(new[_YAW], new[_PITCH]):
            return
        self.counters["head_limited"] += 1
        pitch = head_limits.clamp_pitch(new[_YAW], new[_PITCH])
        if abs(pitch - old[_PITCH]) <= reach[_PITCH]:
            new[_PITCH] = pitch
        else:
            new[_YAW] = old[_YAW]
            new[_PITCH] = head_limits.clamp_pitch(new[_YAW], new[_PITCH])

    def positions_dict(self):
        return dict(zip(JOINTS, self._pos))
