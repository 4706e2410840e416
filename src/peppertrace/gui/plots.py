"""Live joint plots: commanded vs measured angle per joint, limits as shaded bands.

One small plot per joint, in columns (left arm, right arm by default). Which joints, and in
which columns, is the constructor's `joints` / `columns`: a joint PepperTrace can command
(core.pepper.joint_limits knows its limits) gets a plot by being named there, e.g. the head
and hands: ``JointPlots(10, 0.05, joints=IMITATED_JOINTS, columns=(LEFT_ARM_JOINTS +
("HeadYaw", "LHand"), RIGHT_ARM_JOINTS + ("HeadPitch", "RHand")))``. `update_data` takes
the buffers' snapshots, whose columns are in `joints` order.

Drawing at 30 redraws/s on a shared 2-core machine (bench_gui, target 25% of a core):
- curves are WindowCurves (PlotCurveItems with fixed bounds, drawn as polylines: pyqtgraph's
  bookkeeping cost more than the drawing), fed at most one point per two pixels of the
  plot's width (a 10 s window at 50 Hz is 500 samples for some 400 pixels), the newest
  sample always kept;
- the finite check is done once per snapshot, so a curve without gaps is drawn as one
  polyline unchecked; a curve with nothing to show in the window is cleared once and then
  left alone, so joints nobody sends cost nothing;
- the x axis is fixed (seconds before now), so axes are never re-laid out, and they, the
  titles and the legend repaint from pixmaps (DeviceCoordinateCache); the limit bands are
  plain rectangles, one-pixel cosmetic pens, opaque colours;
- the view is opaque (the scene paints all of it), and Qt neither saves the painter around
  each item nor pads dirty rectangles for antialiasing (off): the same pixels, less work.
"""
import os

import numpy as np
import PyQt5.QtCore  # noqa: F401  (pyqtgraph binds to the Qt already imported)
from PyQt5.QtCore import QRectF, Qt
from PyQt5.QtWidgets import QGraphicsItem, QGraphicsRectItem, QGraphicsView

# PyQt6 is installed too (Debian); pyqtgraph would pick it when imported first.
os.environ.setdefault("PYQTGRAPH_QT_LIB", "PyQt5")
import pyqtgraph as pg  # noqa: E402

from peppertrace.core.pepper import ARM_JOINTS, joint_limits  # noqa: E402
from peppertrace.gui.buffers import at_limit  # noqa: E402

# One-pixel cosmetic pens: a thicker line is stroked as a polygon, which more than doubles
# the GUI's CPU use at 30 redraws a second (bench_gui).
COMMANDED_PEN = pg.mkPen("#36c5f0", width=1)
MEASURED_PEN = pg.mkPen("#ff9f1c", width=1)
# Opaque colours: translucent fills cost a blend over the whole plot at every redraw.
BAND_BRUSH = pg.mkBrush("#3b1f1f")
BAND_PEN = pg.mkPen("#aa3030", width=1)
NORMAL_BG = pg.mkColor("#181818")
ALERT_BG = pg.mkColor("#4a1414")
_PAD = 0.3  # rad shown beyond each limit, shaded, so a value at a limit is visible
# Points per pixel of a plot's width: a one-pixel line through one point every second pixel
# looks the same as through every sample, at a fraction of the path building and stroking.
POINTS_PER_PIXEL = 0.5
MIN_POINTS = 50  # however narrow a plot, it gets this many points


