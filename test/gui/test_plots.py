"""The live plots: what they are given is what they draw, thinned to the pixels, and a curve
with nothing new to show is left alone (no real window needed beyond the widget)."""
import numpy as np
import pytest

from peppertrace.core.pepper import (ARM_JOINTS, IMITATED_JOINTS, JOINT_LIMITS,
                                     LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS, joint_limits)


def plots(qtbot, **kw):
    from peppertrace.gui.plots import JointPlots
    w = JointPlots(10.0, 0.05, **kw)
    qtbot.addWidget(w)
    w.resize(800, 600)
    w.show()
    qtbot.waitExposed(w)
    return w


def series(n, width, rate=50.0, now=100.0):
    t = now - 9.9 + np.arange(n) / rate
    mid = np.array([sum(joint_limits(j)) / 2 for j in IMITATED_JOINTS[:width]])
    v = mid + 0.01 * np.sin(np.arange(n))[:, None]
    return t, v


def test_thin_keeps_the_newest_sample_and_at_most_the_asked_number():
    from peppertrace.gui.plots import thin
    for n in (0, 1, 49, 50, 51, 499, 500, 1000):
        idx = np.arange(n)[thin(n, 50)]
        assert len(idx) <= max(50, 0) and (n == 0 or idx[-1] == n - 1)
        if n <= 50:
            assert len(idx) == n
        else:
            assert len(idx) >= 25 and np.all(np.diff(idx) == np.diff(idx)[0])


def test_curves_get_fewer_points_than_pixels_and_end_at_the_newest(qtbot):
    w = plots(qtbot)
    t, v = series(500, 10)
    w.update_data(100.0, (t, v), (t, v))
    width = w.plots[0].getViewBox().width()
    for i, curve in enumerate(w.commanded_curves):
        xs, ys = curve.getData()
        assert 0 < len(ys) < width and len(ys) < 500
        assert ys[-1] == v[-1, i] and xs[-1] == pytest.approx(t[-1] - 100.0)


def test_a_joint_with_nothing_to_show_is_cleared_once_then_not_redrawn(qtbot):
    w = plots(qtbot)
    t, v = series(100, 10)
    v[:, 4] = np.nan            # LWristYaw never sent
    v[10:20, 2] = np.nan        # a gap in LElbowYaw
    empty = (np.zeros(0), np.zeros((0, 10)))
    w.update_data(100.0, (t, v), empty)
    first = w.curves_drawn
    assert first == 9           # the nine commanded joints with data; nothing measured
    xs, ys = w.commanded_curves[2].getData()
    assert np.isnan(ys[10:20]).all() and np.isfinite(ys[20:]).all()
    assert not len(w.commanded_curves[4].getData()[1])
    w.update_data(100.1, (t, v), empty)
    assert w.curves_drawn == first + 9     # the same nine again, the empty ones untouched
    # Data that left the window: each curve is cleared once, then nothing is drawn.
    w.update_data(200.0, empty, empty)
    assert w.curves_drawn == first + 18
    assert all(not len(c.getData()[1]) for c in w.commanded_curves)
    w.update_data(200.1, empty, empty)
    assert w.curves_drawn == first + 18


def test_fourteen_joints_in_two_columns_with_their_own_limits(qtbot):
    cols = (LEFT_ARM_JOINTS + ("HeadYaw", "LHand"), RIGHT_ARM_JOINTS + ("HeadPitch", "RHand"))
    w = plots(qtbot, joints=IMITATED_JOINTS, columns=cols)
    assert [p.titleLabel.text for p in w.plots] == list(IMITATED_JOINTS)
    t, v = series(60, 14)
    at = v.copy()
    at[-1, IMITATED_JOINTS.index("RHand")] = joint_limits("RHand")[1]
    w.update_data(100.0, (t, at), (t, v))
    assert list(np.flatnonzero(w.highlighted)) == [IMITATED_JOINTS.index("RHand")]
    assert w.plots[IMITATED_JOINTS.index("RHand")].titleLabel.text.endswith("AT LIMIT")
    with pytest.raises(ValueError, match="must name each"):
        plots(qtbot, joints=IMITATED_JOINTS, columns=(LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS))


def test_the_default_is_the_ten_arm_joints_left_arm_first_column(qtbot):
    w = plots(qtbot)
    assert w.joints == ARM_JOINTS
    assert list(w.lows) == [JOINT_LIMITS[j][0] for j in ARM_JOINTS]
    layout = w.ci.layout
    left = [layout.itemAt(r, 0).titleLabel.text for r in range(5)]
    assert left == list(LEFT_ARM_JOINTS)


def test_default_columns_split_the_joints_in_halves():
    from peppertrace.gui.plots import default_columns
    assert default_columns(ARM_JOINTS) == (LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS)
    assert default_columns(("HeadYaw", "HeadPitch", "LHand", "RHand")) == (
        ("HeadYaw", "HeadPitch"), ("LHand", "RHand"))
