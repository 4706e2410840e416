"""The command rule for the head and the hands (issue 16 item 2): limits, speeds and the head
pitch range that narrows as the head turns (Aldebaran's table, core/head_limits.py)."""
import math

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from peppertrace.core import head_limits
from peppertrace.core.command_rule import CommandRule, RuleChecker, violations
from peppertrace.core.pepper import (HEAD_JOINTS, IMITATED_JOINTS, OTHER_JOINT_LIMITS,
                                     OTHER_MAX_VELOCITY, REST_POSTURE, hand_position, joint_limits)

HEAD = list(HEAD_JOINTS)
DEG = math.radians
POSE = dict(REST_POSTURE, HeadYaw=0.0, HeadPitch=0.0, LHand=0.5, RHand=0.5)


def rule(fraction=1.0, pose=POSE):
    r = CommandRule(fraction)
    r.seed(pose)
    return r


def test_documented_rows_and_the_narrowing_between_them():
    assert head_limits.pitch_range(0.0) == pytest.approx((DEG(-40.5), DEG(25.5)))
    for yaw in (DEG(91.4), DEG(100.0), 2.0857, -DEG(91.4), -2.0857):
        assert head_limits.pitch_range(yaw) == pytest.approx((DEG(-35.0), DEG(13.5)))
    # Halfway: halfway between the documented ranges, the same on either side.
    half = head_limits.pitch_range(DEG(45.7))
    assert half == pytest.approx((DEG(-37.75), DEG(19.5)))
    assert head_limits.pitch_range(-DEG(45.7)) == pytest.approx(half)
    # Narrowing: never wider as |yaw| grows.
    ranges = [head_limits.pitch_range(DEG(d)) for d in range(0, 121)]
    assert all(b[0] >= a[0] and b[1] <= a[1] for a, b in zip(ranges, ranges[1:]))
    assert head_limits.pitch_range(math.nan) == head_limits.NARROWEST


def test_pitch_over_the_yaw_table_is_clamped_and_the_checker_sees_it():
    # HeadPitch 0.40 is inside the plain limit (0.4451) but not with the head turned 100 deg.
    wanted = [DEG(100.0), 0.40]
    assert [v.kind for v in violations(HEAD, [(wanted, 10.0)], 1.0, POSE)] == ["head"]
    res = rule().apply(HEAD, [(wanted, 10.0)])
    (q, _), = res.points
    assert q == [pytest.approx(DEG(100.0)), pytest.approx(DEG(13.5))]
    assert res.clamped == ["HeadPitch"]
    assert violations(HEAD, res.points, 1.0, POSE) == []
    # The same pitch straight ahead is allowed and kept.
    (q, _), = rule().apply(HEAD, [([0.0, 0.40], 10.0)]).points
    assert q == [0.0, pytest.approx(0.40)]


def test_yaw_only_message_turns_as_far_as_the_held_pitch_allows():
    r = rule(pose=dict(POSE, HeadPitch=0.40))
    (q, _), = r.apply(["HeadYaw"], [([2.0], 10.0)]).points
    assert head_limits.inside(q[0], 0.40) and 0.3 < q[0] < 2.0
    assert head_limits.pitch_range(q[0])[1] == pytest.approx(0.40, abs=1e-6)


def test_turning_move_gets_a_waypoint_where_the_range_bends():
    # Both ends allowed; the straight line between them leaves the range at |yaw| = 91.4 deg.
    start = dict(POSE, HeadYaw=DEG(40.0), HeadPitch=DEG(20.0))
    end = [DEG(119.0), DEG(13.5)]
    assert [v.kind for v in violations(HEAD, [(end, 5.0)], 1.0, start)] == ["head path"]
    res = rule(pose=start).apply(HEAD, [(end, 5.0)])
    assert res.waypoints == 1
    assert res.points[0][0][0] == pytest.approx(DEG(91.4))
    assert res.points[1][0] == end
    assert violations(HEAD, res.points, 1.0, start) == []


def test_hands_clamped_into_the_robot_range_and_speed_limited():
    assert hand_position(0.0) == 0.02 and hand_position(1.0) == 0.98
    assert hand_position(0.5) == 0.5
    res = rule(0.1).apply(["LHand"], [([1.0], 0.001)])
    (q, t), = res.points
    assert q == [0.98] and res.clamped == ["LHand"] and res.retimed
    assert t == pytest.approx((0.98 - 0.5) / (0.1 * OTHER_MAX_VELOCITY["LHand"]), rel=1e-4)
    assert rule().apply(["RHand"], [([math.nan], 1.0)]).refused


# --- generated streams over the arms, the head and the hands ------------------------------
GROUPS = [HEAD, ["LHand"], ["RHand"], ["HeadYaw"], ["HeadPitch"], list(IMITATED_JOINTS)]
angle = st.one_of(st.floats(-2.5, 2.5), st.sampled_from([math.nan, math.inf]))