class WindowCurve(pg.PlotCurveItem):
    """A one-pixel line through its points, bounded by its plot's fixed view, drawn lean.

    PlotCurveItem's own setData and paint cost more than the drawing at 28 curves x 30
    redraws/s (bench_gui --profile): after every setData it recomputes the bounds from the
    data (nanmin/nanmax, pen padding in pixels, twice per paint), copies and checks the
    arrays, and builds a QPainterPath. The view never moves and clips its children to itself,
    so its rectangle bounds whatever the curve draws; the points go into QPolygonFs (one per
    run of finite samples: a gap stays a gap) drawn as polylines. The legend reads `opts`.
    """

    def __init__(self, bounds, pen):
        super().__init__(pen=pen)
        self._bounds = QRectF(bounds)
        self._lines = None   # the QPolygonFs of the current data, built at the first paint
        self.empty = True

    def boundingRect(self):
        return self._bounds

    def dataBounds(self, ax, frac=1.0, orthoRange=None):
        r = self._bounds
        return (r.left(), r.right()) if ax == 0 else (r.top(), r.bottom())

    def setData(self, x=(), y=(), finite=None, **opts):
        """Points (x, y); `finite`: whether every y is finite (None: find out). `opts`: only
        PlotCurveItem's constructor passes them (the pen)."""
        if "pen" in opts:
            self.opts["pen"] = pg.mkPen(opts["pen"])
        self.xData = np.asarray(x, dtype=float)
        self.yData = np.asarray(y, dtype=float)
        self._finite = finite
        self._lines = None
        self.update()

    def getData(self):
        if self.xData is None:
            return np.zeros(0), np.zeros(0)
        return self.xData, self.yData

    def _polylines(self):
        x, y = self.xData, self.yData
        if x is None or len(x) < 2:
            return []
        if self._finite or (self._finite is None and np.isfinite(y).all()):
            return [pg.functions.arrayToQPolygonF(x, y)]
        ok = np.isfinite(y)
        edges = np.flatnonzero(np.diff(np.r_[False, ok, False].astype(np.int8)))
        return [pg.functions.arrayToQPolygonF(x[a:b], y[a:b])
                for a, b in zip(edges[::2], edges[1::2]) if b - a >= 2]

    def paint(self, p, *args):
        if self._lines is None:
            self._lines = self._polylines()
        if not self._lines:
            return
        p.setPen(self.opts["pen"])
        for line in self._lines:
            p.drawPolyline(line)


def default_columns(joints):
    """The first half of `joints` in the first column, the rest in the second (ARM_JOINTS:
    the left arm, then the right)."""
    half = (len(joints) + 1) // 2
    return tuple(joints[:half]), tuple(joints[half:])


