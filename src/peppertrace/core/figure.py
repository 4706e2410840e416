"""Pepper's body as the stick figures draw it: one set of proportions for every drawing.

Points are in the torso frame of the forward kinematics (x forward, y left, z up, metres).
The OpenCV figure (io/stick_figure.py: pepper_sim's image, the showcase report) and the Qt
widget (gui/stick_figure.py) both draw these, so the two pictures of one pose agree.
"""
import math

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


# Where the face looks, drawn from the head's centre; hands as circles that grow as they open.
GAZE_LENGTH = 0.16
HAND_MARKS = {"L": "LHand", "R": "RHand"}


def head_and_hands(angles):
    """Extra figure keys from HeadYaw/HeadPitch/LHand/RHand in `angles` (those given, finite):
    "Gaze" the point the face looks at (torso frame; HeadYaw turns it left, HeadPitch down)
    and "LHandOpen"/"RHandOpen" the hands' openness (0.02 closed .. 0.98 open)."""
    out = {}
    yaw, pitch = _finite(angles.get("HeadYaw")), _finite(angles.get("HeadPitch"))
    if yaw is not None and pitch is not None:
        d = np.array([math.cos(pitch) * math.cos(yaw), math.cos(pitch) * math.sin(yaw),
                      -math.sin(pitch)])
        out["Gaze"] = np.asarray(HEAD_CENTRE) + GAZE_LENGTH * d
    for side, joint in HAND_MARKS.items():
        v = _finite(angles.get(joint))
        if v is not None:
            out[side + "HandOpen"] = min(max(v, 0.0), 1.0)
    return out


def _finite(v):
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None
