"""Live joint plots: commanded vs measured angle per joint, limits as shaded bands."""
import os

import numpy as np
import PyQt5.QtCore  # noqa: F401  (pyqtgraph binds to the Qt already imported)

# PyQt6 is installed too (Debian); pyqtgraph would pick it when imported first.
os.environ.setdefault("PYQTGRAPH_QT_LIB", "PyQt5")
import pyqtgraph as pg  # noqa: E402

from peppertrace.core.pepper import ARM_JOINTS, joint_limits
from peppertrace.gui.buffers import at_limit

# One-pixel cosmetic pens: a thicker line is stroked as a polygon, which more than doubles
# the GUI's CPU use at 30 redraws a second (bench_gui).
COMMANDED_PEN = pg.mkPen("#36c5f0", width=1)
MEASURED_PEN = pg.mkPen("#ff9f1c", width=1)
# Opaque colours: translucent fills cost a blend over the whole plot at every redraw.
BAND_BRUSH = pg.mkBrush("#3b1f1f")
NORMAL_BG = pg.mkColor("#181818")
ALERT_BG = pg.mkColor("#4a1414")
_PAD = 0.3  # rad shown beyond each limit, shaded, so a value at a limit is visible


class JointPlots(pg.GraphicsLayoutWidget):
    """Small plots in two columns: by default the ten arm joints, left arm in the left column
    and right arm in the right; `joints` (e.g. the head's and the hands') for another set."""

    def __init__(self, window_s, margin, parent=None, joints=ARM_JOINTS):
        super().__init__(parent)
        pg.setConfigOptions(antialias=False)
        self.joints = tuple(joints)
        self.window_s = float(window_s)
        self.margin = float(margin)
        self.lows = np.array([joint_limits(j)[0] for j in self.joints])
        self.highs = np.array([joint_limits(j)[1] for j in self.joints])
        self.redraws = 0
        self.highlighted = np.zeros(len(self.joints), dtype=bool)
        self.setBackground("#101010")
        self.plots, self.commanded_curves, self.measured_curves = [], [], []
        half = (len(self.joints) + 1) // 2
        for i, joint in enumerate(self.joints):
            row, col = i % half, i // half
            plot = self.addPlot(row=row, col=col)
            self._style(plot, joint, last_row=row == half - 1)
            lo, hi = self.lows[i], self.highs[i]
            for band in ((hi, hi + _PAD), (lo - _PAD, lo)):
                region = pg.LinearRegionItem(values=band, orientation="horizontal",
                                             movable=False, brush=BAND_BRUSH,
                                             pen=pg.mkPen("#aa3030"))
                region.setZValue(-10)
                plot.addItem(region)
            plot.setYRange(lo - _PAD, hi + _PAD, padding=0)
            plot.setXRange(-self.window_s, 0, padding=0)
            cmd = plot.plot(pen=COMMANDED_PEN, connect="finite")
            meas = plot.plot(pen=MEASURED_PEN, connect="finite")
            for curve in (cmd, meas):
                # pyqtgraph 0.13.1 draws thick lines as segments and fails on an all-NaN
                # curve (drawLines() with no arguments): draw paths instead.
                curve.curve.setSegmentedLineMode("off")
            if i == 0:
                legend = plot.addLegend(offset=(4, 2), labelTextSize="7pt",
                                        brush=pg.mkBrush(16, 16, 16, 200))
                legend.addItem(cmd, "commanded")
                legend.addItem(meas, "measured")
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

    def update_data(self, now, commanded, measured):
        """Redraw from snapshots `(times, values)` of the two buffers."""
        ct, cv = commanded
        mt, mv = measured
        cx, mx = ct - now, mt - now
        for i in range(len(self.joints)):
            self.commanded_curves[i].setData(cx, cv[:, i], connect="finite")
            self.measured_curves[i].setData(mx, mv[:, i], connect="finite")
        latest = np.full(len(self.joints), np.nan)
        if len(cv):
            latest = cv[-1]
        hit = at_limit(latest, self.lows, self.highs, self.margin)
        if len(mv):
            hit |= at_limit(mv[-1], self.lows, self.highs, self.margin)
        for i in np.flatnonzero(hit != self.highlighted):
            self._highlight(i, bool(hit[i]))
        self.highlighted = hit
        self.redraws += 1

    def _highlight(self, i, on):
        plot = self.plots[i]
        plot.getViewBox().setBackgroundColor(ALERT_BG if on else NORMAL_BG)
        if on:
            plot.setTitle(f"{self.joints[i]}  AT LIMIT", size="8pt", color="#ff6060", bold=True)
        else:
            plot.setTitle(self.joints[i], size="8pt", color="#d0d0d0")
        plot.setToolTip(f"{self.joints[i]} is at its limit "
                        f"[{self.lows[i]:.2f}, {self.highs[i]:.2f}] rad" if on else "")

