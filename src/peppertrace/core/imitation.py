"""Which parts of the person Pepper imitates this frame, each on its own, and what the others hold.

Pepper's parts (core.pepper.JOINT_GROUPS: left_arm, right_arm, head, left_hand, right_hand)
are tracked, commanded and held separately: a person turned sideways, or with one arm behind
the back, still has the other arm imitated. An arm is in view when its shoulder, elbow and
wrist are (and the torso's shoulders and hips, which the body frame is built from); an arm
out of view holds its last command, or the rest posture before its first. Head angles and
hand openness come through one seam (`HeadHands`) that says, per part, its value or None
when it cannot be seen.

`ImitationPipeline` runs the arms through core.arm_pipeline.ArmPipeline (retarget, filter,
safety stage) and the head and hands through a second instance of the same filter and a
safety stage on the same command rule (core.command_rule: limits, speed), and answers the
14-vector in IMITATED_JOINTS order with the per-part tracked flags.
"""
import math
from collections import namedtuple

import numpy as np

from .landmarks import (L_ELBOW, L_HIP, L_INDEX, L_PINKY, L_SHOULDER, L_WRIST, R_ELBOW, R_HIP,
                        R_INDEX, R_PINKY, R_SHOULDER, R_WRIST, landmark_rows, visibility_list)
from .head_limits import clamp_pitch
from .pose_parts import PoseHands, PoseHead
from .pepper import (HEAD_JOINTS, HAND_JOINTS, IMITATED_JOINTS, JOINT_GROUPS,
                     OTHER_JOINTS_AT_REST, REST_VECTOR, joint_limits, max_velocity)

GROUP_NAMES = tuple(JOINT_GROUPS)
ARM_GROUPS = ("left_arm", "right_arm")
EXTRA_GROUPS = ("head", "left_hand", "right_hand")
EXTRA_JOINTS = HEAD_JOINTS + HAND_JOINTS
# The config's `imitate` switches, and which parts each one turns on.
IMITATE_PARTS = ("arms", "head", "hands")
SWITCH_OF = {"left_arm": "arms", "right_arm": "arms", "head": "head", "left_hand": "hands",
             "right_hand": "hands"}
ARM_ROWS = {"left_arm": (L_SHOULDER, L_ELBOW, L_WRIST), "right_arm": (R_SHOULDER, R_ELBOW, R_WRIST)}
TORSO_ROWS = (L_SHOULDER, R_SHOULDER, L_HIP, R_HIP)
_HAND_ROWS = {"left_arm": (L_PINKY, L_INDEX), "right_arm": (R_PINKY, R_INDEX)}
_INDEX = {name: i for i, name in enumerate(IMITATED_JOINTS)}
GROUP_INDEX = {g: [_INDEX[j] for j in JOINT_GROUPS[g][0]] for g in GROUP_NAMES}
_BASE = len(REST_VECTOR)
# Each head/hand part's joints as indices into the head-and-hands 4-vector.
_EXTRA_INDEX = {g: [i - _BASE for i in GROUP_INDEX[g]] for g in EXTRA_GROUPS}
REST_IMITATED = np.array(list(REST_VECTOR) + [OTHER_JOINTS_AT_REST[j] for j in EXTRA_JOINTS])


def check_imitate(value):
    """Config check of `imitate: {arms: true, head: true, hands: true}`; None when fine."""
    if not isinstance(value, dict):
        return "must be a mapping like {arms: true, head: true, hands: true}"
    unknown = sorted(set(map(str, value)) - set(IMITATE_PARTS))
    if unknown:
        return (f"unknown part(s) {', '.join(unknown)}: the parts are "
                f"{', '.join(IMITATE_PARTS)}")
    bad = [k for k, v in value.items() if not isinstance(v, bool)]
    if bad:
        return f"{', '.join(map(str, bad))} must be true or false"
    return None


def enabled_groups(imitate):
    """{group: bool} from the `imitate` switches (a missing switch is on)."""
    imitate = imitate or {}
    return {g: bool(imitate.get(SWITCH_OF[g], True)) for g in GROUP_NAMES}


def _finite_rows(rows, which):
    isfinite = math.isfinite
    for r in which:
        x, y, z = rows[r]
        if not (isfinite(x) and isfinite(y) and isfinite(z)):
            return False
    return True


