"""The plots are drawn as a picture of their scene with the curves over it (gui.plot_canvas):
new data is drawn over the same picture, a change in the scene (a joint at its limit) draws
it again, and the legend stays over the curves as the scene had it."""
import numpy as np
import pyqtgraph as pg

from peppertrace.core.pepper import ARM_JOINTS, joint_limits
from peppertrace.gui.plots import ALERT_BG, NORMAL_BG
import plot_pixels
from plot_pixels import near, on_screen, pixels

COMMANDED = (0x36, 0xC5, 0xF0)
EMPTY = (np.zeros(0), np.zeros((0, len(ARM_JOINTS))))


def rgb(colour):
    return colour.red(), colour.green(), colour.blue()


def drawn(w, qtbot, t, v):
    w.update_data(t[-1], (t, v), EMPTY)
    qtbot.wait(30)
    return pixels(w)


def samples(values, seconds=9.0):
    t = 100.0 - seconds + np.arange(int(seconds * 50)) / 50.0
    return t, np.tile(np.asarray(values, dtype=float), (len(t), 1))


def test_new_data_is_drawn_over_the_same_picture(qtbot):
    w = plot_pixels.shown(qtbot, 0.05)
    mids = [sum(joint_limits(j)) / 2 for j in ARM_JOINTS]
    t, v = samples(mids)
    drawn(w, qtbot, t, v)
    pictures = w.pictures_drawn
    assert pictures >= 1
    lo, hi = joint_limits(ARM_JOINTS[2])
    v[-50:, 2] = lo + 0.2 * (hi - lo)                # the last second lower
    img = drawn(w, qtbot, t, v)
    assert w.pictures_drawn == pictures
    assert near(img, *on_screen(w, 2, -0.5, v[-1, 2]), COMMANDED)
    assert not near(img, *on_screen(w, 2, -0.5, mids[2]), COMMANDED)
    assert near(img, *on_screen(w, 2, -5.0, mids[2]), COMMANDED)


def test_a_joint_at_its_limit_draws_the_picture_again(qtbot):
    w = plot_pixels.shown(qtbot, 0.05)
    mids = [sum(joint_limits(j)) / 2 for j in ARM_JOINTS]
    t, v = samples(mids, seconds=1.0)                 # only the last second has a curve
    img = drawn(w, qtbot, t, v)
    empty_spot = [on_screen(w, i, -8.0, mids[i]) for i in (2, 3)]
    assert all(near(img, c, r, rgb(NORMAL_BG), 0) for c, r in empty_spot)
    pictures = w.pictures_drawn
    v[-1, 3] = joint_limits(ARM_JOINTS[3])[1]
    img = drawn(w, qtbot, t, v)
    assert w.highlighted[3] and w.pictures_drawn > pictures
    (c2, r2), (c3, r3) = empty_spot
    assert near(img, c3, r3, rgb(ALERT_BG), 0) and near(img, c2, r2, rgb(NORMAL_BG), 0)
    assert near(img, *on_screen(w, 3, -0.5, mids[3]), COMMANDED)   # the curve over it


def test_the_legend_stays_over_the_curves(qtbot):
    w = plot_pixels.shown(qtbot, 0.05)
    legend = w.mapFromScene(w.plots[0].legend.sceneBoundingRect()).boundingRect()
    row = legend.center().y()
    vb = w.plots[0].getViewBox()
    y = vb.mapSceneToView(w.mapToScene(legend.center())).y()
    t, v = samples([y] + [sum(joint_limits(j)) / 2 for j in ARM_JOINTS[1:]])
    img = drawn(w, qtbot, t, v)
    x_right = vb.mapSceneToView(w.mapToScene(legend.right() + 20, row)).x()
    assert near(img, *on_screen(w, 0, x_right, y), COMMANDED)
    # Inside the box, right of its text: the curve seen through the legend's dark brush.
    col = legend.right() - 4
    assert not near(img, col, row, COMMANDED)
    cover = pg.mkBrush(16, 16, 16, 200).color().alphaF()
    assert near(img, col, row, tuple(16 * cover + c * (1 - cover) for c in COMMANDED))


def test_a_joint_at_its_limit_leaves_the_layout_alone(qtbot):
    # The window's size for the arm plots: there a longer title once widened its column.
    w = plot_pixels.shown(qtbot, 0.05)
    w.resize(666, 395)
    mids = [sum(joint_limits(j)) / 2 for j in ARM_JOINTS]
    t, v = samples(mids, seconds=1.0)
    drawn(w, qtbot, t, v)
    where = [p.getViewBox().sceneBoundingRect() for p in w.plots]
    v[-1, 3] = joint_limits(ARM_JOINTS[3])[1]
    drawn(w, qtbot, t, v)
    assert w.plots[3].titleLabel.text.endswith("AT LIMIT")
    assert [p.getViewBox().sceneBoundingRect() for p in w.plots] == where
