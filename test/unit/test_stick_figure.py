"""Stick figure drawing from hand-made forward-kinematics points."""
import numpy as np
import pytest

from peppertrace.core import pepper
from peppertrace.io import stick_figure
from peppertrace.io.stick_figure import COLOURS, draw_stick_figure

W, H = 480, 240


def arm(side, direction):
    """Shoulder, elbow, wrist, hand along `direction` from Pepper's shoulder."""
    y = 0.15 if side == "L" else -0.15
    base = np.array([-0.057, y, 0.087])
    d = np.asarray(direction, float)
    return {f"{side}Shoulder": base, f"{side}Elbow": base + 0.18 * d,
            f"{side}Wrist": base + 0.33 * d, f"{side}Hand": base + 0.355 * d}


def colour_columns(img, colour, x0, x1):
    mask = np.all(img[:H - 20, x0:x1] == colour, axis=2)   # above the legend
    cols = np.flatnonzero(mask.any(axis=0))
    return cols + x0


def test_left_arm_out_sideways_is_on_the_front_views_right():
    img = draw_stick_figure({**arm("L", (0, 1, 0)), **arm("R", (0, 0, -1))}, W, H)
    assert img.shape == (H, W, 3) and img.dtype == np.uint8
    left_cols = colour_columns(img, COLOURS["L"], 0, W // 2)
    right_cols = colour_columns(img, COLOURS["R"], 0, W // 2)
    centre = W // 4
    assert left_cols.min() > centre and left_cols.max() > centre + 60, "reaches far out"
    assert right_cols.max() < centre, "the right arm hangs on the image's left"


def test_arm_forward_points_right_in_the_side_view():
    img = draw_stick_figure(arm("R", (1, 0, 0)), W, H)
    cols = colour_columns(img, COLOURS["R"], W // 2, W)
    assert cols.max() > 3 * W // 4 + 60
    # Raised arm: up in the image, in both views.
    up = draw_stick_figure(arm("R", (0, 0, 1)), W, H)
    rows = np.flatnonzero(np.all(up == COLOURS["R"], axis=2).any(axis=1))
    down = draw_stick_figure(arm("R", (0, 0, -1)), W, H)
    rows_down = np.flatnonzero(np.all(down == COLOURS["R"], axis=2).any(axis=1))
    assert rows.min() < rows_down.min() - 50


def test_missing_and_non_finite_points_are_left_out():
    points = arm("L", (0, 1, 0))
    points["LWrist"] = (np.nan, 0, 0)
    points["LHand"] = "not a point"
    img = draw_stick_figure(points, W, H)
    assert colour_columns(img, COLOURS["L"], 0, W // 2).size > 0
    blank = draw_stick_figure({}, W, H)
    assert colour_columns(blank, COLOURS["L"], 0, W).size == 0


def test_too_small_is_refused():
    with pytest.raises(ValueError, match="at least 40x40"):
        draw_stick_figure({}, 20, 20)


def test_render_angles_uses_the_forward_kinematics(monkeypatch):
    seen = {}

    def fake_fk(angles):
        seen.update(angles)
        return arm("L", (0, 1, 0))

    monkeypatch.setattr(pepper, "forward_kinematics", fake_fk, raising=False)
    img = stick_figure.render_angles(dict(pepper.REST_POSTURE), W, H)
    assert seen == dict(pepper.REST_POSTURE)
    assert colour_columns(img, COLOURS["L"], 0, W // 2).size > 0


def test_render_angles_without_forward_kinematics_says_so(monkeypatch):
    monkeypatch.delattr(pepper, "forward_kinematics", raising=False)
    img = stick_figure.render_angles(dict(pepper.REST_POSTURE), W, H)
    assert img.shape == (H, W, 3) and img.std() > 0


def test_head_turn_and_open_hand_show_on_the_figure():
    from peppertrace.core.pepper import REST_POSTURE
    from peppertrace.io.stick_figure import GAZE
    straight = stick_figure.render_angles(dict(REST_POSTURE, HeadYaw=0.0, HeadPitch=0.0), W, H)
    left = stick_figure.render_angles(dict(REST_POSTURE, HeadYaw=1.2, HeadPitch=0.0), W, H)
    # Front view: the robot's left is on the picture's right.
    cols_straight = colour_columns(straight, GAZE, 0, W // 2)
    cols_left = colour_columns(left, GAZE, 0, W // 2)
    assert cols_left.max() > cols_straight.max() + 10
    # Without head angles there is no gaze line at all.
    assert colour_columns(stick_figure.render_angles(dict(REST_POSTURE), W, H), GAZE, 0, W).size == 0
    closed = stick_figure.render_angles(dict(REST_POSTURE, LHand=0.02), W, H)
    opened = stick_figure.render_angles(dict(REST_POSTURE, LHand=0.98), W, H)
    blue = lambda img: np.count_nonzero(np.all(img == COLOURS["L"], axis=2))
    assert blue(opened) > blue(closed)
