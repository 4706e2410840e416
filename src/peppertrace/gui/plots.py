"""Live joint plots: commanded vs measured angle per joint, limits as shaded bands.

One small plot per joint, in columns (left arm, right arm by default). Which joints, and in
which columns, is the constructor's `joints` / `columns`: a joint PepperTrace can command
(core.pepper.joint_limits knows its limits) gets a plot by being named there, e.g. the head
and hands: ``JointPlots(10, 0.05, joints=IMITATED_JOINTS, columns=(LEFT_ARM_JOINTS +
("HeadYaw", "LHand"), RIGHT_ARM_JOINTS + ("HeadPitch", "RHand")))``. `update_data` takes
the buffers' snapshots, whose columns are in `joints` order.

HeadPitch's range narrows as the head turns (core.head_limits): where both head joints are
plotted, HeadPitch's plot also draws the range in force at the commanded HeadYaw over time
(two thin lines inside the plain limit bands), and its "at limit" highlight judges each
sample's pitch against its own yaw's range (gui.buffers.limits_in_force).

Drawing at 30 redraws/s on a shared 2-core machine (bench_gui, target 25% of a core):
- the widget is a LiveSceneView (gui.plot_canvas): a redraw copies a still picture of the
  scene (axes, titles, bands, backgrounds) and draws the curves over it, instead of the
  scene visiting all its items; the picture is drawn again only when the scene changes;
- curves are WindowCurves (PlotCurveItems with fixed bounds, drawn as polylines: pyqtgraph's
  bookkeeping cost more than the drawing), fed at most one point per two pixels of the
  plot's width (a 10 s window at 50 Hz is 500 samples for some 400 pixels), the newest
  sample always kept;
- the finite check is done once per snapshot, so a curve without gaps is drawn as one
  polyline unchecked; a curve with nothing to show in the window is cleared once and then
  left alone, so joints nobody sends cost nothing;
- the x axis is fixed (seconds before now), so axes are never re-laid out, and they and
  the titles repaint from pixmaps (DeviceCoordinateCache) when the scene is painted; the
  limit bands are plain rectangles, one-pixel cosmetic pens, opaque colours;
- the view is opaque (the scene paints all of it), and Qt neither saves the painter around
  each item nor pads dirty rectangles for antialiasing (off): the same pixels, less work.
"""
import numpy as np
import PyQt5.QtCore  # noqa: F401  (pyqtgraph binds to the Qt already imported)
import pyqtgraph as pg
from PyQt5.QtCore import QRectF, Qt
from PyQt5.QtWidgets import QGraphicsItem, QGraphicsRectItem, QGraphicsView

from peppertrace.core.pepper import ARM_JOINTS, joint_limits
from peppertrace.core.head_limits import pitch_ranges
from peppertrace.gui.buffers import at_limit, limits_in_force
from peppertrace.gui.plot_canvas import LiveSceneView, WindowCurve

# One-pixel cosmetic pens: a thicker line is stroked as a polygon, which more than doubles
# the GUI's CPU use at 30 redraws a second (bench_gui).
COMMANDED_PEN = pg.mkPen("#36c5f0", width=1)
MEASURED_PEN = pg.mkPen("#ff9f1c", width=1)
# Opaque colours: translucent fills cost a blend over the whole plot at every redraw.
BAND_BRUSH = pg.mkBrush("#3b1f1f")
BAND_PEN = pg.mkPen("#aa3030", width=1)
# HeadPitch's range at the commanded HeadYaw: brighter than the plain bands' edges.
BOUND_PEN = pg.mkPen("#ff6a6a", width=1)
BOUND_TIP = "red lines: HeadPitch's range at the commanded HeadYaw (it narrows as the head turns)"
NORMAL_BG = pg.mkColor("#181818")
ALERT_BG = pg.mkColor("#4a1414")
_PAD = 0.3  # rad shown beyond each limit, shaded, so a value at a limit is visible
# Points per pixel of a plot's width: a one-pixel line through one point every second pixel
# looks the same as through every sample, at a fraction of the path building and stroking.
POINTS_PER_PIXEL = 0.5
MIN_POINTS = 50  # however narrow a plot, it gets this many points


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


