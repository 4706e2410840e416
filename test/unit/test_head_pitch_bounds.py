"""HeadPitch's range in force over a buffer of samples (issue 16: the head plotted against its
limits): the vectorised table agrees with the scalar one the command rule clamps with, and the
GUI's "at limit" judges a pitch against its own sample's yaw."""
import math

import numpy as np
import pytest

from peppertrace.core import head_limits
from peppertrace.core.pepper import HEAD_JOINTS, joint_limits
from peppertrace.gui.buffers import at_limit, limits_in_force

DEG = math.radians


def test_the_vectorised_range_is_the_scalar_range_sample_by_sample():
    yaws = np.r_[np.linspace(-2.2, 2.2, 401), DEG(91.4), -DEG(91.4), 0.0, DEG(45.7)]
    lo, hi = head_limits.pitch_ranges(yaws)
    want = np.array([head_limits.pitch_range(float(y)) for y in yaws])
    assert lo == pytest.approx(want[:, 0], abs=1e-12)
    assert hi == pytest.approx(want[:, 1], abs=1e-12)
    assert head_limits.pitch_ranges([DEG(45.7)])[1][0] == pytest.approx(DEG(19.5))
    # Unknown yaws take the range asked for: the narrowest by default, like pitch_range(None).
    lo, hi = head_limits.pitch_ranges([np.nan, np.inf, 0.0])
    assert (lo[0], hi[0]) == (lo[1], hi[1]) == head_limits.NARROWEST
    assert (lo[2], hi[2]) == pytest.approx((DEG(-40.5), DEG(25.5)))
    lo, hi = head_limits.pitch_ranges(np.array([np.nan, 1.0]), unknown=(np.nan, np.nan))
    assert np.isnan(lo[0]) and np.isnan(hi[0]) and np.isfinite(hi[1])


def test_a_pitch_at_its_yaws_narrowed_limit_is_at_limit_and_not_with_the_head_straight():
    joints = ("HeadYaw", "HeadPitch", "LHand")
    lows = np.array([joint_limits(j)[0] for j in joints])
    highs = np.array([joint_limits(j)[1] for j in joints])
    up = DEG(13.5)          # the highest pitch with the head turned past 91.4 deg
    turned = np.array([1.8, up, 0.5])
    straight = np.array([0.0, up, 0.5])
    lo, hi = limits_in_force(turned, joints, lows, highs)
    assert hi[1] == pytest.approx(up) and lo[1] == pytest.approx(DEG(-35.0))
    assert (lo[[0, 2]] == lows[[0, 2]]).all() and (hi[[0, 2]] == highs[[0, 2]]).all()
    assert list(at_limit(turned, lo, hi, 0.02)) == [False, True, False]
    lo, hi = limits_in_force(straight, joints, lows, highs)
    assert list(at_limit(straight, lo, hi, 0.02)) == [False, False, False]
    # The plain limit still counts: the range in force is never wider than it.
    v = np.array([0.0, highs[1], 0.5])
    lo, hi = limits_in_force(v, joints, lows, highs)
    assert lows[1] <= lo[1] and hi[1] <= highs[1] and at_limit(v, lo, hi, 0.02)[1]
    # A yaw not known: judged against the plain limits only (nothing claimed about the table).
    lo, hi = limits_in_force(np.array([np.nan, up, 0.5]), joints, lows, highs)
    assert (lo[1], hi[1]) == (lows[1], highs[1])
    assert not at_limit(np.array([np.nan, up, 0.5]), lo, hi, 0.02)[1]


def test_many_samples_at_once_and_plots_without_the_head_keep_their_limits():
    joints = HEAD_JOINTS
    lows = np.array([joint_limits(j)[0] for j in joints])
    highs = np.array([joint_limits(j)[1] for j in joints])
    v = np.array([[0.0, 0.0], [DEG(45.7), 0.0], [-2.0, 0.0]])
    lo, hi = limits_in_force(v, joints, lows, highs)
    assert lo.shape == hi.shape == v.shape
    assert hi[:, 1] == pytest.approx([highs[1], DEG(19.5), DEG(13.5)], abs=1e-4)
    lo, hi = limits_in_force(np.array([0.1, 0.2]), ("HeadPitch", "LHand"), lows, highs)
    assert (lo == lows).all() and (hi == highs).all()
