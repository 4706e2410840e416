"""Filters: registry, the properties that define each, switching, and real MediaPipe data."""
import logging
import math
from pathlib import Path

import numpy as np
import pytest

from peppertrace.core.filters import (FILTERS, SwitchableFilter, defaults, filter_names,
                                      make_filter)
from peppertrace.core.retargeting import landmarks_to_vector
from peppertrace.core.trajectory import minimum_jerk

DATA = Path(__file__).resolve().parent.parent / "data"
RATE = 30.0


def run(f, xs, rate=RATE):
    return np.array([f(x, k / rate) for k, x in enumerate(xs)])


def joints(values):
    return np.repeat(np.asarray(values, float)[:, None], 10, axis=1)


@pytest.fixture(scope="module")
def still_angles():
    """Angles of a still person: real MediaPipe world landmarks, retargeted (test/data)."""
    world = np.load(DATA / "pose2sim_cam01_still_world.npy").astype(float)
    out = np.array([landmarks_to_vector(p) for p in world])
    assert np.isfinite(out).all()
    return out


@pytest.fixture(scope="module")
def moving_angles():
    world = np.load(DATA / "pose2sim_cam01_moving_world.npy").astype(float)
    return np.array([landmarks_to_vector(p) for p in world])


def jitter(y, skip=30):
    """RMS frame-to-frame change after the start, over joints that move at all."""
    d = np.diff(y[skip:], axis=0)
    moving = np.abs(d).max(0) > 0
    return float(np.sqrt((d[:, moving] ** 2).mean()))


def test_registry_and_defaults():
    assert filter_names() == ("none", "mean", "butterworth", "biological", "one_euro")
    for name in filter_names():
        f = make_filter(name, RATE)
        assert f.name == name and isinstance(f, FILTERS[name])
    assert defaults()["filter.butterworth.cutoff_hz"] == 2.0
    with pytest.raises(ValueError, match="none, mean, butterworth, biological, one_euro"):
        make_filter("kalman", RATE)
    with pytest.raises(ValueError, match="cutoff_hz"):
        make_filter("butterworth", RATE, cut_off=3)
    with pytest.raises(ValueError, match="half the frame rate"):
        make_filter("butterworth", 10.0, cutoff_hz=6.0)


@pytest.mark.parametrize("name", list(FILTERS))
def test_never_nan_and_nan_never_enters_state(name):
    f = make_filter(name, RATE)
    xs = joints(np.sin(np.arange(60) / 5.0))
    out = run(f, xs)
    assert np.isfinite(out).all()
    bad = xs[0].copy()
    bad[3] = np.nan
    held = f(bad, 2.0)
    assert np.isfinite(held).all() and held[3] == out[-1][3]
    assert np.isfinite(f(xs[0], 2.1)).all()
    # Before any output, a NaN input goes back as it is (the safety stage refuses it).
    fresh = make_filter(name, RATE)
    assert np.isnan(fresh(bad, 0.0)[3])
    with pytest.raises(ValueError, match="shape"):
        fresh(np.zeros(9), 0.0)


def test_mean_filling_window_passes_through_and_says_so_once(caplog):
    f = make_filter("mean", RATE, window=5)
    xs = joints(np.arange(10.0))
    with caplog.at_level(logging.INFO, logger="peppertrace.core.filters"):
        out = run(f, xs)
    np.testing.assert_array_equal(out[:4], xs[:4])  # filling: the input itself, not stale
    assert out[4][0] == pytest.approx(2.0)           # mean of 0..4
    assert out[9][0] == pytest.approx(7.0)
    assert f.ready and "filling its window" in f.notice
    assert sum("filling its window" in r.message for r in caplog.records) == 1


@pytest.mark.parametrize("rate", [15.0, 30.0, 60.0])
def test_butterworth_minus_3db_at_cutoff_for_the_actual_rate(rate):
    cutoff = 2.0
    t = np.arange(int(rate * 20)) / rate

    def gain(freq):
        f = make_filter("butterworth", rate, cutoff_hz=cutoff, order=2)
        y = run(f, joints(np.sin(2 * math.pi * freq * t)), rate)[:, 0]
        half = len(t) // 2  # past the transient
        return np.abs(y[half:]).max()

    assert 20 * math.log10(gain(cutoff)) == pytest.approx(-3.0, abs=0.3)
    assert gain(cutoff / 10) > 0.99
    assert gain(min(cutoff * 3, rate / 2.2)) < 0.2


