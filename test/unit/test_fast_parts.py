"""The per-frame parts in plain floats agree with their straightforward numpy formulation.

Issue 16's cost target moved head_angles, the hands' openness and the imitation pipeline's
bookkeeping from numpy on 3-vectors to plain float math. The numpy formulation they had is
kept here as the reference, and both run on real MediaPipe output (test/data, Pose2Sim cam01)
and on variants of it that take the other branches: landmarks missing, low visibility, a
head turned away, an arm hidden. They must agree to 1e-9 (same decisions, same values).
"""
import math
from pathlib import Path

import numpy as np
import pytest

from peppertrace.core import hands, head
from peppertrace.core.imitation import (EXTRA_GROUPS, GROUP_INDEX, GROUP_NAMES, REST_IMITATED,
                                        ARM_GROUPS, ARM_ROWS, TORSO_ROWS, HeadHands,
                                        ImitationPipeline, ImitationStep, arms_in_view,
                                        hold_hidden_arms)
from peppertrace.core.landmarks import L_ELBOW, L_PINKY, R_ELBOW, R_INDEX, R_WRIST
from peppertrace.core.pepper import REST_VECTOR

DATA = Path(__file__).resolve().parents[1] / "data"
FPS = 60.0
TOL = 1e-9


def _load(name):
    return (np.load(DATA / f"pose2sim_cam01_{name}_world.npy").astype(float),
            np.load(DATA / f"pose2sim_cam01_{name}_visibility.npy").astype(float))


# --- the numpy formulation (as it was before issue 16's cost work) --------------------------

def _unit(v):
    n = float(np.linalg.norm(v))
    if not 0.0 < n < math.inf:
        return None
    return v / n


def ref_body_frame(pts):
    ls, rs, lh, rh = (pts[i] for i in (11, 12, 23, 24))
    if not all(np.all(np.isfinite(p)) for p in (ls, rs, lh, rh)):
        return None
    by = _unit(ls - rs)
    if by is None:
        return None
    up = 0.5 * (ls + rs - lh - rh)
    bz = _unit(up - (up @ by) * by)
    if bz is None:
        return None
    return np.cross(by, bz), by, bz


def ref_head_frame(pts, visibility, min_visibility):
    used = list(head._FACE_USED)
    if not np.all(np.isfinite(pts[used])):
        return None
    if visibility is not None:
        vis = np.asarray(visibility, dtype=float)
        if not float(np.mean(vis[used])) >= min_visibility:
            return None
    left = _unit(pts[head.L_EYE_OUTER] - pts[head.R_EYE_OUTER])
    rise = 0.5 * (pts[head.L_EYE] + pts[head.R_EYE] - pts[head.MOUTH_LEFT] -
                  pts[head.MOUTH_RIGHT])
    if left is None:
        return None
    up = _unit(rise - (rise @ left) * left)
    if up is None:
        return None
    return np.cross(left, up), left, up


def ref_head_angles(points, visibility=None, min_visibility=head.MIN_FACE_VISIBILITY):
    pts = np.asarray(points, dtype=float)
    body = ref_body_frame(pts)
    hf = ref_head_frame(pts, visibility, min_visibility) if body is not None else None
    if hf is None:
        return None
    bx, by, bz = body
    fwd = hf[0]
    if fwd[2] > head.MAX_AWAY:
        return None
    fx, fy, fz = float(fwd @ bx), float(fwd @ by), float(fwd @ bz)
    yaw = math.atan2(fy, fx)
    pitch = math.atan2(-fz, math.hypot(fx, fy)) - head.NEUTRAL_PITCH
    if not (math.isfinite(yaw) and math.isfinite(pitch)):
        return None
    yaw = min(max(yaw, head.HEAD_YAW_RANGE[0]), head.HEAD_YAW_RANGE[1])
    pitch = min(max(pitch, head.HEAD_PITCH_RANGE[0]), head.HEAD_PITCH_RANGE[1])
    return yaw, pitch


def ref_openness(points, side, visibility=None, min_visibility=hands.MIN_HAND_VISIBILITY):
    rows = hands._ROWS[side]
    pts = np.asarray(points, dtype=float)
    if visibility is not None:
        vis = np.asarray(visibility, dtype=float)
        if not float(vis[list(rows[1:])].min()) >= min_visibility:
            return None
    elbow, wrist, pinky, index, thumb = (pts[r] for r in rows)
    if not np.all(np.isfinite(pts[list(rows)])):
        return None
    fore = float(np.linalg.norm(wrist - elbow))
    if not fore > 0.0:
        return None
    length = (np.linalg.norm(pinky - wrist) + np.linalg.norm(index - wrist) +
              np.linalg.norm(thumb - wrist)) / 3.0
    ratio = float(length) / fore
    if not math.isfinite(ratio):
        return None
    return hands._ramp(ratio, hands.CLOSED_RATIO, hands.OPEN_RATIO)