def _arms_in_view_rows(rows):
    if rows is None:
        return {g: False for g in ARM_GROUPS}
    torso = _finite_rows(rows, TORSO_ROWS)
    return {g: torso and _finite_rows(rows, ARM_ROWS[g]) for g in ARM_GROUPS}


def arms_in_view(points):
    """{"left_arm": bool, "right_arm": bool}: the arm's shoulder, elbow and wrist and the
    torso (both shoulders and hips) are finite in `points` ((33, 3), NaN rows missing)."""
    return _arms_in_view_rows(None if points is None else landmark_rows(points))


def mediapipe_arms_visible(visibility, min_visibility):
    """MediaPipe's own view of the arms: {arm: its shoulder, elbow and wrist visibility all
    >= min_visibility} (the threshold the pipeline uses); both False without a person."""
    if visibility is None:
        return {g: False for g in ARM_GROUPS}
    vis = np.asarray(visibility, float)
    return {g: bool(np.all(vis[list(ARM_ROWS[g])] >= min_visibility)) for g in ARM_GROUPS}


def hold_hidden_arms(points, in_view):
    """A copy of `points` in which an arm out of view has its elbow and wrist on its shoulder
    (and no hand): the retargeter then holds that arm (core.retargeting: "an arm whose elbow
    coincides with its shoulder holds it"), while the arm in view is solved as usual."""
    out = np.array(points, dtype=float)
    if all(in_view.get(g, False) for g in ARM_GROUPS):
        return out
    for g in ARM_GROUPS:
        if not in_view[g]:
            shoulder, elbow, wrist = ARM_ROWS[g]
            out[elbow] = out[shoulder]
            out[wrist] = out[shoulder]
            out[list(_HAND_ROWS[g])] = np.nan
    return out


class HeadHands:
    """The seam for the head and the hands: one frame's landmarks -> per part its values.

    `__call__(points, wanted, visibility=None, hand21=None)` returns {"head": (HeadYaw,
    HeadPitch) or None, "left_hand": (LHand,) or None, "right_hand": (RHand,) or None} for the
    parts in `wanted`; None when the part cannot be seen. `head` and `hands` compute them, each
    `f(points, visibility) -> values or None` (hands: -> {"left_hand": .., "right_hand":
    ..}; given `hand21`, the crop stage's hand landmarks, also `hand21=`); without one, its
    parts are always None, so nothing is sent for them.
    `default_head_hands()` wires core.head and core.hands in.
    """

    def __init__(self, head=None, hands=None):
        self.head = head
        self.hands = hands

    def reset(self):
        for f in (self.head, self.hands):
            if hasattr(f, "reset"):
                f.reset()

    def __call__(self, points, wanted, visibility=None, hand21=None):
        if points is None:
            return {g: None for g in EXTRA_GROUPS}
        return self._parts(self.head, self.hands, (points, visibility), wanted, hand21)

    def from_rows(self, rows, wanted, vis=None, hand21=None):
        """`__call__` on a frame already converted (landmark_rows, visibility_list): the
        default parts take it as it is; others get it back as arrays."""
        if rows is None:
            return {g: None for g in EXTRA_GROUPS}
        fast = [getattr(f, "from_rows", None) for f in (self.head, self.hands)]
        if all(f is not None or g is None for f, g in zip(fast, (self.head, self.hands))):
            return self._parts(*fast, (rows, vis), wanted, hand21)
        args = (np.array(rows, dtype=float), None if vis is None else np.array(vis, float))
        return self._parts(self.head, self.hands, args, wanted, hand21)

    @staticmethod
    def _parts(head, hands, args, wanted, hand21=None):
        out = {g: None for g in EXTRA_GROUPS}
        if head is not None and "head" in wanted:
            out["head"] = head(*args)
        if hands is not None and ("left_hand" in wanted or "right_hand" in wanted):
            both = (hands(*args) if hand21 is None else hands(*args, hand21=hand21)) or {}
            for g in ("left_hand", "right_hand"):
                if g in wanted:
                    out[g] = both.get(g)
        return out


