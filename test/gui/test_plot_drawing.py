"""What the live plots and the feed put on screen (a real offscreen widget, grabbed): the
newest sample is drawn after each redraw, a gap in the data stays a gap, a frame keeps its
colours and aspect ratio when scaled into the feed view, and fine detail is averaged."""
import numpy as np

from peppertrace.core.pepper import ARM_JOINTS, joint_limits
import plot_pixels
from plot_pixels import near, on_screen, pixels

COMMANDED = (0x36, 0xC5, 0xF0)


# Plot 1 (LShoulderRoll): plot 0 carries the legend over its top-left corner.
def shown(qtbot):
    return plot_pixels.shown(qtbot, 0.05)


def redraw(w, qtbot, now, t, v):
    empty = (np.zeros(0), np.zeros((0, len(ARM_JOINTS))))
    w.update_data(now, (t, v), empty)
    qtbot.wait(20)
    return pixels(w)


def test_the_newest_sample_is_drawn_after_each_redraw(qtbot):
    w = shown(qtbot)
    lo, hi = joint_limits(ARM_JOINTS[1])
    t = 100.0 - 5.0 + np.arange(250) / 50.0           # the last 5 s of the window
    v = np.full((250, len(ARM_JOINTS)), (lo + hi) / 2)
    v[-25:, 1] = lo + 0.25 * (hi - lo)                # the newest half second lower
    img = redraw(w, qtbot, t[-1], t, v)
    col, row = on_screen(w, 1, -0.1, v[-1, 1])
    assert near(img, col, row, COMMANDED)
    # A newer sample far from the old ones: there after the next redraw, not before.
    t2 = np.r_[t, t[-1] + 0.5]
    v2 = np.vstack([v, v[-1]])
    v2[-1, 1] = hi - 0.1 * (hi - lo)
    col2, row2 = on_screen(w, 1, -0.02, v2[-1, 1])
    assert not near(img, col2, row2, COMMANDED)
    img2 = redraw(w, qtbot, t2[-1], t2, v2)
    assert near(img2, col2, row2, COMMANDED)


def test_a_gap_stays_a_gap(qtbot):
    w = shown(qtbot)
    lo, hi = joint_limits(ARM_JOINTS[1])
    t = 100.0 - 9.0 + np.arange(450) / 50.0
    v = np.full((450, len(ARM_JOINTS)), (lo + hi) / 2)
    v[150:300, 1] = np.nan                            # 3 s with nothing, from -6 s to -3 s
    img = redraw(w, qtbot, 100.0, t, v)
    assert len(w.commanded_curves[1]._polylines()) == 2
    y = (lo + hi) / 2
    for x, drawn in ((-7.5, True), (-4.5, False), (-1.5, True)):
        col, row = on_screen(w, 1, x, y)
        assert near(img, col, row, COMMANDED) == drawn, (x, drawn)
    # The gap's edges are the samples beside it: no line is drawn across it.
    xs, ys = w.commanded_curves[1].getData()
    assert np.isnan(ys).any() and np.isfinite(ys[-1])


def test_a_single_finite_sample_between_gaps_draws_no_line(qtbot):
    w = shown(qtbot)
    t = 100.0 - 1.0 + np.arange(5) / 5.0
    v = np.full((5, len(ARM_JOINTS)), np.nan)
    v[2, 1] = 0.0
    v[:, 2] = 0.1
    w.update_data(100.0, (t, v), (t, v))
    assert w.commanded_curves[1]._polylines() == []
    assert len(w.commanded_curves[2]._polylines()) == 1


def test_the_feed_keeps_its_colours_and_aspect_and_averages_fine_detail(qapp):
    from peppertrace.gui.widgets import scale_to_fit
    img = np.zeros((640, 360, 3), np.uint8)
    img[:, :, 0] = 255                                # blue (BGR)
    img[200:400, 100:260] = (0, 0, 255)               # a red block
    small = scale_to_fit(img, 90, 300)
    assert (small.width(), small.height()) == (90, 160)
    assert small.pixelColor(2, 2).name() == "#0000ff"
    assert small.pixelColor(45, 75).name() == "#ff0000"
    stripes = np.zeros((640, 360, 3), np.uint8)
    stripes[::2] = 255                                # one-pixel lines: grey when shrunk 4x
    grey = scale_to_fit(stripes, 90, 160)
    assert 100 < grey.pixelColor(45, 80).red() < 155
    big = scale_to_fit(img, 720, 1280)                # larger than the frame: scaled up
    assert (big.width(), big.height()) == (720, 1280)
