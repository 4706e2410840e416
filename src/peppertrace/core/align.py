"""Depth aligned to colour from the two cameras' intrinsics and extrinsics (what rs.align does).

A RealSense recording keeps depth in the depth camera's own image (its size, its intrinsics);
the skeletal model indexes depth with colour pixels. Each valid depth pixel is lifted to 3D,
moved into the colour camera's frame, and projected; like librealsense's align, the pixel's
two opposite corners are projected and the colour pixels between them all take its raw
depth value, the nearest surface winning where several land on one pixel. Lens distortion is
not modelled (RealSense depth streams record zero coefficients).
"""
import numpy as np

from .depth import Intrinsics

MAX_FOOTPRINT = 8   # colour pixels per depth pixel side; more means a point near the lens


def is_aligned(depth_shape, depth_intr, color_shape, color_intr, rotation, translation,
               tol=1e-6):
    """True when depth already is in the colour image (same size, intrinsics, one centre)."""
    return (tuple(depth_shape[:2]) == tuple(color_shape[:2])
            and np.allclose(tuple(depth_intr), tuple(color_intr), atol=1e-3)
            and np.allclose(rotation, np.eye(3), atol=tol)
            and np.allclose(translation, 0.0, atol=tol))


def align_depth_to_color(depth, depth_intr: Intrinsics, color_intr: Intrinsics, color_shape,
                         rotation, translation, depth_scale):
    """``depth`` (raw units, H x W) in the colour image of ``color_shape`` (h, w).

    ``rotation`` (3x3) and ``translation`` (metres) take depth-camera points to the colour
    camera's frame: p_color = R p_depth + t. Returns an array of depth's dtype, 0 = no data.
    """
    h, w = int(color_shape[0]), int(color_shape[1])
    v, u = np.nonzero(depth > 0)
    raw = depth[v, u]
    # float32 like librealsense's align, and no temporaries beyond what the formula needs.
    z = raw.astype(np.float32) * np.float32(depth_scale)
    r = np.asarray(rotation, np.float32).reshape(3, 3)
    t = np.asarray(translation, np.float32).reshape(3)
    corners = []
    for off in (-0.5, 0.5):
        xn = ((np.arange(depth.shape[1], dtype=np.float32) + off - depth_intr.cx)
              / depth_intr.fx)[u]
        yn = ((np.arange(depth.shape[0], dtype=np.float32) + off - depth_intr.cy)
              / depth_intr.fy)[v]
        # p = R (xn z, yn z, z) + t = z (R (xn, yn, 1)) + t
        pz = (r[2, 0] * xn + r[2, 1] * yn + r[2, 2]) * z + t[2]
        with np.errstate(divide="ignore", invalid="ignore"):
            fz = 1.0 / pz
            px = ((r[0, 0] * xn + r[0, 1] * yn + r[0, 2]) * z + t[0]) * fz
            py = ((r[1, 0] * xn + r[1, 1] * yn + r[1, 2]) * z + t[1]) * fz
        corners.append((np.floor(color_intr.fx * px + (color_intr.cx + 0.5)),
                        np.floor(color_intr.fy * py + (color_intr.cy + 0.5)), pz))
    (x0, y0, z0), (x1, y1, z1) = corners
    x0, x1 = np.minimum(x0, x1), np.maximum(x0, x1)
    y0, y1 = np.minimum(y0, y1), np.maximum(y0, y1)
    keep = ((z0 > 0) & (z1 > 0) & np.isfinite(x0) & np.isfinite(x1) & np.isfinite(y0)
            & np.isfinite(y1) & (x1 >= 0) & (y1 >= 0) & (x0 < w) & (y0 < h)
            & (x1 - x0 < MAX_FOOTPRINT) & (y1 - y0 < MAX_FOOTPRINT))
    x0, x1, y0, y1, raw = x0[keep], x1[keep], y0[keep], y1[keep], raw[keep]
    x0, y0 = np.maximum(x0, 0).astype(np.int64), np.maximum(y0, 0).astype(np.int64)
    x1, y1 = np.minimum(x1, w - 1).astype(np.int64), np.minimum(y1, h - 1).astype(np.int64)
    # ufunc.at is fast only when the values already have the output's dtype.
    kind = np.uint32 if depth.dtype.kind in "ui" else np.float64
    fill = np.iinfo(np.uint32).max if kind is np.uint32 else np.inf
    out = np.full(h * w, fill, kind)
    raw = raw.astype(kind)
    base = y0 * w + x0
    fw, fh = x1 - x0, y1 - y0
    for dy in range(int(fh.max(initial=-1)) + 1):
        for dx in range(int(fw.max(initial=-1)) + 1):
            m = (fw >= dx) & (fh >= dy)
            if m.all():
                np.minimum.at(out, base + (dy * w + dx), raw)
            else:
                np.minimum.at(out, base[m] + (dy * w + dx), raw[m])
    out[out == fill] = 0
    return out.reshape(h, w).astype(depth.dtype)
