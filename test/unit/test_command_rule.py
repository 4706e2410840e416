"""The one rule for every arm command (issue 11 Build 1), on crafted and generated trajectories."""
import math

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from peppertrace.core.command_rule import CommandRule, RuleChecker, violations
from peppertrace.core.pepper import (ARM_JOINTS, COLLISION_ELBOW_ROLL, COLLISION_ELBOW_YAW,
                                     JOINT_LIMITS, LEFT_ARM_JOINTS, MAX_VELOCITY, REST_POSTURE,
                                     RIGHT_ARM_JOINTS)

LEFT = list(LEFT_ARM_JOINTS)
REST_LEFT = [REST_POSTURE[j] for j in LEFT]


def rule(fraction=0.5, pose=REST_POSTURE, **kw):
    r = CommandRule(fraction, **kw)
    r.seed(pose)
    return r


def test_jump_in_5_ms_is_retimed_not_sent_fast():
    r = rule(1.0)
    target = list(REST_LEFT)
    target[0] -= 3.5
    res = r.apply(LEFT, [(target, 0.005)])
    assert not res.refused and res.retimed
    (q, t), = res.points
    assert q[0] == pytest.approx(REST_LEFT[0] - 3.5)
    assert t == pytest.approx(3.5 / MAX_VELOCITY["LShoulderPitch"], rel=1e-4)
    assert res.stretch == pytest.approx(t / 0.005)
    assert res.added_s == pytest.approx(t - 0.005)
    assert violations(LEFT, res.points, 1.0, REST_POSTURE) == []
    # The raw message breaks the rule: the checker sees it.
    found = violations(LEFT, [(target, 0.005)], 1.0, REST_POSTURE)
    assert [v.kind for v in found] == ["speed"] and found[0].joint == "LShoulderPitch"


def test_zero_time_from_start_takes_the_time_the_move_needs():
    r = rule(0.5)
    target = list(REST_LEFT)
    target[3] = -1.0
    res = r.apply(LEFT, [(target, 0.0)])
    need = abs(-1.0 - REST_LEFT[3]) / (0.5 * MAX_VELOCITY["LElbowRoll"])
    assert res.points[0][1] == pytest.approx(need, rel=1e-4)
    assert res.stretch == math.inf and res.retimed


def test_multi_point_gaps_are_each_checked_and_later_points_shift():
    r = rule(0.5)
    a, b = list(REST_LEFT), list(REST_LEFT)
    a[0] -= 0.1
    b[0] -= 1.1
    res = r.apply(LEFT, [(a, 1.0), (b, 1.01), (b, 2.0)])
    times = [t for _, t in res.points]
    assert times[0] == pytest.approx(1.0)          # slow enough: kept
    need = 1.0 / (0.5 * MAX_VELOCITY["LShoulderPitch"])
    assert times[1] - times[0] == pytest.approx(need, rel=1e-4)
    assert times[2] - times[1] == pytest.approx(0.99)   # the later gap is kept, shifted
    assert violations(LEFT, res.points, 0.5, REST_POSTURE) == []


def test_non_finite_refuses_the_whole_message_naming_the_joint():
    r = rule()
    bad = list(REST_LEFT)
    bad[4] = math.nan
    res = r.apply(LEFT, [(REST_LEFT, 0.5), (bad, 1.0)])
    assert res.refused and res.points == [] and "LWristYaw" in res.reason
    assert "point 2" in res.reason
    res = r.apply(LEFT, [(REST_LEFT, math.inf)])
    assert res.refused and "time_from_start" in res.reason
    # The refused message did not move the rule's idea of where the arm is.
    assert r.last["LWristYaw"] == REST_POSTURE["LWristYaw"]