class ExtraSafety:
    """The head's and hands' per-frame safety stage: refuse non-finite input, clamp into the
    limits with the one command rule (core.command_rule, which knows these joints' limits),
    and limit each joint's step to `speed_fraction` of its maximum speed over the image time
    since the last command, as the arms' stage (core.safety) does."""

    def __init__(self, speed_fraction, joints=EXTRA_JOINTS):
        from .command_rule import CommandRule
        self.joints = tuple(joints)
        limits = {j: joint_limits(j) for j in self.joints}
        speeds = {j: max_velocity(j) for j in self.joints}
        self.rule = CommandRule(speed_fraction, joints=self.joints, limits=limits,
                                max_velocity=speeds, allow_unseeded=True)
        self.max_step_speed = [speeds[j] * float(speed_fraction) for j in self.joints]
        # The rule's clamp for the head and hands, on a list (its dicts cost more than the
        # arithmetic per frame): each joint into its limits, then the pitch into the range
        # its yaw allows. Other joint sets go through the rule itself.
        self._fast = self.joints == EXTRA_JOINTS and not self.rule.pairs
        self._limits = [self.rule.limits[j] for j in self.joints]
        self.reset()

    def reset(self, last=None, first_dt=None):
        """Start again; from `last` (the measured pose of these joints) when known, whose
        first step is then speed-limited over `first_dt` s (one frame period)."""
        self.last = None if last is None else [float(v) for v in last]
        self.limited = False   # the last command was speed-limited
        self.last_t = None
        self._first_dt = first_dt if last is not None else None

    def apply(self, vector, t):
        """(command list or None when refused, {joint: wanted} of the clamped joints)."""
        if isinstance(vector, np.ndarray):
            x = vector.astype(float, copy=False).ravel().tolist()
        else:
            x = [float(v) for v in vector]
        if len(x) != len(self.joints) or not all(map(math.isfinite, x)):
            return None, {}
        if self._fast:
            c = [min(max(v, lo), hi) for v, (lo, hi) in zip(x, self._limits)]
            c[1] = clamp_pitch(c[0], c[1])
        else:
            q = self.rule.clamp(dict(zip(self.joints, x)), {})
            c = [q[j] for j in self.joints]
        clamped = {j: a for j, a, b in zip(self.joints, x, c) if a != b}
        dt = None
        if self.last is not None:
            dt = self._first_dt if self.last_t is None else max(float(t) - self.last_t, 0.0)
        if dt is not None:
            limited = [min(max(v, l - s * dt), l + s * dt)
                       for v, l, s in zip(c, self.last, self.max_step_speed)]
            self.limited = limited != c
            c = limited
        else:
            self.limited = False
        self.last, self.last_t, self._first_dt = c, float(t), None
        return list(c), clamped


ImitationStep = namedtuple("ImitationStep", "command tracked arms")
ImitationStep.__doc__ = """What one frame gave.

command: the 14 angles to send (IMITATED_JOINTS order; parts not tracked hold their last
command, or rest before their first), or None when no part is tracked; tracked: {group:
bool} for every JOINT_GROUPS part (in view, switched on and safe); arms: the arms'
core.arm_pipeline.StepResult (its command has both arms, the hidden one held by the
retargeter; use `command`)."""


def _values(values, n):
    """`n` finite floats (a list) from a seam's answer, or None."""
    if values is None:
        return None
    if isinstance(values, (tuple, list)) and len(values) == n and \
            all(type(a) is float for a in values):
        v = list(values)    # the default parts' answer: no numpy round trip
    else:
        try:
            a = np.asarray(values, dtype=float).ravel()
        except (TypeError, ValueError):
            return None
        if a.shape != (n,):
            return None
        v = a.tolist()
    return v if all(map(math.isfinite, v)) else None


