"""Gestures for NAOqi from a motion: keys, trim and time scale, re-timing, the command rule."""
import math

import numpy as np
import pytest

from peppertrace.core import bezier, gesture_formats as fmt
from peppertrace.core.command_rule import violations
from peppertrace.core.gesture import (GestureError, build_gesture, check, lead_in_time,
                                      motion_from_samples, trim_and_scale)
from peppertrace.core.gesture_rule import curve_violations, dense_points
from peppertrace.core.pepper import (ARM_JOINTS, COLLISION_ELBOW_ROLL, COLLISION_ELBOW_YAW,
                                     REST_VECTOR, joint_limits, max_velocity)

TOL = math.radians(2.0)


def wave(duration=6.0, rate=15.0, freq=0.5, amp=0.6, t0=1000.0):
    """Both arms waving, left slowly, right at `freq`: samples as a bag reader gives them."""
    out = []
    for t in np.arange(0.0, duration, 1.0 / rate):
        q = REST_VECTOR.copy()
        q[0] = 0.3 + 0.5 * np.sin(2 * np.pi * 0.3 * t)
        q[1] = 0.4 + 0.2 * np.sin(t)
        q[5] = -0.5 + amp * np.sin(2 * np.pi * freq * t)
        q[8] = 0.8 + 0.4 * np.sin(2 * np.pi * freq * t + 1.0)
        out.append((t0 + t, ARM_JOINTS, q.tolist()))
    return out


def assert_playable(g, source=None, tolerance=TOL):
    assert check(g) == []
    assert curve_violations(g) == []
    for i, name in enumerate(g.names):
        t, q = g.times[i], g.angles[i]
        assert t[0] > 0 and np.all(np.diff(t) > 0)
        lo, hi = joint_limits(name)
        assert np.all(q >= lo) and np.all(q <= hi)
        peak = bezier.segment_peak_speeds(t, q, g.slopes[i])
        assert np.all(peak <= max_velocity(name) * g.speed_fraction * (1 + 1e-6))
        st, sq = g.source[name]
        assert np.max(np.abs(g.evaluate(name, st) - sq)) <= tolerance + 1e-9


def test_keys_follow_the_recording_within_the_tolerance_with_few_keys():
    m = motion_from_samples(wave())
    g = build_gesture(m)
    assert_playable(g)
    samples = sum(len(t) for t, _ in m.tracks.values())
    assert g.key_count() < samples / 4
    # Joints that never move need only their two ends.
    assert len(g.times[g.names.index("LWristYaw")]) == 2
    assert g.warnings == [] and g.stretch == pytest.approx(1.0)


def test_tighter_tolerance_needs_more_keys_and_n_keys_gives_n():
    m = motion_from_samples(wave())
    loose = build_gesture(m, tolerance=math.radians(4))
    tight = build_gesture(m, tolerance=math.radians(0.5))
    assert tight.key_count() > loose.key_count()
    assert_playable(tight, tolerance=math.radians(0.5))
    g = build_gesture(m, max_keys=5)
    assert all(len(t) == 5 for n, t in zip(g.names, g.times)
               if np.ptp(m.tracks[n][1]) > 0)
    assert check(g) == []


def test_lead_in_reaches_the_first_pose_from_anywhere():
    lead = lead_in_time(ARM_JOINTS, 1.0)
    # ShoulderPitch: 4.17 rad at 7.34 rad/s, 1.5 x for a move at rest at both ends.
    assert lead >= 1.5 * (2 * 2.08567) / 7.34
    g = build_gesture(motion_from_samples(wave()))
    assert g.lead_in_s == lead
    assert min(t[0] for t in g.times) == pytest.approx(lead)