def test_unknown_joint_unseeded_joint_and_malformed_points_are_refused():
    assert rule().apply(["HeadYaw"], [([0.0], 1.0)]).refused      # unseeded
    # Pepper balances on its hip and knee: no rule takes them, seeded or not.
    assert "HipPitch" in rule(pose={"HipPitch": 0.0}).apply(["HipPitch"], [([0.0], 1.0)]).reason
    assert "LElbowYaw" in CommandRule(0.5).apply(LEFT, [(REST_LEFT, 1.0)]).reason
    assert CommandRule(0.5, allow_unseeded=True).apply(LEFT, [(REST_LEFT, 0.0)]).points
    assert rule().apply(LEFT, [([0.0] * 3, 1.0)]).refused
    assert rule().apply(LEFT + ["LShoulderPitch"], [([0.0] * 6, 1.0)]).refused
    with pytest.raises(ValueError):
        CommandRule(math.inf)
    with pytest.raises(ValueError):
        CommandRule(1.5)
    with pytest.raises(ValueError):
        CommandRule(0.5, joints=["KneePitch"])


def test_head_joints_come_from_tables():
    limits = dict(JOINT_LIMITS, HeadYaw=(-2.0857, 2.0857))
    speeds = dict(MAX_VELOCITY, HeadYaw=7.0)
    r = CommandRule(0.5, joints=ARM_JOINTS + ("HeadYaw",), limits=limits, max_velocity=speeds)
    r.seed({"HeadYaw": 0.0})
    (q, t), = r.apply(["HeadYaw"], [([3.0], 0.0)]).points
    assert q == [2.0857] and t == pytest.approx(2.0857 / 3.5, rel=1e-4)


def test_clamps_limits_and_collision_limit():
    r = rule(1.0)
    wanted = list(REST_LEFT)
    wanted[0] = 3.0
    wanted[2], wanted[3] = -1.5, -1.55
    res = r.apply(LEFT, [(wanted, 5.0)])
    (q, _), = res.points
    assert q[0] == JOINT_LIMITS["LShoulderPitch"][1]
    assert q[3] == pytest.approx(-COLLISION_ELBOW_ROLL)
    assert res.clamped == ["LShoulderPitch", "LElbowRoll"]
    # Half a pair: the other half comes from the last command.
    r.seed(dict(REST_POSTURE, LElbowYaw=-1.5))
    (q, _), = r.apply(["LElbowRoll"], [([-1.55], 5.0)]).points
    assert q == [pytest.approx(-COLLISION_ELBOW_ROLL)]


def test_move_that_would_cut_the_collision_zone_goes_round_its_corner():
    # Both poses are allowed, the straight line between them is not (the lead-in's case).
    start = dict(REST_POSTURE, LElbowYaw=-0.5, LElbowRoll=-1.5)
    end = [REST_POSTURE["LShoulderPitch"], REST_POSTURE["LShoulderRoll"], -1.5, -1.3, 0.0]
    assert [v.kind for v in violations(LEFT, [(end, 5.0)], 1.0, start)] == ["collision path"]
    r = rule(1.0, pose=start)
    res = r.apply(LEFT, [(end, 5.0)])
    assert res.waypoints == 1 and len(res.points) == 2
    assert res.points[0][0][2:4] == [pytest.approx(-COLLISION_ELBOW_YAW),
                                     pytest.approx(-COLLISION_ELBOW_ROLL)]
    assert res.points[1][0] == end and res.points[1][1] == pytest.approx(5.0)
    assert violations(LEFT, res.points, 1.0, start) == []
    # The next message starts at the end, outside the zone: no more waypoints.
    assert r.apply(LEFT, [(end, 0.5)]).waypoints == 0


