"""Pepper's arms, head and hands as a stick figure, front and side, so a user without the robot
sees the pose: where the face looks (a green line), how open each hand is (a ring that grows
as it opens), and which arm is imitated (an arm not imitated is drawn dim and dashed)."""
import numpy as np
from PyQt5.QtCore import QPointF, QRectF, QSize, Qt
from PyQt5.QtGui import QColor, QPainter, QPen
from PyQt5.QtWidgets import QSizePolicy, QWidget

from peppertrace.core.figure import (ARM_POINTS, HEAD_CENTRE, HEAD_RADIUS, HIP, NECK, finite_point,
                                     head_and_hands, view_coordinates)
from peppertrace.core.pepper import forward_kinematics

ARM_COLOURS = {"L": QColor("#36c5f0"), "R": QColor("#ff9f1c")}
GAZE_COLOUR = QColor("#5ad15a")
_VIEW_HALF = 0.48  # metres shown either side of the torso origin


def figure_positions(angles):
    """Joint positions (FK_POINTS) from an angle dict: the core's forward kinematics, plus the
    head's gaze point and the hands' openness when the dict holds them (core.figure)."""
    return {**forward_kinematics(angles), **head_and_hands(angles)}


class StickFigure(QWidget):
    """Draws a positions dict {"LShoulder": xyz, ...}: front view (y, z) and side view (x, z)."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.positions = None
        self.tracked = {"L": True, "R": True}
        self.message = "waiting for /peppertrace/joint_angles"
        # It paints every pixel of itself: Qt need not paint the styled parents under it first.
        self.setAttribute(Qt.WA_OpaquePaintEvent)
        self.setMinimumSize(200, 110)
        self.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Expanding)

    def sizeHint(self):
        return QSize(480, 240)

    def set_positions(self, positions):
        self.positions = {k: np.asarray(v, dtype=float) for k, v in positions.items()}
        self.update()

    def set_tracked(self, arms):
        """{"L": bool, "R": bool}: which arms are imitated now."""
        if arms != self.tracked:
            self.tracked = dict(arms)
            self.update()

    def set_message(self, text):
        self.positions = None
        self.message = text
        self.update()

    def paintEvent(self, event):
        p = QPainter(self)
        p.setRenderHint(QPainter.Antialiasing)
        p.fillRect(self.rect(), QColor("#101010"))
        w, h = self.width(), self.height()
        panes = (("front", QRectF(0, 0, w / 2, h), lambda v: view_coordinates("front", v)),
                 ("side (from its right)", QRectF(w / 2, 0, w / 2, h),
                  lambda v: view_coordinates("side", v)))
        for title, rect, project in panes:
            p.setPen(QColor("#8a8a8a"))
            p.drawText(rect.adjusted(6, 4, -4, -4), Qt.AlignTop | Qt.AlignLeft, title)
            if self.positions is None:
                continue
            self._draw_view(p, rect, project, side=title != "front")
        if self.positions is None:
            p.setPen(QColor("#8a8a8a"))
            p.drawText(self.rect(), Qt.AlignCenter | Qt.TextWordWrap, self.message)
        p.setPen(QColor("#303030"))
        p.drawLine(QPointF(w / 2, 8), QPointF(w / 2, h - 8))

    def _draw_view(self, p, rect, project, side):
        scale = min(rect.width(), rect.height()) / (2 * _VIEW_HALF)
        cx, cy = rect.center().x(), rect.center().y() + 0.06 * scale

        def pt(v):
            a, b = project(v)
            return QPointF(cx + a * scale, cy - b * scale)

        body = QPen(QColor("#bbbbbb"), max(2.0, scale * 0.012))
        p.setPen(body)
        left, right = self.positions.get("LShoulder"), self.positions.get("RShoulder")
        p.drawLine(pt(HIP), pt(NECK))
        if left is not None and right is not None:
            p.drawLine(pt(left), pt(right))
        p.setBrush(Qt.NoBrush)
        r = HEAD_RADIUS * scale
        p.drawEllipse(pt(HEAD_CENTRE), r, r)
        gaze = finite_point(self.positions.get("Gaze"))
        if gaze is not None:
            p.setPen(QPen(GAZE_COLOUR, max(2.0, scale * 0.012), Qt.SolidLine, Qt.RoundCap))
            p.drawLine(pt(HEAD_CENTRE), pt(gaze))
        # Seen from its right, the left arm is behind: draw it first and dimmer.
        for arm in ("L", "R"):
            colour = QColor(ARM_COLOURS[arm])
            if side and arm == "L":
                colour.setAlpha(120)
            imitated = self.tracked.get(arm, True)
            if not imitated:
                colour.setAlpha(70)
            pen = QPen(colour, max(3.0, scale * 0.02),
                       Qt.SolidLine if imitated else Qt.DashLine, Qt.RoundCap)
            p.setPen(pen)
            pts = [finite_point(self.positions.get(arm + j)) for j in ARM_POINTS]
            pts = [pt(v) for v in pts if v is not None]
            for a, b in zip(pts, pts[1:]):
                p.drawLine(a, b)
            p.setBrush(colour)
            for q in pts:
                p.drawEllipse(q, 3.0, 3.0)
            p.setBrush(Qt.NoBrush)
            opened = self.positions.get(arm + "HandOpen")
            hand = finite_point(self.positions.get(arm + "Hand"))
            if hand is not None and opened is not None and np.isfinite(opened):
                p.setPen(QPen(colour, 1.5))
                radius = 3.0 + 9.0 * float(opened)
                p.drawEllipse(pt(hand), radius, radius)
