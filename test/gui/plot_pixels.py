"""What a JointPlots widget puts on screen, for the tests that look at its pixels: a real
offscreen widget shown at a fixed size, grabbed as RGB, data points mapped to pixels."""
import numpy as np

from peppertrace.core.pepper import ARM_JOINTS


def shown(qtbot, margin, joints=ARM_JOINTS):
    """A 10-s JointPlots of `joints`, 800x600, exposed."""
    from peppertrace.gui.plots import JointPlots
    w = JointPlots(10.0, margin, joints=joints)
    qtbot.addWidget(w)
    w.resize(800, 600)
    w.show()
    qtbot.waitExposed(w)
    return w


def pixels(widget):
    """The widget as drawn, (h, w, 3) RGB."""
    img = widget.grab().toImage().convertToFormat(4)   # QImage.Format_RGB32
    ptr = img.constBits()
    ptr.setsize(img.height() * img.bytesPerLine())
    a = np.frombuffer(ptr, np.uint8).reshape(img.height(), img.bytesPerLine() // 4, 4)
    return a[:, :img.width(), 2::-1].copy()


def on_screen(w, plot, x, y):
    """Widget pixel (col, row) of data point (x, y) in plot `plot`."""
    import pyqtgraph as pg
    vb = w.plots[plot].getViewBox()
    p = w.mapFromScene(vb.mapViewToScene(pg.Point(x, y)))
    return int(p.x()), int(p.y())


def near(img, col, row, colour, r=2):
    """Whether `colour` is drawn within `r` pixels of (col, row)."""
    patch = img[max(0, row - r):row + r + 1, max(0, col - r):col + r + 1].reshape(-1, 3)
    return bool((np.abs(patch.astype(int) - colour).sum(axis=1) < 40).any())
