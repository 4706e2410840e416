"""The one rule every command to Pepper's joints obeys, whatever sent it.

Live (skeletal model), replay, lead-in, export and every robot backend pass their
JointTrajectory points through `CommandRule.apply`, and the tests check what really went out
with `violations` / `RuleChecker`. Per point:

* every position finite, else the whole message is refused (nothing is sent) -- a partial
  message would move some joints and leave the others to whatever the controller guesses;
* clamped into the joint limits and Pepper's elbow collision limit;
* the speed from the previous point (the previous message's last point, or the measured pose
  given to `seed` for the first) over the point's own time_from_start gap at most
  `speed_fraction` of each joint's maximum: a point that comes too soon is re-timed (its gap
  stretched, the later points shifted), never dropped, so a recording plays slower but whole;
* the straight path between two points (what a position-only trajectory controller and the
  simulated Pepper follow) stays out of the collision zone: where it would cut through the
  zone's corner, a waypoint at the corner is inserted. Clamping a point alone is not enough:
  a move between two allowed poses can still swing the forearm into the torso;
* the head the same way: HeadPitch clamped into the range Aldebaran documents for the
  HeadYaw it goes with (core.head_limits; the yaw gives way only when a message does not name
  the pitch), and a waypoint where a straight head move passes a row of that table.

The limits come from tables keyed by Pepper's joint names (peppertrace.core.pepper); by
default the arms, the head and the hands (IMITATED_JOINTS). Hip and knee are in no table:
Pepper balances on them, so a command naming them is refused.
"""
import math
from dataclasses import dataclass, field

from . import head_limits, head_rule
from .pepper import (ALL_JOINT_LIMITS, ALL_MAX_VELOCITY, COLLISION_ELBOW_ROLL,
                     COLLISION_ELBOW_YAW, IMITATED_JOINTS)

# (elbow yaw, elbow roll, sign): in sign-space (u = sign*yaw, w = sign*roll) the collision
# zone is u >= COLLISION_ELBOW_YAW and w > COLLISION_ELBOW_ROLL (FACTS.md: LElbowRoll may not
# go below -78 deg while LElbowYaw <= -60 deg; mirrored on the right).
COLLISION_PAIRS = (("LElbowYaw", "LElbowRoll", -1.0), ("RElbowYaw", "RElbowRoll", 1.0))
HEAD_YAW, HEAD_PITCH = head_rule.HEAD_YAW, head_rule.HEAD_PITCH
_Y = COLLISION_ELBOW_YAW
_R = COLLISION_ELBOW_ROLL
# Rounding (float arithmetic, ROS Durations in whole nanoseconds) is not a violation.
SPEED_TOLERANCE = 1e-5
ANGLE_TOLERANCE = 1e-9
TIME_TOLERANCE_S = 2e-9
# The rule plans this much under the limit so that the checker's tolerance is never needed.
_MARGIN = 1e-7
# Successive points must have increasing times (controllers refuse equal ones).
MIN_GAP_S = 1e-3


@dataclass
class RuleResult:
    """What `CommandRule.apply` made of one message.

    points: [(positions list in the message's name order, time_from_start s)] to send
    (empty when refused); refused/reason: nothing may be sent, and why; clamped: joints moved
    into their limits; retimed: some gap was stretched; stretch: factor >= 1 by which the
    message's duration grew (inf when a zero-length message had to take time); added_s: the
    seconds added to its duration; waypoints: corner points inserted to avoid the collision
    zone.
    """

    points: list = field(default_factory=list)
    refused: bool = False
    reason: str = ""
    clamped: list = field(default_factory=list)
    retimed: bool = False
    stretch: float = 1.0
    added_s: float = 0.0
    waypoints: int = 0


def _finite_number(value):
    try:
        v = float(value)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


