"""HeadPitch's plot shows the range in force (issue 16: the head against its limits): the
pitch range at the commanded HeadYaw drawn over time, and "at limit" judged against the yaw's
range, where Pepper really clamps. Real offscreen widget, grabbed."""
import math

import numpy as np
import pytest

from peppertrace.core import head_limits
from peppertrace.core.pepper import ARM_JOINTS, HAND_JOINTS, HEAD_JOINTS
import plot_pixels
from plot_pixels import near, on_screen, pixels

PARTS = HEAD_JOINTS + HAND_JOINTS
YAW, PITCH = PARTS.index("HeadYaw"), PARTS.index("HeadPitch")
BOUND = (0xFF, 0x6A, 0x6A)
UP_TURNED = math.radians(13.5)     # the highest pitch with |HeadYaw| >= 91.4 deg
UP_STRAIGHT = math.radians(25.5)


def shown(qtbot, joints=PARTS):
    return plot_pixels.shown(qtbot, 0.02, joints)


def turning(now=100.0, pitch=UP_TURNED):
    """9.8 s at 50 Hz: the head straight, turning to 1.8 rad from -7 s to -3 s, then held;
    the pitch held at `pitch`, the hands half open."""
    t = now - 9.8 + np.arange(490) / 50.0
    v = np.full((len(t), len(PARTS)), 0.5)
    v[:, YAW] = np.clip((t - (now - 7.0)) / 4.0, 0.0, 1.0) * 1.8
    v[:, PITCH] = pitch
    return t, v


EMPTY = (np.zeros(0), np.zeros((0, len(PARTS))))


def test_the_pitch_range_follows_the_commanded_yaw_and_the_narrowed_limit_is_at_limit(qtbot):
    w = shown(qtbot)
    t, v = turning(pitch=0.0)
    w.update_data(100.0, (t, v), EMPTY)
    assert not w.highlighted.any()
    lo_curve, hi_curve = w.pitch_bound_curves
    for curve, side in ((lo_curve, 0), (hi_curve, 1)):
        xs, ys = curve.getData()
        # Each point is the table's range at the yaw commanded then.
        yaw = np.interp(xs + 100.0, t, v[:, YAW])
        assert ys == pytest.approx(head_limits.pitch_ranges(yaw)[side], abs=1e-9)
        # A still head is a flat line of two points: fewer than the turning ramp's.
        thinned = len(w.commanded_curves[PITCH].getData()[0])
        assert len(xs) < thinned * 0.6 and xs[-1] == pytest.approx(t[-1] - 100.0)
    assert hi_curve.getData()[1][0] == pytest.approx(UP_STRAIGHT)
    assert hi_curve.getData()[1][-1] == pytest.approx(UP_TURNED)
    img = pixels(w)
    # Drawn where the range is: narrow with the head turned, at the plain bands' edges before.
    assert near(img, *on_screen(w, PITCH, -1.0, UP_TURNED), BOUND)
    assert near(img, *on_screen(w, PITCH, -1.0, math.radians(-35.0)), BOUND)
    assert not near(img, *on_screen(w, PITCH, -1.0, UP_STRAIGHT), BOUND)
    assert near(img, *on_screen(w, PITCH, -8.5, UP_STRAIGHT - 0.005), BOUND, r=3)
    # A pitch the plain limits allow, at the turned head's limit: at limit.
    t, v = turning()
    w.update_data(100.0, (t, v), EMPTY)
    assert list(np.flatnonzero(w.highlighted)) == [PITCH]
    assert w.plots[PITCH].titleLabel.text.endswith("AT LIMIT")
    assert "0.24] rad (its range at this HeadYaw)" in w.plots[PITCH].toolTip()
    # The same pitch with the head straight again is well inside its range.
    v[:, YAW] = 0.0
    w.update_data(100.0, (t, v), EMPTY)
    assert not w.highlighted.any() and not w.plots[PITCH].titleLabel.text.endswith("LIMIT")
    assert w.plots[PITCH].toolTip().startswith("red lines")
    assert len(hi_curve.getData()[0]) == 2


def test_the_measured_pitch_is_judged_against_the_measured_yaw(qtbot):
    w = shown(qtbot)
    t, v = turning()
    commanded = v.copy()
    commanded[:, YAW] = 0.0
    commanded[:, PITCH] = 0.0
    w.update_data(100.0, (t, commanded), (t, v))   # the robot turned, and at its limit
    assert list(np.flatnonzero(w.highlighted)) == [PITCH]
    # The lines are the commanded yaw's range (the one the command rule clamps to).
    assert w.pitch_bound_curves[1].getData()[1] == pytest.approx(
        [head_limits.pitch_range(0.0)[1]] * 2)
    w.update_data(100.0, (t, commanded), (t, commanded))
    assert not w.highlighted.any()


def test_no_head_yaw_no_lines_and_the_empty_lines_cost_nothing(qtbot):
    w = shown(qtbot)
    t, v = turning()
    v[:, YAW] = np.nan
    w.update_data(100.0, (t, v), EMPTY)
    assert all(not len(c.getData()[0]) for c in w.pitch_bound_curves)
    assert not w.highlighted.any()      # judged against the plain limits only
    drawn = w.curves_drawn
    w.update_data(100.1, (t, v), EMPTY)
    assert w.curves_drawn == drawn + 3  # HeadPitch and the two hands; not the empty lines
    # A gap in the yaw is a gap in the lines.
    t, v = turning()
    v[100:200, YAW] = np.nan
    w.update_data(100.0, (t, v), EMPTY)
    assert len(w.pitch_bound_curves[1]._polylines()) == 2
    # The arm plots have no HeadPitch: no lines there.
    assert shown(qtbot, ARM_JOINTS).pitch_bound_curves == ()
