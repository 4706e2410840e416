"""A stick figure of Pepper's arms, head and hands, front and side view, drawn with OpenCV.

The body's proportions are peppertrace.core.figure's, shared with the GUI's widget.

`draw_stick_figure` takes the points of the forward kinematics (torso frame: x forward,
y left, z up, metres) so that it can be checked with points made by hand;
`render_angles` runs the forward kinematics first. The head's "Gaze" point and the hands'
openness ("LHandOpen", core.figure.head_and_hands) are drawn when the positions hold them.
"""
import math

import cv2
import numpy as np

from peppertrace.core.figure import (ARM_POINTS, HALF_WIDTH, HEAD_CENTRE, HEAD_RADIUS, HIP, NECK,
                                     Z_BOTTOM, Z_TOP, finite_point, head_and_hands,
                                     view_coordinates)

# BGR: the left arm blue, the right arm orange, so a mirrored figure is seen at once.
COLOURS = {"L": (220, 120, 30), "R": (30, 140, 240)}
BODY = (170, 170, 170)
GAZE = (90, 220, 90)
TEXT = (235, 235, 235)
BACKGROUND = (40, 40, 40)


def _projector(view, origin_x, width, height):
    scale = min(width / (2 * HALF_WIDTH), height / (Z_TOP - Z_BOTTOM))

    def project(p):
        horizontal, up = view_coordinates(view, p)
        u = origin_x + width / 2 + horizontal * scale
        v = (Z_TOP - up) * scale
        return int(round(u)), int(round(v))

    return project, scale


def draw_stick_figure(positions, width=480, height=240, title=None):
    """Draw the arms in `positions` ({"LShoulder": (x, y, z), ...}); return a (height, width, 3) uint8.

    The left half is the front view (facing the robot), the right half the side view (from
    the robot's right, forward to the right). Missing or non-finite points are left out.
    """
    width, height = int(width), int(height)
    if width < 40 or height < 40:
        raise ValueError(f"stick figure size {width}x{height} is too small: use at least 40x40")
    img = np.full((height, width, 3), BACKGROUND, np.uint8)
    half = width // 2
    cv2.line(img, (half, 0), (half, height - 1), (90, 90, 90), 1)
    given = dict(positions or {})
    openness = {s: given.get(s + "HandOpen") for s in "LR"}
    points = {k: finite_point(v) for k, v in given.items() if not k.endswith("HandOpen")}
    thick = max(2, height // 80)
    for i, view in enumerate(("front", "side")):
        project, scale = _projector(view, i * half, half, height)
        cv2.line(img, project(NECK), project(HIP), BODY, thick, cv2.LINE_AA)
        cv2.circle(img, project(HEAD_CENTRE), max(2, int(HEAD_RADIUS * scale)), BODY, thick,
                   cv2.LINE_AA)
        if points.get("Gaze") is not None:
            cv2.line(img, project(HEAD_CENTRE), project(points["Gaze"]), GAZE, thick + 1,
                     cv2.LINE_AA)
        shoulders = [points.get(s + "Shoulder") for s in "LR"]
        if all(s is not None for s in shoulders):
            cv2.line(img, project(shoulders[0]), project(shoulders[1]), BODY, thick, cv2.LINE_AA)
        # Draw the far arm first in the side view (seen from the right, the left arm is behind).
        for side in ("L", "R"):
            chain = [points.get(side + name) for name in ARM_POINTS]
            for a, b in zip(chain, chain[1:]):
                if a is not None and b is not None:
                    cv2.line(img, project(a), project(b), COLOURS[side], thick + 1, cv2.LINE_AA)
            for p in chain:
                if p is not None:
                    cv2.circle(img, project(p), thick + 1, COLOURS[side], -1, cv2.LINE_AA)
            hand, opened = points.get(side + "Hand"), openness[side]
            if hand is not None and isinstance(opened, (int, float)) and math.isfinite(opened):
                # An open hand is a wide ring, a closed one a small one.
                cv2.circle(img, project(hand), int(thick + 2 + 8 * opened), COLOURS[side], 2,
                           cv2.LINE_8)
        label = view if title is None or i else f"{title} - {view}"
        cv2.putText(img, label, (i * half + 6, 16), cv2.FONT_HERSHEY_SIMPLEX, 0.45, TEXT, 1,
                    cv2.LINE_AA)
    for k, side in enumerate("LR"):
        cv2.putText(img, f"{side} arm", (6 + 60 * k, height - 8), cv2.FONT_HERSHEY_SIMPLEX, 0.4,
                    COLOURS[side], 1, cv2.LINE_AA)
    return img


def draw_message(text, width=480, height=240):
    """An image of the figure's size that says why there is no figure."""
    img = np.full((int(height), int(width), 3), BACKGROUND, np.uint8)
    cv2.putText(img, text, (6, int(height) // 2), cv2.FONT_HERSHEY_SIMPLEX, 0.45, TEXT, 1,
                cv2.LINE_AA)
    return img


def forward_kinematics_function():
    """Pepper's forward kinematics, or None while peppertrace.core.pepper has none."""
    from peppertrace.core import pepper
    return getattr(pepper, "forward_kinematics", None)


def render_angles(angles, width=480, height=240):
    """Stick figure for a dict of joint angles (the arms', radians; the head's and the hands'
    when given), via the forward kinematics."""
    fk = forward_kinematics_function()
    if fk is None:
        return draw_message("no forward kinematics in peppertrace.core.pepper", width, height)
    clean = {k: float(v) for k, v in angles.items() if math.isfinite(float(v))}
    return draw_stick_figure({**fk(clean), **head_and_hands(clean)}, width, height)
