"""Pepper's body as the stick figures draw it: one set of proportions for every drawing.

Points are in the torso frame of the forward kinematics (x forward, y left, z up, metres).
The OpenCV figure (io/stick_figure.py: pepper_sim's image, the showcase report) and the Qt
widget (gui/stick_figure.py) both draw these, so the two pictures of one pose agree.
"""
import numpy as np

ARM_POINTS = ("Shoulder", "Elbow", "Wrist", "Hand")
# Pepper's head and neck above the torso origin, and its hip, drawn for orientation only.
NECK = (0.0, 0.0, 0.17)
HEAD_CENTRE = (0.0, 0.0, 0.28)
HEAD_RADIUS = 0.09
HIP = (0.0, 0.0, -0.30)
# The drawn box: a fully raised arm reaches about 0.5 m above the torso.
HALF_WIDTH = 0.55
Z_TOP, Z_BOTTOM = 0.65, -0.45


def finite_point(p):
    """p as a float (3,) array, or None when it is not three finite numbers."""
    try:
        a = np.asarray(p, dtype=float).reshape(3)
    except (TypeError, ValueError):
        return None
    return a if np.isfinite(a).all() else None


def view_coordinates(view, p):
    """(horizontal, up) of a point in a view, metres.

    Front view: the robot faces the viewer, so its left (+y) is on the picture's right.
    Side view: seen from the robot's right, so forward (+x) is on the picture's right.
    """
    return (p[1] if view == "front" else p[0]), p[2]