class ImitationPipeline:
    """Per part: arms (retarget -> filter -> safety) and head/hands (seam -> filter -> safety)."""

    def __init__(self, filter_name="mean", rate_hz=15.0, filter_params=None, speed_fraction=0.5,
                 imitate=None, head_hands=None, retargeter=None):
        from .arm_pipeline import ArmPipeline
        self.arms = ArmPipeline(filter_name, rate_hz, filter_params, speed_fraction, retargeter)
        self.enabled = enabled_groups(imitate)
        self._extra_wanted = [g for g in EXTRA_GROUPS if self.enabled[g]]
        self.head_hands = head_hands if head_hands is not None else default_head_hands()
        self.extra_safety = ExtraSafety(speed_fraction)
        self.group_counts = {g: 0 for g in GROUP_NAMES}
        self._extra_limited = 0     # frames only the head or hands were speed-limited in
        self._new_extra_filter()
        self._reset_held()

    # --- the arm pipeline's interface, kept for its callers ---------------------------------
    @property
    def counts(self):
        """The arm pipeline's counts; speed_limited: frames in which any part was."""
        return {**self.arms.counts,
                "speed_limited": self.arms.counts["speed_limited"] + self._extra_limited}

    @property
    def notice(self):
        return self.arms.notice

    @property
    def filter_name(self):
        return self.arms.filter_name

    def filter_names(self):
        return self.arms.filter_names()

    def set_filter(self, name):
        self.arms.set_filter(name)
        self.extra_filter.set_filter(name)

    def reset(self, rate_hz=None, pose=None):
        self.arms.reset(rate_hz, pose)
        self._new_extra_filter()
        self.head_hands.reset()
        self._reset_held()
        self.seed(pose)

    def seed(self, pose):
        """Start the safety stages from the robot's measured `pose` ({joint: angle})."""
        self.arms.seed(pose)
        if pose and all(j in pose for j in EXTRA_JOINTS):
            self.extra_safety.reset([pose[j] for j in EXTRA_JOINTS],
                                    first_dt=1.0 / self.arms.rate_hz)

    def _new_extra_filter(self):
        from .filters import SwitchableFilter
        # The arms' filter as it runs (it may have fallen back to none for this rate).
        arm_filter = self.arms.filter
        self.extra_filter = SwitchableFilter(arm_filter.name, arm_filter.rate_hz,
                                             self.arms.filter_params, size=len(EXTRA_JOINTS))

    def _reset_held(self):
        # A list (plain floats): per-frame updates of single joints cost less than on an array.
        self.held = REST_IMITATED.tolist()
        self.extra_safety.reset()

    # --- one frame ----------------------------------------------------------------------------
    def step(self, points, t, visibility=None, hand21=None):
        """One frame: (33, 3) landmarks (NaN rows missing) or None, at time t (s), with
        MediaPipe's visibility (33,) where known (the head and hands use it), and the crop
        stage's hand landmarks where it ran (HeadHands)."""
        tracked = {g: False for g in GROUP_NAMES}
        rows = None if points is None else landmark_rows(points)
        view = _arms_in_view_rows(rows)
        want = {g: view[g] and self.enabled[g] for g in ARM_GROUPS}
        arms_limited = self.arms.counts["speed_limited"]
        arm_step = self.arms.step(hold_hidden_arms(points, want) if any(want.values()) else None,
                                  t)
        held = self.held
        if arm_step.command is not None:
            arm_command = arm_step.command.tolist()
            for g in ARM_GROUPS:
                if want[g]:
                    for i in GROUP_INDEX[g]:
                        held[i] = arm_command[i]
                    tracked[g] = True
        if self._extras(points, rows, t, tracked, visibility, hand21) and \
                arms_limited == self.arms.counts["speed_limited"]:
            self._extra_limited += 1
        for g, on in tracked.items():
            self.group_counts[g] += on
        command = np.array(held) if any(tracked.values()) else None
        return ImitationStep(command, tracked, arm_step)

    def _extras(self, points, rows, t, tracked, visibility, hand21=None):
        """The head's and hands' step; True when their command was speed-limited."""
        wanted = self._extra_wanted
        if not wanted or points is None:
            return
        seam = self.head_hands
        if hasattr(seam, "from_rows"):
            values = seam.from_rows(rows, wanted, visibility_list(visibility), hand21)
        else:
            values = seam(points, wanted, visibility, *([hand21] if hand21 else []))
        base = _BASE
        x = self.held[base:]
        seen = []
        for g in wanted:
            idx = _EXTRA_INDEX[g]
            v = _values(values.get(g), len(idx))
            if v is not None:   # a part without finite values is not seen: it holds
                for i, a in zip(idx, v):
                    x[i] = a
                seen.append(g)
        if not seen:
            return
        filtered = self.extra_filter(np.array(x), t)
        command, _ = self.extra_safety.apply(filtered, t)
        if command is None:
            return   # non-finite: nothing of it is sent, the parts hold
        for g in seen:
            for i in _EXTRA_INDEX[g]:
                self.held[base + i] = command[i]
            tracked[g] = True
        return self.extra_safety.limited


def default_head_hands():
    """The HeadHands seam with core's head angles (core.head) and hand openness (core.hands)."""
    return HeadHands(head=PoseHead(), hands=PoseHands())
