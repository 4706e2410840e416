"""A pyqtgraph layout drawn as a still picture of its scene with the live curves over it.

Why (bench_gui, 14 plots at 30 redraws/s): a QGraphicsView repaints through its scene, and
the scene visits every item in it at every repaint, whatever the dirty area holds, asking
each for its bounding rectangle (pyqtgraph's axes and widgets answer in Python: some 350
calls a redraw) and painting the view box backgrounds, limit bands and cached axes under the
curves again. That was about half the GUI's drawing time for a few hundred polyline points.
Here the scene is rendered once into a pixmap, again only when the scene itself changes (Qt's
`changed` signal: a highlight, a title, a resize; the curves never tell the scene they
changed), and a redraw copies the plots' part of that picture and draws the polylines over
it, clipped and placed as the scene would (the view box's clip, its data transform). Items the
scene draws over the curves (a legend in the plot) are hidden in the scene and drawn from
their own picture after the curves, so the result is the same pixels.
"""
import numpy as np
import pyqtgraph as pg
from PyQt5.QtCore import QRectF, Qt
from PyQt5.QtGui import QPainter, QPixmap, QTransform
from PyQt5.QtWidgets import QStyleOptionGraphicsItem


class WindowCurve(pg.PlotCurveItem):
    """A one-pixel line through its points, bounded by its plot's fixed view, drawn lean.

    PlotCurveItem's own setData and paint cost more than the drawing at 28 curves x 30
    redraws/s (bench_gui --profile): after every setData it recomputes the bounds from the
    data (nanmin/nanmax, pen padding in pixels, twice per paint), copies and checks the
    arrays, and builds a QPainterPath. The view never moves and clips its children to itself,
    so its rectangle bounds whatever the curve draws; the points go into QPolygonFs (one per
    run of finite samples: a gap stays a gap) drawn as polylines. The legend reads `opts`.
    Its LiveSceneView draws it (`draw`) over the scene's picture; the scene's own paint of it
    draws nothing, so the picture holds everything but the curves.
    """

    def __init__(self, bounds, pen):
        super().__init__(pen=pen)
        self._bounds = QRectF(bounds)
        self._lines = None   # the QPolygonFs of the current data, built at the first draw
        self.empty = True

    def boundingRect(self):
        return self._bounds

    def dataBounds(self, ax, frac=1.0, orthoRange=None):
        r = self._bounds
        return (r.left(), r.right()) if ax == 0 else (r.top(), r.bottom())

    def setData(self, x=(), y=(), finite=None, **opts):
        """Points (x, y); `finite`: whether every y is finite (None: find out). `opts`: only
        PlotCurveItem's constructor passes them (the pen). The view that draws the curve is
        told by its owner (LiveSceneView.redraw_layers), not the scene."""
        if "pen" in opts:
            self.opts["pen"] = pg.mkPen(opts["pen"])
        self.xData = np.asarray(x, dtype=float)
        self.yData = np.asarray(y, dtype=float)
        self._finite = finite
        self._lines = None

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
        """Nothing: the scene's picture is drawn without the curves."""

    def draw(self, p):
        """The polylines, with `p` already in the curve's coordinates and clipped."""
        if self._lines is None:
            self._lines = self._polylines()
        if not self._lines:
            return
        p.setPen(self.opts["pen"])
        for line in self._lines:
            p.drawPolyline(line)


def _paint_tree(p, item, root, to_viewport, to_device):
    """Paints `item` and its children (those visible in `root`, lowest first) as the scene
    would: `to_viewport` is the view's transform, `to_device` maps its pixels onto `p`'s."""
    if item is not root and not item.isVisibleTo(root):
        return
    p.save()
    p.setTransform(item.deviceTransform(to_viewport) * to_device)
    option = QStyleOptionGraphicsItem()
    option.exposedRect = item.boundingRect()
    item.paint(p, option, None)
    p.restore()
    for child in sorted(item.childItems(), key=lambda c: c.zValue()):
        _paint_tree(p, child, root, to_viewport, to_device)