class JointPlots(LiveSceneView):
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
        # (low, high) curves of HeadPitch's range at the commanded HeadYaw; () without both.
        self.pitch_bound_curves = ()
        self._head = ((self.joints.index("HeadPitch"), self.joints.index("HeadYaw"))
                      if {"HeadPitch", "HeadYaw"} <= set(self.joints) else None)
        self.in_force = (self.lows.copy(), self.highs.copy())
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
            if self._head and i == self._head[0]:
                self.pitch_bound_curves = (WindowCurve(bounds, pen=BOUND_PEN),
                                           WindowCurve(bounds, pen=BOUND_PEN))
                for curve in self.pitch_bound_curves:
                    curve.setZValue(-5)   # over the bands, under the angles
                    plot.addItem(curve)
                plot.setToolTip(BOUND_TIP)
            if i == 0:
                legend = plot.addLegend(offset=(4, 2), labelTextSize="7pt",
                                        brush=pg.mkBrush(16, 16, 16, 200))
                legend.addItem(cmd, "commanded")
                legend.addItem(meas, "measured")
            self._cache_static(plot)
            bounds_here = self.pitch_bound_curves if self._head and i == self._head[0] else ()
            self.add_layer(plot.getViewBox(), bounds_here + (cmd, meas),
                           over=(plot.legend,) if plot.legend is not None else ())
            self.plots.append(plot)
            self.commanded_curves.append(cmd)
            self.measured_curves.append(meas)

    def _style(self, plot, joint, last_row):
        self._title(plot, joint)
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
    def _title(plot, text, color="#d0d0d0", bold=False):
        """The title, whose length leaves the layout alone: pyqtgraph makes a title's text width
        its plot's minimum and preferred width, so AT LIMIT would widen its column and move
        every plot (and draw the plots' picture again, gui.plot_canvas, for each step of the
        re-layout). The label keeps the widths of its first (plain) title."""
        label = plot.titleLabel
        plot.setTitle(text, size="8pt", color=color, bold=bold)
        if not hasattr(label, "plain_width"):
            label.plain_width = label.minimumWidth()
        label.setMinimumWidth(label.plain_width)
        label.setPreferredWidth(label.plain_width)

    @staticmethod
    def _cache_static(plot):
        """Axes and titles repaint from a pixmap: their text would be laid out and drawn again
        at every redraw of a curve under them (Qt repaints whatever the dirty area holds)."""
        items = [plot.getAxis(name) for name in ("left", "bottom")] + [plot.titleLabel]
        for item in items:
            item.setCacheMode(QGraphicsItem.DeviceCoordinateCache)

    def max_points(self):
        """How many points a curve gets (POINTS_PER_PIXEL of the plots' width)."""
        width = self.plots[0].getViewBox().width() if self.plots else 0
        return max(MIN_POINTS, int(POINTS_PER_PIXEL * width))

    def update_data(self, now, commanded, measured):
        """Redraw from snapshots `(times, values)` of the two buffers (columns: `joints`)."""
        most = self.max_points()
        self._changed = set()
        x, v = self._draw(self.commanded_curves, *commanded, now, most)
        self._draw(self.measured_curves, *measured, now, most)
        if self.pitch_bound_curves:
            self._draw_pitch_bounds(x, v[:, self._head[1]])
        self.redraw_layers(sorted(self._changed))
        hit, lows, highs = self._at_limit(commanded[1])
        hit_m, lows_m, highs_m = self._at_limit(measured[1])
        # The tooltip names the range that was hit (the commanded one when both were).
        from_m = hit_m & ~hit
        self.in_force = (np.where(from_m, lows_m, lows), np.where(from_m, highs_m, highs))
        hit = hit | hit_m
        for i in np.flatnonzero(hit != self.highlighted):
            self._highlight(i, bool(hit[i]))
        self.highlighted = hit
        self.redraws += 1

    def _at_limit(self, v):
        """(hit, lows, highs) of the newest sample of `v` against the limits in force."""
        if not len(v):
            return np.zeros(len(self.joints), dtype=bool), self.lows, self.highs
        if self._head is None:   # no yaw-dependent range: the plain limits, as they are
            return at_limit(v[-1], self.lows, self.highs, self.margin), self.lows, self.highs
        lows, highs = limits_in_force(v[-1], self.joints, self.lows, self.highs)
        return at_limit(v[-1], lows, highs, self.margin), lows, highs

    def _draw_pitch_bounds(self, x, yaw):
        """HeadPitch's range at each (thinned) commanded HeadYaw; where the yaw is not known,
        a gap. A run of equal bounds (a still head, or one turned past the table's last row)
        keeps only its ends: a flat line of two points."""
        curves = self.pitch_bound_curves
        known = np.isfinite(yaw)
        if not known.any():
            if not curves[0].empty:
                for curve in curves:
                    curve.setData([], [])
                    curve.empty = True
                self.curves_drawn += 2
                self._changed.add(self._head[0])
            return
        bounds = pitch_ranges(yaw, unknown=(np.nan, np.nan))
        for curve, b in zip(curves, bounds):
            same = np.diff(b) == 0
            keep = np.r_[True, ~(same[1:] & same[:-1]), True] if len(b) > 1 else slice(None)
            curve.setData(x[keep], b[keep], finite=bool(known.all()))
            curve.empty = False
        self.curves_drawn += 2
        self._changed.add(self._head[0])

    def _draw(self, curves, t, v, now, most):
        """Draws the thinned samples; returns them `(x, v)` (x: seconds before `now`)."""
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
                    self._changed.add(i)
                continue
            curve.setData(x, v[:, i], finite=bool(full[i]))
            curve.empty = False
            self.curves_drawn += 1
            self._changed.add(i)
        return x, v

    def _highlight(self, i, on):
        plot, joint = self.plots[i], self.joints[i]
        plot.getViewBox().setBackgroundColor(ALERT_BG if on else NORMAL_BG)
        if on:
            self._title(plot, f"{joint}  AT LIMIT", color="#ff6060", bold=True)
        else:
            self._title(plot, joint)
        lo, hi = self.in_force[0][i], self.in_force[1][i]
        narrowed = " (its range at this HeadYaw)" if (lo, hi) != (self.lows[i], self.highs[i]) \
            else ""
        base = BOUND_TIP if self.pitch_bound_curves and i == self._head[0] else ""
        plot.setToolTip(f"{joint} is at its limit [{lo:.2f}, {hi:.2f}] rad{narrowed}" if on
                        else base)
