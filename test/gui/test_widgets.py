"""Widgets on their own (no master): the stick figure draws what it is given."""
import pytest
from PyQt5.QtGui import QColor

from peppertrace.gui.stick_figure import ARM_COLOURS, StickFigure
from peppertrace.gui import model
from peppertrace.gui.widgets import LIGHT_COLOURS, StatusLight

pytestmark = pytest.mark.gui

# Hand-made: left arm straight out sideways, right arm straight forward.
POSITIONS = {
    "LShoulder": (-0.057, 0.15, 0.087), "LElbow": (-0.057, 0.33, 0.087),
    "LWrist": (-0.057, 0.48, 0.087), "LHand": (-0.057, 0.505, 0.087),
    "RShoulder": (-0.057, -0.15, 0.087), "RElbow": (0.124, -0.15, 0.087),
    "RWrist": (0.274, -0.15, 0.087), "RHand": (0.299, -0.15, 0.087),
}


def colour_columns(image, colour, x0, x1):
    """x positions in [x0, x1) where a pixel of `colour` is drawn."""
    xs = set()
    for x in range(x0, x1):
        for y in range(0, image.height(), 2):
            if QColor(image.pixel(x, y)) == colour:
                xs.add(x)
                break
    return xs


def test_stick_figure_front_and_side(qtbot):
    fig = StickFigure()
    qtbot.addWidget(fig)
    fig.resize(600, 300)
    fig.set_positions(POSITIONS)
    img = fig.grab().toImage()
    half = img.width() // 2
    left, right = ARM_COLOURS["L"], ARM_COLOURS["R"]
    # Front view: the robot faces us, its left arm (out along +y) is on our right.
    front_left = colour_columns(img, left, 0, half)
    front_right = colour_columns(img, right, 0, half)
    assert min(front_left) > half // 2 > max(front_right)
    assert max(front_left) - min(front_left) > 60  # spread sideways: the arm is out
    # Side view from its right: the forward right arm reaches to the right of the torso.
    side_right = colour_columns(img, right, half, img.width())
    assert max(side_right) - (half + half // 2) > 50


def test_stick_figure_says_when_it_cannot_draw(qtbot):
    fig = StickFigure()
    qtbot.addWidget(fig)
    fig.set_message("forward kinematics not available")
    assert fig.positions is None and fig.message.startswith("forward kinematics")


def test_status_light_colours(qtbot):
    light = StatusLight("Robot")
    qtbot.addWidget(light)
    light.set_colour(model.ERROR)
    assert light.colour == model.ERROR and "error" in light.toolTip()
    img = light.lamp.grab().toImage()
    assert img.pixelColor(8, 8).name() == LIGHT_COLOURS[model.ERROR]