@pytest.mark.parametrize("start,end,speed", [(1.0, 4.0, 1.0), (0.0, 6.0, 0.5), (2.0, None, 1.5)])
def test_trim_and_speed_set_the_duration(start, end, speed):
    m = motion_from_samples(wave(rate=15.0))
    part = trim_and_scale(m, start, end, speed)
    g = build_gesture(part)
    assert g.stretch == pytest.approx(1.0)
    stop = m.duration if end is None else end
    # The kept samples: from the first at or after start to the last at or before stop.
    t = m.tracks["LShoulderPitch"][0]
    kept = t[(t >= start - 1e-9) & (t <= stop + 1e-9)]
    assert g.duration == pytest.approx(g.lead_in_s + (kept[-1] - kept[0]) / speed, abs=1e-6)
    first = kept[0]
    st, sq = g.source["LShoulderPitch"]
    np.testing.assert_allclose(st, g.lead_in_s + (kept - first) / speed, atol=1e-9)
    assert_playable(g)


def test_too_fast_is_retimed_with_a_warning_and_stays_under_the_maximum():
    m = motion_from_samples(wave(freq=1.0, amp=0.8))
    part = trim_and_scale(m, None, None, 4.0)   # RShoulderPitch at ~20 rad/s, max 7.34
    g = build_gesture(part)
    assert g.stretch > 2.0
    assert any("re-timed" in w for w in g.warnings)
    assert_playable(g)
    assert g.duration - g.lead_in_s > part.duration * 2.0


def test_speed_fraction_slows_the_gesture():
    m = motion_from_samples(wave(freq=0.8, amp=0.8))
    full = build_gesture(m, speed_fraction=1.0)
    half = build_gesture(m, speed_fraction=0.3)
    assert half.duration > full.duration
    assert_playable(half)


def test_reading_clamps_drops_nan_and_ignores_unknown_joints():
    names = ["LShoulderPitch", "LElbowYaw", "LElbowRoll", "Nose"]
    samples = [(0.0, names, [3.0, -1.5, -1.5, 1.0]),        # pitch over, elbow in collision
               (0.5, names, [float("nan"), -1.4, -1.4, 1.0]),
               (1.0, names, [0.0, 0.0, -0.5, 1.0])]
    m = motion_from_samples(samples)
    assert m.ignored == ("Nose",) and m.refused == 1 and m.clamped == 2
    assert m.tracks["LShoulderPitch"][1][0] == pytest.approx(2.08567)
    assert m.tracks["LElbowRoll"][1][0] == pytest.approx(-COLLISION_ELBOW_ROLL)
    assert len(m.tracks["LShoulderPitch"][0]) == 2 and len(m.tracks["LElbowYaw"][0]) == 3


def test_curves_stay_out_of_the_elbow_collision_zone():
    # The left elbow sweeps along the zone's corner: yaw past -60 deg while roll nears -78.
    samples = []
    for t in np.arange(0, 4, 1 / 15):
        q = REST_VECTOR.copy()
        q[2] = -COLLISION_ELBOW_YAW + 0.3 * np.sin(2 * t)
        q[3] = -COLLISION_ELBOW_ROLL - 0.3 * np.cos(2 * t) ** 2
        samples.append((t, ARM_JOINTS, q.tolist()))
    g = build_gesture(motion_from_samples(samples))
    assert_playable(g)
    points = dense_points(g, 0.002)
    yaw, roll = g.names.index("LElbowYaw"), g.names.index("LElbowRoll")
    for q, _ in points:
        assert not (q[yaw] <= -COLLISION_ELBOW_YAW - 1e-9 and q[roll] < -COLLISION_ELBOW_ROLL - 1e-7)


def test_bad_options_are_refused_with_the_fix():
    m = motion_from_samples(wave())
    with pytest.raises(GestureError, match="--speed"):
        trim_and_scale(m, speed=0)
    with pytest.raises(GestureError, match="not before --end"):
        trim_and_scale(m, 3.0, 2.0)
    with pytest.raises(GestureError, match="after the end"):
        trim_and_scale(m, 100.0, 200.0)
    with pytest.raises(GestureError, match="no commands"):
        motion_from_samples([])


def test_a_single_sample_gives_one_key_after_the_lead_in():
    m = motion_from_samples([(5.0, ARM_JOINTS, REST_VECTOR.tolist())])
    g = build_gesture(m)
    assert all(len(t) == 1 and t[0] == g.lead_in_s for t in g.times)
    assert check(g) == []