class CommandRule:
    """Clamp, keep out of collision and re-time the points of joint trajectories.

    One object per stream of commands to one robot: it remembers each joint's last commanded
    angle. `seed` it with the measured pose before the first message; unseeded joints are
    refused unless `allow_unseeded` (then their first point is the reference, as when no
    robot reports its pose at all).
    """

    def __init__(self, speed_fraction, joints=None, limits=ALL_JOINT_LIMITS,
                 max_velocity=ALL_MAX_VELOCITY, allow_unseeded=False):
        fraction = _finite_number(speed_fraction)
        if fraction is None or not 0 < fraction <= 1:
            raise ValueError(f"speed_fraction = {speed_fraction!r}: expected a finite number "
                             "in (0, 1] (the fraction of each joint's maximum speed)")
        self.speed_fraction = fraction
        self.joints = tuple(IMITATED_JOINTS if joints is None else joints)
        missing = [j for j in self.joints if j not in limits or j not in max_velocity]
        if missing:
            raise ValueError(f"no limits or maximum speed for {', '.join(missing)}: give tables "
                             "(peppertrace.core.pepper) that hold every joint of the rule")
        self.limits = {j: (float(limits[j][0]), float(limits[j][1])) for j in self.joints}
        self.max_speed = {j: float(max_velocity[j]) * fraction for j in self.joints}
        self.pairs = [p for p in COLLISION_PAIRS if p[0] in self.joints and p[1] in self.joints]
        self.head = HEAD_PITCH in self.joints
        self.allow_unseeded = allow_unseeded
        self.last = {}

    def seed(self, pose):
        """Start again from `pose` ({joint: angle}, e.g. /joint_states); None forgets all.

        The pose is where the robot is, so it is kept as measured (even a little outside a
        limit): speeds count from there. Non-finite or unknown entries are ignored.
        """
        self.last = {}
        for name, value in (pose or {}).items():
            v = _finite_number(value)
            if name in self.limits and v is not None:
                self.last[name] = v

    def apply(self, names, points):
        """RuleResult for one JointTrajectory: `points` is [(positions, time_from_start_s)]."""
        names = [str(n) for n in names]
        points = list(points)
        problem = self._check_names(names)
        if problem:
            return RuleResult(refused=True, reason=problem)
        rows, times = [], []
        for i, point in enumerate(points, start=1):
            try:
                positions, tfs = point
                positions = list(positions)
            except (TypeError, ValueError):
                return RuleResult(refused=True, reason=f"point {i} is not (positions, "
                                  "time_from_start): refused, nothing sent")
            if len(positions) != len(names):
                return RuleResult(refused=True, reason=f"point {i} has {len(positions)} "
                                  f"positions for {len(names)} joints: refused, nothing sent")
            row = [_finite_number(v) for v in positions]
            bad = [n for n, v in zip(names, row) if v is None]
            if bad:
                return RuleResult(refused=True, reason=f"point {i}: {', '.join(bad)} not a "
                                  "finite angle: refused, nothing sent")
            t = _finite_number(tfs)
            if t is None or t < 0:
                return RuleResult(refused=True, reason=f"point {i}: time_from_start {tfs!r} is "
                                  "not finite seconds >= 0: refused, nothing sent")
            rows.append(dict(zip(names, row)))
            times.append(t)
        unseeded = [n for n in names if n not in self.last]
        if unseeded and points and not self.allow_unseeded:
            return RuleResult(refused=True, reason=f"the pose of {', '.join(unseeded)} is not "
                              "known (no measured pose): refused, nothing sent")
        result = RuleResult()
        clamped = set()
        previous = dict(self.last)
        prev_t = 0.0
        new_t = 0.0
        for k, (wanted, t) in enumerate(zip(rows, times)):
            target = self.clamp(wanted, previous)
            clamped.update(n for n in names if target[n] != wanted[n])
            gap = max(t - prev_t, 0.0)
            prev_t = max(prev_t, t)
            segments = self.route(previous, target, names)
            result.waypoints += len(segments) - 1
            for s, q in enumerate(segments):
                share = gap / len(segments)
                first = k == 0 and s == 0
                need = self._need(previous, q, names)
                step = max(share, need, 0.0 if first else MIN_GAP_S)
                if step > share + 1e-12:
                    result.retimed = True
                new_t += step
                result.points.append(([q[n] for n in names], new_t))
                previous.update(q)
        result.clamped = [n for n in names if n in clamped]
        old = times[-1] if times else 0.0
        result.added_s = max(new_t - old, 0.0) if points else 0.0
        if result.added_s > 0:
            result.stretch = new_t / old if old > 0 else math.inf
        self.last.update(previous)
        return result

    # --- the parts ----------------------------------------------------------------------
    def _check_names(self, names):
        unknown = [n for n in names if n not in self.limits]
        if unknown:
            return (f"unknown joint(s) {', '.join(unknown[:5])}: this command path takes "
                    f"{', '.join(self.joints)}; refused, nothing sent")
        if len(set(names)) != len(names):
            return "a joint named twice: refused, nothing sent"
        return None

    def clamp(self, wanted, previous):
        """`wanted` inside the joint limits and out of the collision zone.

        A pair's missing half is taken from `previous`; when that is unknown too, the named
        joint alone is kept out of the zone whatever the other joint does.
        """
        q = {n: min(max(v, self.limits[n][0]), self.limits[n][1]) for n, v in wanted.items()}
        for yaw, roll, sign in self.pairs:
            if yaw not in q and roll not in q:
                continue
            u = sign * q.get(yaw, previous.get(yaw, sign * _Y))
            w = sign * q.get(roll, previous.get(roll, sign * math.inf))
            if u >= _Y and w > _R:
                if roll in q:
                    q[roll] = sign * _R
                else:
                    q[yaw] = sign * math.nextafter(_Y, -math.inf)
        if self.head and (HEAD_YAW in q or HEAD_PITCH in q):
            head_rule.clamp_head(q, previous, self.limits[HEAD_YAW][1])
        return q

    def _need(self, previous, q, names):
        need = 0.0
        for n in names:
            if n in previous:
                need = max(need, abs(q[n] - previous[n]) / self.max_speed[n])
        return need * (1.0 + _MARGIN) + 1e-8 if need > 0 else 0.0

    def route(self, a, b, names):
        """[b], or [corner waypoint, b] when the straight move a -> b cuts the collision zone;
        with a waypoint more where a head move would leave the pitch table (head_rule)."""
        crossing = [p for p in self.pairs if _cuts_zone(a, b, p)]
        if not crossing:
            legs = [b]
        else:
            # Halfway for the other joints, inside their limits (a measured start may be
            # outside).
            w = {n: min(max((a[n] + b[n]) / 2, self.limits[n][0]), self.limits[n][1])
                 if n in a else b[n] for n in names}
            for yaw, roll, sign in crossing:
                w[yaw], w[roll] = sign * _Y, sign * _R
            if self.head and HEAD_PITCH in w:
                w[HEAD_PITCH] = head_limits.clamp_pitch(w.get(HEAD_YAW, a.get(HEAD_YAW)),
                                                        w[HEAD_PITCH])
            legs = [w, b]
        if self.head and HEAD_YAW in names and HEAD_PITCH in names:
            legs = head_rule.split_head(a, legs, names)
        return legs