def test_biological_is_minimum_jerk_and_continuous():
    f = make_filter("biological", 100.0, duration_s=0.3)
    f.reset(np.zeros(10))
    target = np.ones(10)
    # One new target, then nothing new: the output is exactly the minimum-jerk profile.
    t = np.arange(0, 0.5, 0.01)
    f(target, 0.0)
    seg = f._seg
    ys = np.array([f._state(tt)[0] for tt in t])
    np.testing.assert_allclose(ys, minimum_jerk(np.zeros(10), target, 0.3, t - seg[0]), atol=1e-12)
    # New targets at every frame (a moving input): position, velocity and acceleration stay
    # continuous across every restart.
    g = make_filter("biological", 30.0, duration_s=0.3)
    g.reset(np.zeros(10))
    for k in range(60):
        tk = k / 30.0
        before = g._state(tk)
        g(joints([math.sin(tk * 3) + (k > 20)])[0], tk)
        after = g._state(tk)
        for b, a in zip(before, after):
            np.testing.assert_allclose(a, b, atol=1e-9)
    # A step reaches its target with little overshoot.
    h = make_filter("biological", 30.0, duration_s=0.3)
    out = run(h, joints([0.0] * 5 + [1.0] * 40))
    assert out[-1][0] == pytest.approx(1.0, abs=0.01) and out[:, 0].max() < 1.03


def test_one_euro_less_lag_than_mean_at_equal_stillness_jitter(still_angles):
    oe = make_filter("one_euro", RATE)
    j_oe = jitter(run(oe, still_angles))
    raw = jitter(still_angles)
    assert j_oe < 0.6 * raw  # it does smooth a still person's jitter
    # The mean filter's window that is at least as jittery as One Euro... and the smallest
    # window that is at most as jittery: compare lag against that one (equal jitter).
    windows = range(2, 40)
    j_mean = {w: jitter(run(make_filter("mean", RATE, window=w), still_angles)) for w in windows}
    w_eq = min(w for w in windows if j_mean[w] <= j_oe)

    # Lag on a moving arm: a 1 rad/s ramp (a gesture), measured in steady state.
    ramp = joints(np.arange(90) / RATE * 1.0)

    def lag(f):
        y = run(f, ramp)[:, 0]
        return float(np.mean(ramp[60:, 0] - y[60:]) / 1.0)  # seconds

    lag_mean = lag(make_filter("mean", RATE, window=w_eq))
    lag_oe = lag(make_filter("one_euro", RATE))
    assert lag_mean == pytest.approx((w_eq - 1) / 2 / RATE, rel=1e-6)
    assert lag_oe < 0.6 * lag_mean, (lag_oe, lag_mean, w_eq)


@pytest.mark.parametrize("name", list(FILTERS))
def test_each_filter_on_real_still_and_moving_data(name, still_angles, moving_angles):
    """Jitter reduction on a still person, lag on the moving man (60 fps clip)."""
    f = make_filter(name, RATE)
    still = run(f, still_angles)
    assert np.isfinite(still).all()
    ratio = jitter(still) / jitter(still_angles)
    if name == "none":
        assert ratio == pytest.approx(1.0)
    else:
        assert ratio < 0.8, ratio
    g = make_filter(name, 60.0)
    moving = run(g, moving_angles, 60.0)
    assert np.isfinite(moving).all()
    # No filter may wander: it stays within the input's range per joint (small overshoot).
    span = moving_angles.max(0) - moving_angles.min(0)
    assert np.all(moving.max(0) <= moving_angles.max(0) + 0.05 * span + 1e-9)
    assert np.all(moving.min(0) >= moving_angles.min(0) - 0.05 * span - 1e-9)


@pytest.mark.parametrize("first", list(FILTERS))
@pytest.mark.parametrize("second", list(FILTERS))
def test_switching_never_jumps(first, second):
    sw = SwitchableFilter(first, RATE)
    xs = joints(np.sin(np.arange(120) / 8.0))
    out = [sw(x, k / RATE) for k, x in enumerate(xs[:60])]
    sw.set_filter(second)
    nxt = sw(xs[60], 60 / RATE)
    # The new filter continues from the last output toward the input: a step no bigger
    # than the gap between them, and (unless it is 'none', which is the input) well short
    # of snapping to the input, as a filter started cold would.
    gap = np.abs(xs[60] - out[-1]).max()
    step = np.abs(nxt - out[-1]).max()
    assert step <= gap + 1e-12
    if second != "none":
        assert step <= 0.5 * gap
    assert sw.name == second and np.isfinite(nxt).all()


def test_switching_to_unknown_filter_lists_valid_names():
    sw = SwitchableFilter("mean", RATE, {"mean": {"window": 3}})
    assert sw.filter.window == 3
    with pytest.raises(ValueError, match="one_euro"):
        sw.set_filter("median")
    assert sw.name == "mean"  # unchanged