def test_checker_reports_each_kind():
    out = list(REST_LEFT)
    out[1] = 2.0
    kinds = {v.kind for v in violations(LEFT, [(out, 10.0)], 0.5, REST_POSTURE)}
    assert kinds == {"limit"}
    zone = list(REST_LEFT)
    zone[2], zone[3] = -1.5, -1.55
    assert {v.kind for v in violations(LEFT, [(zone, 10.0)], 0.5, REST_POSTURE)} == {"collision"}
    assert {v.kind for v in violations(LEFT, [(REST_LEFT, 1.0), (REST_LEFT, 1.0)], 0.5,
                                       REST_POSTURE)} == {"time"}
    nan = list(REST_LEFT)
    nan[0] = math.nan
    assert {v.kind for v in violations(LEFT, [(nan, 1.0)], 0.5)} == {"non-finite"}
    checker = RuleChecker(0.5, REST_POSTURE)
    far = list(REST_LEFT)
    far[0] -= 2.0
    assert checker.check(LEFT, [(far, 10.0)]) == []
    assert checker.check(LEFT, [(REST_LEFT, 0.1)])   # from the previous message's end: fast
    assert checker.messages == 2 and len(checker.found) == 1


# --- generated trajectories ------------------------------------------------------------
angle = st.one_of(st.floats(-4.0, 4.0), st.sampled_from([math.nan, math.inf, -math.inf]),
                  st.floats(-2.1, 2.1))
finite_angle = st.floats(-4.0, 4.0)
arm = st.sampled_from([LEFT, list(RIGHT_ARM_JOINTS), list(ARM_JOINTS)])


@st.composite
def message(draw, names, finite=False):
    n = draw(st.integers(0, 5))
    points = []
    t = 0.0
    for _ in range(n):
        t = max(0.0, t + draw(st.sampled_from([0.0, 0.001, 0.005, 0.03, 0.1, 0.5, -0.01])))
        positions = draw(st.lists(finite_angle if finite else angle, min_size=len(names),
                                  max_size=len(names)))
        points.append((positions, t))
    return points


@st.composite
def stream(draw, finite=False):
    names = draw(arm)
    seed = {j: draw(st.floats(-2.2, 2.2)) for j in ARM_JOINTS}
    fraction = draw(st.sampled_from([0.05, 0.2, 0.5, 1.0]))
    messages = draw(st.lists(message(names, finite), min_size=1, max_size=6))
    return names, seed, fraction, messages


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(stream())
# Found by hypothesis: a corner waypoint halfway from a measured pose outside a limit.
@example((list(RIGHT_ARM_JOINTS), dict({j: 0.0 for j in ARM_JOINTS}, RElbowRoll=2.0), 0.05,
          [[([0.0, 0.0, 2.0, 1.0, 0.0], 0.0)]]))
def test_generated_streams_send_nothing_over_speed_out_of_limits_or_nan(case):
    names, seed, fraction, messages = case
    r = CommandRule(fraction)
    r.seed(seed)
    checker = RuleChecker(fraction, seed)
    for points in messages:
        res = r.apply(names, points)
        finite = all(math.isfinite(v) for p, _ in points for v in p)
        assert res.refused == (not finite)
        if res.refused:
            assert res.points == []
            continue
        assert checker.check(names, res.points) == [], res
        assert res.stretch >= 1.0 and res.added_s >= 0.0
        # Never dropped: every wanted point is sent (clamped), in order, and last.
        assert len(res.points) == len(points) + res.waypoints
        if points:
            limits = [JOINT_LIMITS[n] for n in names]
            wanted = [min(max(v, lo), hi) for v, (lo, hi) in zip(points[-1][0], limits)]
            for n, a, b in zip(names, res.points[-1][0], wanted):
                # Only the collision clamp may move a clamped angle further.
                assert a == pytest.approx(b) or n.endswith("ElbowRoll") or n.endswith("ElbowYaw")
    assert checker.found == []


@settings(max_examples=150, deadline=None)
@given(stream(finite=True))
def test_generated_streams_keep_their_timing_when_slow_enough(case):
    names, seed, fraction, messages = case
    r = CommandRule(fraction)
    r.seed(seed)
    for points in messages:
        res = r.apply(names, points)
        if not res.retimed and res.waypoints == 0:
            assert [t for _, t in res.points] == pytest.approx([t for _, t in points])