def _interval(f0, f1, c):
    """The part of [0, 1] where f0 + s (f1 - f0) > c, as (lo, hi), or None."""
    if f0 > c and f1 > c:
        return 0.0, 1.0
    if f0 <= c and f1 <= c:
        return None
    s = (c - f0) / (f1 - f0)
    return (s, 1.0) if f1 > c else (0.0, s)


def _cuts_zone(a, b, pair, tol=ANGLE_TOLERANCE):
    """True when the straight move a -> b passes through the collision zone of `pair`.

    A start already inside the zone (a measured pose) is not held against the move out.
    """
    yaw, roll, sign = pair
    if yaw not in a or roll not in a or yaw not in b or roll not in b:
        return False
    ua, wa, ub, wb = sign * a[yaw], sign * a[roll], sign * b[yaw], sign * b[roll]
    if ua >= _Y and wa > _R:
        return False
    # Lenient at the boundary: a move along the zone's edge (from its corner) is allowed.
    iu = _interval(ua, ub, _Y + tol)
    iw = _interval(wa, wb, _R + tol)
    if iu is None or iw is None:
        return False
    return max(iu[0], iw[0]) < min(iu[1], iw[1]) - 1e-12


@dataclass
class Violation:
    """One broken rule: point index (1-based; 0 for the move from the previous message)."""

    point: int
    joint: str
    kind: str      # "non-finite", "limit", "collision", "collision path", "head",
    #                "head path", "speed", "time"
    detail: str

    def __str__(self):
        return f"point {self.point} {self.joint}: {self.kind}: {self.detail}"