def test_bezier_handles_are_thirds_of_the_gaps_and_the_curve_passes_the_keys():
    t, q = np.array([1.0, 2.0, 2.5, 3.0, 4.0]), np.array([0.0, 0.6, 1.0, 0.5, 0.5])
    m = bezier.slopes(t, q)
    # At rest at both ends and at the peak (2.5) and where it turns flat (3.0); rising at 2.0.
    assert m[0] == m[-1] == m[2] == m[3] == 0.0 and m[1] > 0
    left, right = bezier.handles(t, m)
    np.testing.assert_allclose(left[:, 0], -np.diff(np.concatenate([[0], t])) / 3)
    np.testing.assert_allclose(right[:-1, 0], np.diff(t) / 3)
    np.testing.assert_allclose(bezier.evaluate(t, q, m, t), q)
    # Monotone between keys: never beyond the two keys' range.
    dense = np.linspace(1, 4, 3001)
    v = bezier.evaluate(t, q, m, dense)
    for a, b in zip(range(len(t) - 1), range(1, len(t))):
        seg = v[(dense >= t[a]) & (dense <= t[b])]
        assert seg.min() >= min(q[a], q[b]) - 1e-12 and seg.max() <= max(q[a], q[b]) + 1e-12
    # The analytic peak speed matches a fine finite difference.
    fd = np.max(np.abs(np.diff(v) / np.diff(dense)))
    assert np.max(bezier.segment_peak_speeds(t, q, m)) == pytest.approx(fd, rel=1e-2)


def test_every_format_holds_the_same_keys():
    g = build_gesture(motion_from_samples(wave()))
    doc = __import__("json").loads(fmt.json_text(g))
    assert doc["names"] == g.names
    for i in range(len(g.names)):
        np.testing.assert_allclose(doc["times"][i], g.times[i], atol=1e-6)
        np.testing.assert_allclose(doc["angles"][i], g.angles[i], atol=1e-6)
    rows = fmt.csv_text(g).splitlines()
    assert rows[0].split(",") == list(fmt.CSV_COLUMNS)
    assert len(rows) - 1 == g.key_count()
    curves = fmt.read_qianim(fmt.qianim(g))
    assert list(curves) == g.names
    for i, name in enumerate(g.names):
        c = curves[name]
        np.testing.assert_allclose(np.array(c["frames"]) / c["fps"], g.times[i],
                                   atol=0.5 / c["fps"] + 1e-9)
        np.testing.assert_allclose(c["values"], g.angles[i], atol=1e-6)
        st, sq = g.source[name]
        err = np.abs(fmt.evaluate_qianim_curve(c, st) - sq)
        assert err.max() <= TOL * (1 + fmt.QIANIM_SHIFT_SHARE) + 1e-9
        assert c["unit"] == "radian"


def test_rule_checker_agrees_on_the_dense_curve():
    g = build_gesture(trim_and_scale(motion_from_samples(wave(freq=1.0, amp=0.8)), speed=3))
    points = dense_points(g)
    assert violations(g.names, points, 1.0, previous=dict(zip(g.names, points[0][0]))) == []
    # The same curve played in half the time breaks the rule: the check can fail.
    fast = [(q, t / 2) for q, t in points]
    assert any(v.kind == "speed" for v in violations(g.names, fast, 1.0,
                                                     previous=dict(zip(g.names, fast[0][0]))))


def test_head_and_hands_are_exported_with_their_limits_and_units():
    names = ["HeadYaw", "HeadPitch", "LHand", "LShoulderPitch"]
    samples = [(t, names, [0.8 * np.sin(t), 0.9, 0.5 + 0.6 * np.sin(2 * t), 0.2])
               for t in np.arange(0, 4, 1 / 15)]
    m = motion_from_samples(samples)
    # HeadPitch 0.9 is over Aldebaran's documented 0.4451; LHand is clamped into 0.02..0.98.
    assert m.tracks["HeadPitch"][1].max() == pytest.approx(0.4451)
    assert m.tracks["LHand"][1].max() == pytest.approx(0.98)
    g = build_gesture(m)
    assert_playable(g)
    curves = fmt.read_qianim(fmt.qianim(g))
    assert curves["LHand"]["unit"] == "dimensionless" and curves["HeadYaw"]["unit"] == "radian"