@st.composite
def stream(draw):
    names = draw(st.sampled_from(GROUPS))
    seed = {j: draw(st.floats(-2.2, 2.2)) for j in IMITATED_JOINTS}
    fraction = draw(st.sampled_from([0.05, 0.3, 1.0]))
    messages = []
    for _ in range(draw(st.integers(1, 5))):
        t, points = 0.0, []
        for _ in range(draw(st.integers(0, 4))):
            t += draw(st.sampled_from([0.0, 0.001, 0.02, 0.3]))
            points.append((draw(st.lists(angle, min_size=len(names), max_size=len(names))), t))
        messages.append(points)
    return names, seed, fraction, messages


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(stream())
# Found by hypothesis: a yaw-only turn back from a measured head pose outside its pitch range.
@example((["HeadYaw"], dict({j: 0.0 for j in IMITATED_JOINTS}, HeadYaw=2.0, HeadPitch=0.25),
          0.05, [[([0.0], 0.0)]]))
def test_generated_head_and_hand_streams_send_nothing_unsafe(case):
    names, seed, fraction, messages = case
    r = CommandRule(fraction)
    r.seed(seed)
    checker = RuleChecker(fraction, seed)
    for points in messages:
        res = r.apply(names, points)
        finite = all(math.isfinite(v) for p, _ in points for v in p)
        assert res.refused == (not finite)
        if res.refused:
            continue
        assert checker.check(names, res.points) == [], res
        assert len(res.points) == len(points) + res.waypoints
        for q, _ in res.points:
            pose = dict(zip(names, q))
            for n, v in pose.items():
                lo, hi = joint_limits(n)
                assert lo - 1e-9 <= v <= hi + 1e-9
            if "HeadPitch" in pose:
                yaw = pose.get("HeadYaw", r.last.get("HeadYaw"))
                assert head_limits.inside(yaw, pose["HeadPitch"], 1e-9)
    assert checker.found == []
    assert set(OTHER_JOINT_LIMITS) <= set(IMITATED_JOINTS)


def test_export_keeps_the_head_curves_inside_the_yaw_table():
    from peppertrace.core.gesture import build_gesture, motion_from_samples
    from peppertrace.core.gesture_rule import curve_violations, dense_points
    names = ["HeadYaw", "HeadPitch", "RHand"]
    samples = [(t, names, [1.9 * math.sin(t), 0.44, 0.5 + 0.5 * math.sin(3 * t)])
               for t in [k / 15 for k in range(90)]]
    g = build_gesture(motion_from_samples(samples))
    assert curve_violations(g) == []
    points = [dict(zip(g.names, q)) for q, _ in dense_points(g)]
    turned = [q["HeadPitch"] for q in points if abs(q["HeadYaw"]) >= DEG(91.4)]
    assert turned and max(turned) <= DEG(13.5) + 1e-9
    assert max(q["RHand"] for q in points) <= 0.98 + 1e-9


def test_replay_lead_in_takes_the_head_round_the_bend_of_its_range():
    from peppertrace.core.replay_safety import ReplaySafety
    pose = dict(POSE, HeadYaw=DEG(40.0), HeadPitch=DEG(20.0), LHand=0.2)
    safety = ReplaySafety(1.0, 0.3, pose)
    times, steps = safety.lead_in({"head": [DEG(119.0), DEG(13.5)], "left_hand": [0.9]},
                                  50.0, 1.0)
    checker = RuleChecker(0.3, pose)
    for step in steps:
        assert set(step) == {"head", "left_hand"}
        checker.check(HEAD, step["head"].points)
        checker.check(["LHand"], step["left_hand"].points)
        for q, _ in step["head"].points:
            assert head_limits.inside(q[0], q[1], 1e-9)
    assert checker.found == [], [str(v) for v in checker.found[:5]]
    assert [checker.last[j] for j in HEAD] == pytest.approx([DEG(119.0), DEG(13.5)])
    assert checker.last["LHand"] == pytest.approx(0.9)


def test_gui_tracking_from_status_and_events():
    from peppertrace.gui.tracked import Tracking
    t = Tracking()
    assert t.arms() == {"L": True, "R": True}           # not said yet: drawn as imitated
    assert t.from_status('{"tracked": {"left_arm": true, "right_arm": false, "head": true}}')
    assert t.parts["right_arm"] is False and t.parts["left_hand"] is None
    assert t.arms() == {"L": True, "R": False}
    assert t.from_event("right_arm_found") and t.parts["right_arm"] is True
    assert not t.from_event("right_arm_found")           # nothing new
    assert t.from_event("person_lost") and not any(t.parts.values())
    assert not t.from_status('{"filter": "none"}')       # a model without per-part tracking
    with pytest.raises(ValueError, match="tracked"):
        t.from_status('{"tracked": "yes"}')
    with pytest.raises(ValueError, match="JSON"):
        t.from_status("not json")