def violations(names, points, speed_fraction, previous=None, joints=None,
               limits=ALL_JOINT_LIMITS, max_velocity=ALL_MAX_VELOCITY):
    """Every way the timed points [(positions, time_from_start_s)] break the rule.

    `previous` ({joint: angle}) is where the move starts (the previous message's last point
    or the measured pose); without it the first point's speed is not checked. For tests and
    for paths (export, robot backends) that want to check rather than fix.
    """
    names = [str(n) for n in names]
    known = set(IMITATED_JOINTS if joints is None else joints)
    out = []
    for n in names:
        if n not in known or n not in limits or n not in max_velocity:
            out.append(Violation(0, n, "unknown", "not a joint this rule knows"))
    if out:
        return out
    pairs = [p for p in COLLISION_PAIRS if p[0] in known and p[1] in known]
    last = dict(previous or {})
    prev_t = 0.0
    for i, (positions, tfs) in enumerate(points, start=1):
        q = dict(zip(names, (_finite_number(v) for v in positions)))
        bad = [n for n, v in q.items() if v is None]
        t = _finite_number(tfs)
        if bad or t is None or len(positions) != len(names):
            out.extend(Violation(i, n, "non-finite", "not a finite angle") for n in bad)
            if t is None:
                out.append(Violation(i, "", "non-finite", f"time_from_start {tfs!r}"))
            return out
        for n, v in q.items():
            lo, hi = limits[n]
            if v < lo - ANGLE_TOLERANCE or v > hi + ANGLE_TOLERANCE:
                out.append(Violation(i, n, "limit", f"{v:.4f} outside [{lo}, {hi}]"))
        full = dict(last)
        full.update(q)
        for yaw, roll, sign in pairs:
            if yaw in full and roll in full and (yaw in q or roll in q):
                if sign * full[yaw] >= _Y + ANGLE_TOLERANCE and sign * full[roll] > _R + ANGLE_TOLERANCE:
                    out.append(Violation(i, roll, "collision",
                                         f"{full[roll]:.4f} with {yaw} {full[yaw]:.4f}"))
                elif _cuts_zone(last, full, (yaw, roll, sign), tol=1e-7):
                    out.append(Violation(i, roll, "collision path", "the straight move from "
                                         "the previous point passes through the zone"))
        problem = head_rule.head_problem(last, full, q) if HEAD_PITCH in known else None
        if problem:
            out.append(Violation(i, HEAD_PITCH, *problem))
        gap = t - prev_t
        if i > 1 and gap <= 0:
            out.append(Violation(i, "", "time", f"time_from_start {t:g} s does not increase"))
        for n, v in q.items():
            if n not in last:
                continue
            step = abs(v - last[n])
            vmax = float(max_velocity[n]) * float(speed_fraction)
            if step > 1e-12 and step > vmax * (gap + TIME_TOLERANCE_S) * (1 + SPEED_TOLERANCE):
                speed = math.inf if gap <= 0 else step / gap
                out.append(Violation(i, n, "speed", f"{speed:.3f} rad/s over {vmax:.3f} "
                                     f"({step:.4f} rad in {max(gap, 0.0):.4f} s)"))
        last.update(q)
        prev_t = t
    return out


class RuleChecker:
    """`violations` over a stream of messages, each starting where the previous one ended:
    what a test subscribed to the command topics uses to judge what was really sent."""

    def __init__(self, speed_fraction, pose=None, joints=None):
        self.speed_fraction = speed_fraction
        self.joints = joints
        self.last = dict(pose or {})
        self.messages = 0
        self.found = []

    def check(self, names, points):
        points = list(points)
        found = violations(names, points, self.speed_fraction, self.last, self.joints)
        self.messages += 1
        self.found.extend(found)
        if points:
            final = points[-1][0]
            for n, v in zip(names, final):
                if _finite_number(v) is not None:
                    self.last[str(n)] = float(v)
        return found