class _Layer:
    """One plot's live part: its view box, its curves (in drawing order), what goes over
    them; where they go on the viewport once the scene's picture is drawn."""

    def __init__(self, view_box, curves, over):
        self.view_box, self.curves, self.over = view_box, tuple(curves), tuple(over)
        self.clip = QRectF()       # the view box on the viewport (it clips its children)
        self.rect = None           # the same, whole pixels: what a redraw repaints
        self.transform = None      # the curves' coordinates -> the viewport's
        self.over_pictures = ()    # (top-left, pixmap) of each `over` item


class LiveSceneView(pg.GraphicsLayoutWidget):
    """A GraphicsLayoutWidget whose `add_layer` curves are drawn over a picture of the rest."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.layers = []
        self._picture = None
        self.pictures_drawn = 0    # renders of the whole scene (bench_gui, tests)
        self.scene().changed.connect(self._scene_changed)

    def add_layer(self, view_box, curves, over=()):
        """`curves` (WindowCurves in `view_box`, bottom first) drawn live; `over`: items the
        scene would draw over them (hidden in the scene, drawn after the curves)."""
        for item in over:
            item.hide()
        self.layers.append(_Layer(view_box, curves, over))

    def _scene_changed(self, _rects):
        self._picture = None

    def redraw_layers(self, indices):
        """Repaint the curves of these layers (after their data changed)."""
        if self._picture is None:
            self.viewport().update()
            return
        for i in indices:
            self.viewport().update(self.layers[i].rect)

    def _draw_picture(self):
        viewport = self.viewport()
        ratio = viewport.devicePixelRatioF()
        picture = QPixmap(viewport.size() * ratio)
        picture.setDevicePixelRatio(ratio)
        p = QPainter(picture)
        p.setRenderHints(self.renderHints())
        self.render(p, QRectF(viewport.rect()), viewport.rect())  # pyqtgraph prepares first
        p.end()
        to_viewport = self.viewportTransform()
        for layer in self.layers:
            vb = layer.view_box
            layer.clip = vb.deviceTransform(to_viewport).mapRect(vb.boundingRect())
            layer.rect = layer.clip.toAlignedRect()
            layer.transform = (layer.curves[0].deviceTransform(to_viewport) if layer.curves
                               else None)
            layer.over_pictures = tuple(self._over_picture(layer, item, ratio)
                                        for item in layer.over)
        self._picture = picture
        self.pictures_drawn += 1

    def _over_picture(self, layer, item, ratio):
        rect = (item.deviceTransform(self.viewportTransform())
                .mapRect(item.boundingRect()).toAlignedRect())
        pix = QPixmap(rect.size() * ratio)
        pix.setDevicePixelRatio(ratio)
        pix.fill(Qt.transparent)
        p = QPainter(pix)
        p.setRenderHints(self.renderHints())
        p.setClipRect(layer.clip.translated(-rect.topLeft()))
        _paint_tree(p, item, item, self.viewportTransform(),
                    QTransform.fromTranslate(-rect.left(), -rect.top()))
        p.end()
        return rect.topLeft(), pix

    def paintEvent(self, ev):
        viewport = self.viewport()
        if (self._picture is None
                or self._picture.size() != viewport.size() * viewport.devicePixelRatioF()):
            self._draw_picture()
        p = QPainter(viewport)
        region = ev.region()
        p.setClipRegion(region)     # one copy of the picture, of the dirty rectangles only
        p.drawPixmap(0, 0, self._picture)
        p.setRenderHints(self.renderHints())
        for layer in self.layers:
            if layer.transform is None or not region.intersects(layer.rect):
                continue
            p.setClipRect(layer.clip)
            p.setTransform(layer.transform)
            for curve in layer.curves:
                curve.draw(p)
            p.resetTransform()
            for at, pix in layer.over_pictures:
                p.drawPixmap(at, pix)
        p.end()
