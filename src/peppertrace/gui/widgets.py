"""Small widgets: status light, coloured log box, camera feed view."""
import html

import cv2
import numpy as np
from PyQt5.QtCore import QRect, QRectF, QSize, Qt
from PyQt5.QtGui import QColor, QImage, QPainter, QRegion, QTextCursor
from PyQt5.QtWidgets import QHBoxLayout, QLabel, QPlainTextEdit, QSizePolicy, QWidget

from peppertrace.gui import model

BACKGROUND = QColor("#101010")  # the feed view's, beside the frame
LIGHT_COLOURS = {model.OK: "#2ecc40", model.BUSY: "#ffb000", model.OFF: "#5a5a5a",
                 model.ERROR: "#ff3b30", model.UNKNOWN: "#2a2a2a"}


class Lamp(QWidget):
    def __init__(self, parent=None):
        super().__init__(parent)
        self.colour = model.UNKNOWN
        self.setFixedSize(16, 16)

    def paintEvent(self, event):
        p = QPainter(self)
        p.setRenderHint(QPainter.Antialiasing)
        p.setPen(QColor("#101010"))
        p.setBrush(QColor(LIGHT_COLOURS[self.colour]))
        p.drawEllipse(QRectF(1, 1, 14, 14))


class StatusLight(QWidget):
    """A coloured lamp and its label; the colour names a model.OK/BUSY/OFF/ERROR/UNKNOWN."""

    def __init__(self, label, parent=None):
        super().__init__(parent)
        self.lamp = Lamp(self)
        self.label = QLabel(label, self)
        lay = QHBoxLayout(self)
        lay.setContentsMargins(2, 0, 6, 0)
        lay.setSpacing(5)
        lay.addWidget(self.lamp)
        lay.addWidget(self.label)
        self.set_colour(model.UNKNOWN)

    @property
    def colour(self):
        return self.lamp.colour

    def set_colour(self, colour, tooltip=None):
        self.lamp.colour = colour
        self.setToolTip(tooltip or f"{self.label.text()}: {colour}")
        self.lamp.update()


class LogView(QPlainTextEdit):
    """Read-only log box: lines coloured by level, bounded, sticks to the bottom."""

    def __init__(self, max_lines, parent=None):
        super().__init__(parent)
        self.setReadOnly(True)
        self.setMaximumBlockCount(max_lines)
        self.setLineWrapMode(QPlainTextEdit.WidgetWidth)
        self.setStyleSheet("QPlainTextEdit { background: #161616; "
                           "font-family: monospace; font-size: 9pt; }")

    def append_line(self, line):
        bar = self.verticalScrollBar()
        at_bottom = bar.value() >= bar.maximum() - 2
        level = model.log_level(line)
        colour = model.LOG_COLOURS.get(level, model.LOG_COLOURS["INFO"])
        weight = "bold" if level == "ERROR" else "normal"
        self.appendHtml(f'<span style="color:{colour}; font-weight:{weight}">'
                        f"{html.escape(line)}</span>")
        if at_bottom:
            self.moveCursor(QTextCursor.End)
            bar.setValue(bar.maximum())

    def lines(self):
        return self.toPlainText().splitlines()

    def line_colour(self, index):
        """The text colour of line `index` (tests and screenshots check it)."""
        block = self.document().findBlockByNumber(index)
        it = block.begin()
        return it.fragment().charFormat().foreground().color().name()


def scale_to_fit(bgr, width, height):
    """`bgr` (h, w, 3) scaled into width x height, aspect ratio kept, as a QImage.

    Qt's smooth QImage.scaled converts the BGR frame to 32 bits first and then filters it:
    2-3 ms a frame, some 4% of a core at 15 fps (bench_gui --profile). OpenCV's box average
    over k x k pixels (its fast integer-factor path: no aliasing), then its bilinear resize
    (a 2x2 average at most, so no more than halving is left to it), costs a fraction of that.
    The result is 32-bit (QImage.Format_RGB32, bytes B, G, R, 255): Qt draws that format with
    a plain copy, where a 24-bit image is converted again at every paint.
    """
    h, w = bgr.shape[:2]
    scale = min(width / w, height / h)
    tw, th = max(1, int(round(w * scale))), max(1, int(round(h * scale)))
    step = max(1, int(np.ceil(w / tw / 2.0)))
    if step > 1:
        bgr = cv2.resize(bgr, (w // step, h // step), interpolation=cv2.INTER_AREA)
    small = cv2.cvtColor(cv2.resize(bgr, (tw, th), interpolation=cv2.INTER_LINEAR),
                         cv2.COLOR_BGR2BGRA)
    image = QImage(small.data, tw, th, small.strides[0], QImage.Format_RGB32)
    image.pixels = small  # the QImage reads these: keep them as long as it lives
    return image


class FeedView(QWidget):
    """Shows the newest skeletal-model frame scaled into the widget, aspect ratio kept."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.image = None
        self._pixels = self._scaled = self._scaled_for = None
        self.frames_shown = 0
        # It paints every pixel of itself: Qt need not paint the styled parents under it first.
        self.setAttribute(Qt.WA_OpaquePaintEvent)
        # OpenCV's worker threads spin (sched_yield) after each of these small resizes for
        # longer than the resize takes (bench_gui: ~1.5% of a core at 15 fps); the window's
        # process uses OpenCV for nothing else.
        cv2.setNumThreads(1)
        self.setMinimumSize(160, 120)
        self.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Expanding)

    def sizeHint(self):
        return QSize(480, 360)

    def set_frame(self, bgr):
        h, w, _ = bgr.shape
        # The QImage reads the frame's own pixels (no copy; _pixels keeps them alive); Qt
        # scales it once to the widget's size here, so a repaint only copies the result.
        self._pixels = np.ascontiguousarray(bgr)
        self.image = QImage(self._pixels.data, w, h, self._pixels.strides[0],
                            QImage.Format_BGR888)
        self._scaled = None
        self.frames_shown += 1
        self.update()

    def _scaled_image(self):
        if self._scaled is None or self._scaled_for != self.size():
            self._scaled = scale_to_fit(self._pixels, self.width(), self.height())
            self._scaled_for = self.size()
        return self._scaled

    def paintEvent(self, event):
        p = QPainter(self)
        if self.image is None:
            p.fillRect(self.rect(), BACKGROUND)
            p.setPen(QColor("#8a8a8a"))
            p.drawText(self.rect(), Qt.AlignCenter | Qt.TextWordWrap,
                       "No skeletal model feed yet\n(shown while demonstrating "
                       "with a person in view)")
            return
        img = self._scaled_image()
        at = QRect((self.width() - img.width()) // 2, (self.height() - img.height()) // 2,
                   img.width(), img.height())
        # Only the bars beside the frame are filled: the frame covers the rest.
        for bar in (QRegion(self.rect()) - QRegion(at)).rects():
            p.fillRect(bar, BACKGROUND)
        p.drawImage(at.topLeft(), img)
