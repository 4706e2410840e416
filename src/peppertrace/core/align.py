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
    z = raw.astype(np.float64) * depth_scale
    r = np.asarray(rotation, float).reshape(3, 3)
    t = np.asarray(translation, float).reshape(3)
    corners = []
    for off in (-0.5, 0.5):
        x = (u + off - depth_intr.cx) / depth_intr.fx * z
        y = (v + off - depth_intr.cy) / depth_intr.fy * z
        p = r @ np.vstack([x, y, z]) + t[:, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            cx = color_intr.fx * p[0] / p[2] + color_intr.cx
            cy = color_intr.fy * p[1] / p[2] + color_intr.cy
        corners.append((np.floor(cx + 0.5), np.floor(cy + 0.5), p[2]))
    (x0, y0, z0), (x1, y1, z1) = corners
    x0, x1 = np.minimum(x0, x1), np.maximum(x0, x1)
    y0, y1 = np.minimum(y0, y1), np.maximum(y0, y1)
    keep = ((z0 > 0) & (z1 > 0) & np.isfinite(x0) & np.isfinite(x1) & np.isfinite(y0)
            & np.isfinite(y1) & (x1 >= 0) & (y1 >= 0) & (x0 < w) & (y0 < h)
            & (x1 - x0 < MAX_FOOTPRINT) & (y1 - y0 < MAX_FOOTPRINT))
    x0, x1, y0, y1, raw = x0[keep], x1[keep], y0[keep], y1[keep], raw[keep]
    x0, y0 = np.maximum(x0, 0).astype(np.int64), np.maximum(y0, 0).astype(np.int64)
    x1, y1 = np.minimum(x1, w - 1).astype(np.int64), np.minimum(y1, h - 1).astype(np.int64)
    fill = np.iinfo(np.uint32).max
    out = np.full(h * w, fill, np.uint32 if depth.dtype.kind in "ui" else np.float64)
    if out.dtype == np.float64:
        out[:] = np.inf
    for dy in range(int((y1 - y0).max(initial=-1)) + 1):
        for dx in range(int((x1 - x0).max(initial=-1)) + 1):
            m = (x0 + dx <= x1) & (y0 + dy <= y1)
            np.minimum.at(out, (y0[m] + dy) * w + x0[m] + dx, raw[m])
    out[(out == fill) | ~np.isfinite(out)] = 0
    return out.reshape(h, w).astype(depth.dtype)