def thin(n, most):
    """Indices of at most `most` of `n` samples, evenly spaced, the newest (n - 1) kept."""
    if n <= most:
        return slice(None)
    step = -(-n // most)
    return slice((n - 1) % step, None, step)


class JointPlots(pg.GraphicsLayoutWidget):
    """One plot per joint of `joints` (the order of the data's columns), laid out in
    `columns` (sequences of joint names; default: default_columns)."""

    def __init__(self, window_s, margin, parent=None, joints=ARM_JOINTS, columns=None):
        super().__init__(parent)
        pg.setConfigOptions(antialias=False)
        self.joints = tuple(joints)
        self.window_s = float(window_s)
        self.margin = float(margin)
        limits = [joint_limits(j) for j in self.joints]
        self.lows = np.array([lo for lo, _ in limits], dtype=float)
        self.highs = np.array([hi for _, hi in limits], dtype=float)
        self.redraws = 0
        self.curves_drawn = 0  # setData calls, for bench_gui
        self.highlighted = np.zeros(len(self.joints), dtype=bool)
        self.setBackground("#101010")
        # The scene paints every pixel of the view (its background brush): Qt need not fill
        # the viewport first (the window's style sheet would), nor save and restore the
        # painter around each item, nor pad each dirty rectangle for antialiasing (off).
        self.viewport().setAttribute(Qt.WA_OpaquePaintEvent)
        for flag in (QGraphicsView.DontSavePainterState, QGraphicsView.DontAdjustForAntialiasing):
            self.setOptimizationFlag(flag, True)
        columns = [tuple(c) for c in (columns or default_columns(self.joints))]
        placed = [j for c in columns for j in c]
        if sorted(placed) != sorted(self.joints):
            raise ValueError(f"the plot columns {columns} must name each of {self.joints} once")
        where = {j: (row, col) for col, c in enumerate(columns) for row, j in enumerate(c)}
        rows = max(len(c) for c in columns)
        self.plots, self.commanded_curves, self.measured_curves = [], [], []
        for i, joint in enumerate(self.joints):
            row, col = where[joint]
            last_row = row == len(columns[col]) - 1 or row == rows - 1
            plot = self.addPlot(row=row, col=col)
            self._style(plot, joint, last_row)
            lo, hi = self.lows[i], self.highs[i]
            for y0, y1 in ((hi, hi + _PAD), (lo - _PAD, lo)):
                band = QGraphicsRectItem(QRectF(-self.window_s - 1.0, y0, self.window_s + 2.0,
                                                y1 - y0))
                band.setBrush(BAND_BRUSH)
                band.setPen(BAND_PEN)
                band.setZValue(-10)
                plot.addItem(band, ignoreBounds=True)
            plot.setYRange(lo - _PAD, hi + _PAD, padding=0)
            plot.setXRange(-self.window_s, 0, padding=0)
            plot.getViewBox().disableAutoRange()
            # Exactly the view (it clips its children to itself): anything wider would add the
            # axes and the neighbouring plots to the area repainted at every redraw.
            bounds = QRectF(-self.window_s, lo - _PAD, self.window_s, hi - lo + 2 * _PAD)
            cmd = WindowCurve(bounds, pen=COMMANDED_PEN)
            meas = WindowCurve(bounds, pen=MEASURED_PEN)
            for curve in (cmd, meas):
                plot.addItem(curve)
            if i == 0:
                legend = plot.addLegend(offset=(4, 2), labelTextSize="7pt",
                                        brush=pg.mkBrush(16, 16, 16, 200))
                legend.addItem(cmd, "commanded")
                legend.addItem(meas, "measured")
            self._cache_static(plot)
            self.plots.append(plot)
            self.commanded_curves.append(cmd)
            self.measured_curves.append(meas)

    def _style(self, plot, joint, last_row):
        plot.setTitle(joint, size="8pt", color="#d0d0d0")
        plot.setMenuEnabled(False)
        plot.setMouseEnabled(x=False, y=False)
        plot.hideButtons()
        plot.getViewBox().setBackgroundColor(NORMAL_BG)
        for name in ("left", "bottom"):
            plot.getAxis(name).setStyle(tickFont=pg.QtGui.QFont("Sans", 7))
        plot.getAxis("left").setWidth(34)
        if last_row:
            plot.setLabel("bottom", "s", **{"font-size": "7pt"})
        else:
            plot.getAxis("bottom").setStyle(showValues=False)
            plot.getAxis("bottom").setHeight(6)

    @staticmethod
    def _cache_static(plot):
        """Axes and titles repaint from a pixmap: their text would be laid out and drawn again
        at every redraw of a curve under them (Qt repaints whatever the dirty area holds)."""
        items = [plot.getAxis(name) for name in ("left", "bottom")] + [plot.titleLabel]
        if plot.legend is not None:
            items.append(plot.legend)
        for item in items:
            item.setCacheMode(QGraphicsItem.DeviceCoordinateCache)

    def max_points(self):
        """How many points a curve gets (POINTS_PER_PIXEL of the plots' width)."""
        width = self.plots[0].getViewBox().width() if self.plots else 0
        return max(MIN_POINTS, int(POINTS_PER_PIXEL * width))

    def update_data(self, now, commanded, measured):
        """Redraw from snapshots `(times, values)` of the two buffers (columns: `joints`)."""
        most = self.max_points()
        for (t, v), curves in ((commanded, self.commanded_curves),
                               (measured, self.measured_curves)):
            self._draw(curves, t, v, now, most)
        latest = commanded[1][-1] if len(commanded[1]) else np.full(len(self.joints), np.nan)
        hit = at_limit(latest, self.lows, self.highs, self.margin)
        if len(measured[1]):
            hit |= at_limit(measured[1][-1], self.lows, self.highs, self.margin)
        for i in np.flatnonzero(hit != self.highlighted):
            self._highlight(i, bool(hit[i]))
        self.highlighted = hit
        self.redraws += 1

    def _draw(self, curves, t, v, now, most):
        keep = thin(len(t), most)
        x = t[keep] - now
        v = v[keep]
        finite = np.isfinite(v)
        full = finite.all(axis=0)
        some = finite.any(axis=0)
        for i, curve in enumerate(curves):
            if not some[i]:
                if not curve.empty:   # nothing in the window: clear once, then leave it
                    curve.setData([], [])
                    curve.empty = True
                    self.curves_drawn += 1
                continue
            curve.setData(x, v[:, i], finite=bool(full[i]))
            curve.empty = False
            self.curves_drawn += 1

    def _highlight(self, i, on):
        plot, joint = self.plots[i], self.joints[i]
        plot.getViewBox().setBackgroundColor(ALERT_BG if on else NORMAL_BG)
        if on:
            plot.setTitle(f"{joint}  AT LIMIT", size="8pt", color="#ff6060", bold=True)
        else:
            plot.setTitle(joint, size="8pt", color="#d0d0d0")
        plot.setToolTip(f"{joint} is at its limit "
                        f"[{self.lows[i]:.2f}, {self.highs[i]:.2f}] rad" if on else "")