def ref_arms_in_view(points):
    torso = bool(np.all(np.isfinite(points[list(TORSO_ROWS)])))
    return {g: torso and bool(np.all(np.isfinite(points[list(ARM_ROWS[g])])))
            for g in ARM_GROUPS}


class RefHands:
    """Both hands through HandOpenness's hysteresis, from the reference openness."""

    def __init__(self):
        self.sides = {"left_hand": hands.HandOpenness("L"), "right_hand": hands.HandOpenness("R")}

    def reset(self):
        for h in self.sides.values():
            h.reset()

    def __call__(self, points, visibility=None):
        out = {}
        for g, h in self.sides.items():
            v = h.from_raw(ref_openness(points, h.side, visibility, h.min_visibility))
            out[g] = None if v is None else (v,)
        return out


def _ref_values(values, n):
    if values is None:
        return None
    try:
        v = np.asarray(values, dtype=float).ravel()
    except (TypeError, ValueError):
        return None
    return v if v.shape == (n,) and np.all(np.isfinite(v)) else None


class RefPipeline(ImitationPipeline):
    """The pipeline's step as it was: a numpy `held` vector and fancy indexing."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, head_hands=HeadHands(ref_head_angles, RefHands()), **kwargs)

    def _reset_held(self):
        self.held = REST_IMITATED.copy()
        self.extra_safety.reset()

    def step(self, points, t, visibility=None):
        tracked = {g: False for g in GROUP_NAMES}
        view = ref_arms_in_view(points) if points is not None else \
            {g: False for g in ARM_GROUPS}
        want = {g: view[g] and self.enabled[g] for g in ARM_GROUPS}
        arm_step = self.arms.step(hold_hidden_arms(points, want) if any(want.values()) else None,
                                  t)
        if arm_step.command is not None:
            for g in ARM_GROUPS:
                if want[g]:
                    self.held[GROUP_INDEX[g]] = arm_step.command[GROUP_INDEX[g]]
                    tracked[g] = True
        wanted = [g for g in EXTRA_GROUPS if self.enabled[g]]
        if wanted and points is not None:
            self._ref_extras(points, t, tracked, visibility, wanted)
        command = self.held.copy() if any(tracked.values()) else None
        return ImitationStep(command, tracked, arm_step)

    def _ref_extras(self, points, t, tracked, visibility, wanted):
        values = self.head_hands(points, wanted, visibility)
        base = len(REST_VECTOR)
        x = self.held[base:].copy()
        seen = []
        for g in wanted:
            idx = [i - base for i in GROUP_INDEX[g]]
            v = _ref_values(values.get(g), len(idx))
            if v is not None:
                x[idx] = v
                seen.append(g)
        if not seen:
            return
        filtered = np.asarray(self.extra_filter(x, t), dtype=float)
        command, _ = self.extra_safety.apply(filtered, t)
        if command is None:
            return
        for g in seen:
            idx = GROUP_INDEX[g]
            self.held[idx] = np.asarray(command)[[i - base for i in idx]]
            tracked[g] = True


# --- variants of the real frames that take the other branches ---------------------------------

def _variants():
    """(name, points (frames, 33, 3), visibility (frames, 33)) from the real recordings."""
    out = []
    for name in ("moving", "still"):
        world, vis = _load(name)
        out.append((name, world, vis))
    world, vis = _load("moving")
    w, v = world.copy(), vis.copy()
    w[50:, [R_ELBOW, R_WRIST]] = np.nan          # the right arm leaves the view
    w[::7, L_ELBOW] = np.nan                     # the left elbow flickers
    w[::11, head.L_EYE_OUTER] = np.nan           # the face too
    w[::5, L_PINKY] = np.nan                     # and a hand point
    v[::3, R_INDEX] = 0.2                        # a poorly seen hand
    v[::4, :11] *= 0.45                          # a poorly seen face
    out.append(("holes", w, v))
    turned = world.copy()
    turned[:, :11] = turned[:, :11] * np.array([1.0, 1.0, -1.0])   # faces away: None branch
    out.append(("away", turned, vis))
    out.append(("no visibility", world, None))
    return out


VARIANTS = _variants()


@pytest.mark.parametrize("name,world,vis", VARIANTS, ids=[v[0] for v in VARIANTS])
def test_head_angles_agree_with_the_numpy_formulation(name, world, vis):
    seen = 0
    for i, pts in enumerate(world):
        v = None if vis is None else vis[i]
        got, want = head.head_angles(pts, v), ref_head_angles(pts, v)
        assert (got is None) == (want is None), (name, i, got, want)
        if want is not None:
            seen += 1
            assert got == pytest.approx(want, abs=TOL), (name, i)
            # The frames themselves, too (tuples now, arrays before).
            np.testing.assert_allclose(np.array(head.body_frame(pts)),
                                       np.array(ref_body_frame(pts)), atol=TOL)
    assert seen > 0 or name == "away"


@pytest.mark.parametrize("name,world,vis", VARIANTS, ids=[v[0] for v in VARIANTS])
def test_hand_openness_agrees_with_the_numpy_formulation(name, world, vis):
    for side in ("L", "R"):
        fast, slow = hands.HandOpenness(side), hands.HandOpenness(side)
        for i, pts in enumerate(world):
            v = None if vis is None else vis[i]
            got, want = hands.openness_from_pose(pts, side, v), ref_openness(pts, side, v)
            assert (got is None) == (want is None), (name, side, i)
            if want is not None:
                assert got == pytest.approx(want, abs=TOL)
            a = fast.update(pts, v)
            b = slow.from_raw(want)
            assert (a is None) == (b is None) and (a is None or abs(a - b) <= TOL)


@pytest.mark.parametrize("name,world,vis", VARIANTS, ids=[v[0] for v in VARIANTS])
def test_arms_in_view_agrees_with_the_numpy_formulation(name, world, vis):
    for pts in world:
        assert arms_in_view(pts) == ref_arms_in_view(pts)


@pytest.mark.parametrize("imitate", [None, {"arms": False}, {"head": False},
                                     {"hands": False}])
@pytest.mark.parametrize("name,world,vis", VARIANTS, ids=[v[0] for v in VARIANTS])
def test_imitation_step_agrees_with_the_numpy_formulation(name, world, vis, imitate):
    for filter_name in ("mean", "one_euro"):
        fast = ImitationPipeline(filter_name, FPS, speed_fraction=0.5, imitate=imitate)
        slow = RefPipeline(filter_name, FPS, speed_fraction=0.5, imitate=imitate)
        commanded = 0
        for i, pts in enumerate(world):
            v = None if vis is None else vis[i]
            p = None if i % 37 == 36 else pts    # now and then no person at all
            a, b = fast.step(p, i / FPS, v), slow.step(p, i / FPS, v)
            assert a.tracked == b.tracked, (name, filter_name, i)
            assert (a.command is None) == (b.command is None)
            if b.command is not None:
                commanded += 1
                assert isinstance(a.command, np.ndarray) and a.command.shape == (14,)
                np.testing.assert_allclose(a.command, b.command, atol=TOL, rtol=0)
        assert commanded > 0.5 * len(world)


# --- the arm solver's inner loops (arm_ik._solve_forearm, arm_reach._state) -----------------

def ref_solve_forearm(fx, fy, fz, prev_yaw):
    """arm_ik._solve_forearm as it was: every option through arm_ik._forearm_dir."""
    from peppertrace.core import arm_ik as ik
    bend = ik._dot_to_angle(fx)
    perp = math.hypot(fy, fz)
    if perp < 1e-12 or (prev_yaw is not None and bend < ik.STRAIGHT_RAD):
        return ik._solve_forearm(fx, fy, fz, prev_yaw)     # that branch is unchanged
    yaw = math.atan2(-fz, -fy)
    bend_max = ik._BEND_MAX_COLLISION if yaw <= ik._COLLISION_YAW else ik._BEND_MAX
    if ik._EYAW_LO <= yaw <= ik._EYAW_HI and ik._BEND_MIN <= bend <= bend_max:
        return yaw, bend, 1.0
    best = None
    for lo, hi, bmax in ik._FOREARM_REGIONS:
        if lo <= yaw <= hi:
            options = ((yaw, min(max(bend, ik._BEND_MIN), bmax)),)
        else:
            options = []
            for y0 in (lo, hi):
                wy, wz = -math.cos(y0), -math.sin(y0)
                b = math.atan2(fy * wy + fz * wz, fx)
                options.append((y0, min(max(b, ik._BEND_MIN), bmax)))
        for y, b in options:
            dx, dy, dz = ik._forearm_dir(y, b)
            d = dx * fx + dy * fy + dz * fz
            if best is None or d > best[2] + 1e-12:
                best = (y, b, d)
            elif prev_yaw is not None and d > best[2] - (1.0 - math.cos(ik.TIE_RAD)) and \
                    abs(y - prev_yaw) < abs(best[0] - prev_yaw):
                best = (y, b, d)
    return best


def _real_targets():
    """Body-frame unit (upper arm, forearm) pairs of both arms of every real recorded frame
    (the right arm mirrored onto the left, as the solver takes it)."""
    from peppertrace.bench.reach_reference import body_targets
    out = []
    for name in ("moving", "still"):
        world, _ = _load(name)
        for pts in world[::3]:
            t = body_targets(pts)
            out += [(tuple(t[0]), tuple(t[1])), (tuple(t[2]), tuple(t[3]))]
    return out


def test_forearm_solver_agrees_with_its_reference_on_real_arms():
    from peppertrace.core import arm_ik as ik
    rng = np.random.default_rng(5)
    outside = 0
    for u, f in _real_targets():
        for p, r in zip(rng.uniform(ik._PITCH_LO, ik._PITCH_HI, 6),
                        rng.uniform(ik._ROLL_LO, ik._ROLL_HI, 6)):
            x, y, z = ik._upper_frame(p, r)
            fx, fy, fz = (sum(a * b for a, b in zip(axis, f)) for axis in (x, y, z))
            for prev_yaw in (None, -1.2, 0.4):
                got, want = ik._solve_forearm(fx, fy, fz, prev_yaw), \
                    ref_solve_forearm(fx, fy, fz, prev_yaw)
                outside += want[2] < 1.0
                assert got == pytest.approx(want, abs=1e-12)
    assert outside > 100     # the out-of-reach branch ran


def test_refinement_state_agrees_with_its_primitives_on_real_arms():
    from peppertrace.core import arm_ik as ik, arm_reach
    rng = np.random.default_rng(6)
    for u, f in _real_targets():
        for p, r in zip(rng.uniform(ik._PITCH_LO, ik._PITCH_HI, 4),
                        rng.uniform(ik._ROLL_LO, ik._ROLL_HI, 4)):
            for prev_yaw in (None, 0.7):
                got = arm_reach._state(p, r, u, f, prev_yaw)
                want = arm_reach._state_reference(p, r, u, f, prev_yaw)
                assert got == pytest.approx(want, abs=1e-12)


def test_head_and_hands_safety_clamps_as_the_command_rule_does():
    from peppertrace.core.imitation import ExtraSafety
    rng = np.random.default_rng(8)
    fast, rule = ExtraSafety(0.5), ExtraSafety(0.5)
    rule._fast = False                      # the CommandRule.clamp path
    assert fast._fast
    x = rng.uniform([-2.5, -1.0, -0.3, -0.3], [2.5, 0.8, 1.3, 1.3], (3000, 4))
    x[::9, 0] = rng.uniform(-1.7, -1.5, len(x[::9]))   # past the table's last row
    for k, v in enumerate(x):
        a, b = fast.apply(v, k / FPS), rule.apply(v, k / FPS)
        assert a == b


def test_arm_safety_clamps_as_the_command_rule_does():
    from peppertrace.core.pepper import ARM_JOINTS, COLLISION_ELBOW_ROLL, COLLISION_ELBOW_YAW
    from peppertrace.core.safety import SafetyStage
    rng = np.random.default_rng(9)
    stage = SafetyStage(0.5)
    x = rng.uniform(-2.6, 2.6, (5000, 10))
    x[::3, 2] = -COLLISION_ELBOW_YAW - rng.uniform(0, 0.5, len(x[::3]))   # into the zone
    x[::4, 7] = COLLISION_ELBOW_YAW + rng.uniform(0, 0.5, len(x[::4]))
    x[::5, [2, 7]] = [-COLLISION_ELBOW_YAW, COLLISION_ELBOW_YAW]         # on its edge
    collided = 0
    for v in x.tolist():
        q = stage.rule.clamp(dict(zip(ARM_JOINTS, v)), {})
        want = [q[j] for j in ARM_JOINTS]
        got = stage._clamp(v)
        collided += got[3] == -COLLISION_ELBOW_ROLL or got[8] == COLLISION_ELBOW_ROLL
        assert got == want
    assert collided > 100     # the collision limit's branch ran
