"""Lift MediaPipe's 2D landmarks to 3D camera points with an aligned depth image.

The camera's optical frame: x right, y down, z forward (metres). A depth image is aligned to
the colour image, so a landmark's pixel indexes both. A single pixel is unreliable (holes,
flying pixels at silhouette edges), so each landmark takes the median of the valid depths in
a small window around it; zeros (the RealSense "no data"), NaNs and values outside
[min_m, max_m] are not valid. A landmark without any valid depth, outside the image, or below
the visibility threshold becomes a NaN row: downstream, a NaN row means "missing".
"""
from collections import namedtuple

import numpy as np

Intrinsics = namedtuple("Intrinsics", "fx fy cx cy")
Intrinsics.__doc__ = "Pinhole intrinsics in pixels (K = [[fx, 0, cx], [0, fy, cy], [0, 0, 1]])."

# Metres per depth unit for the encodings a RealSense (or our video driver) publishes.
DEPTH_SCALE_BY_ENCODING = {"16UC1": 0.001, "mono16": 0.001, "32FC1": 1.0}


def depth_scale_for_encoding(encoding):
    """Metres per unit for a sensor_msgs/Image depth encoding, or None when unsupported."""
    return DEPTH_SCALE_BY_ENCODING.get(encoding)


def intrinsics_from_matrix(k):
    """Intrinsics from a 3x3 matrix (nested lists) or CameraInfo's flat 9-element K.

    Raises ValueError naming the problem when it is not a usable pinhole matrix.
    """
    try:
        m = np.asarray(k, dtype=float).reshape(3, 3)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"camera intrinsics must be a 3x3 matrix [[fx, 0, cx], [0, fy, cy], "
                         f"[0, 0, 1]] or 9 numbers, got {k!r}") from exc
    fx, fy, cx, cy = m[0, 0], m[1, 1], m[0, 2], m[1, 2]
    if not np.all(np.isfinite(m)) or fx <= 0 or fy <= 0:
        raise ValueError(f"camera intrinsics need finite values and fx, fy > 0, got fx={fx}, "
                         f"fy={fy}: copy K from the camera's CameraInfo or run "
                         f"'peppertrace camera intrinsics'")
    return Intrinsics(float(fx), float(fy), float(cx), float(cy))


def scale_intrinsics(intr, from_size, to_size):
    """Intrinsics for the same camera at another resolution ((width, height) pairs)."""
    sx = to_size[0] / from_size[0]
    sy = to_size[1] / from_size[1]
    # Pixel centres: the principal point scales about the image corner at (-0.5, -0.5).
    return Intrinsics(intr.fx * sx, intr.fy * sy, (intr.cx + 0.5) * sx - 0.5,
                      (intr.cy + 0.5) * sy - 0.5)


def depth_problem(depth, color_shape=None, depth_scale=None, min_m=0.0, max_m=np.inf):
    """Why a depth frame cannot be used at all, or None when it can.

    Checks size against the colour image, an all-zero frame (camera covered or not
    streaming), an all-NaN frame and a frame without any value in range.
    """
    if depth.ndim != 2:
        return f"depth image has shape {depth.shape}: expected one channel (16UC1 or 32FC1)"
    if color_shape is not None and tuple(depth.shape[:2]) != tuple(color_shape[:2]):
        return (f"depth image is {depth.shape[1]}x{depth.shape[0]} but colour is "
                f"{color_shape[1]}x{color_shape[0]}: enable depth alignment to colour "
                f"(align_depth:=true)")
    if np.issubdtype(depth.dtype, np.floating):
        finite = np.isfinite(depth)
        if not finite.any():
            return "depth image holds only NaN/inf: the depth stream gives no data"
        if not np.any(depth[finite]):
            return "depth image is all zeros: the depth stream gives no data"
    elif not depth.any():
        return "depth image is all zeros: the depth stream gives no data (lens covered?)"
    return None


def _window_offsets(window):
    half = max(int(window), 1) // 2
    d = np.arange(-half, half + 1)
    dy, dx = np.meshgrid(d, d, indexing="ij")
    return dx.ravel(), dy.ravel()


def robust_depths(pixels_xy, depth_image, depth_scale, window=5, min_m=0.2, max_m=6.0):
    """Median valid depth (metres) in a window around each pixel; NaN where none is valid."""
    pts = np.asarray(pixels_xy, dtype=float)
    h, w = depth_image.shape[:2]
    n = len(pts)
    out = np.full(n, np.nan)
    finite = np.all(np.isfinite(pts), axis=1)
    u = np.zeros(n, dtype=int)
    v = np.zeros(n, dtype=int)
    u[finite] = np.round(pts[finite, 0]).astype(int)
    v[finite] = np.round(pts[finite, 1]).astype(int)
    inside = finite & (u >= 0) & (u < w) & (v >= 0) & (v < h)
    if not inside.any():
        return out
    dx, dy = _window_offsets(window)
    us = u[inside, None] + dx[None, :]
    vs = v[inside, None] + dy[None, :]
    in_img = (us >= 0) & (us < w) & (vs >= 0) & (vs < h)
    vals = depth_image[np.clip(vs, 0, h - 1), np.clip(us, 0, w - 1)].astype(float) * depth_scale
    ok = in_img & np.isfinite(vals) & (vals > 0) & (vals >= min_m) & (vals <= max_m)
    vals = np.where(ok, vals, np.nan)
    # A hand-written median: np.nanmedian warns on rows without any valid value.
    vals.sort(axis=1)
    count = ok.sum(axis=1)
    med = np.full(len(vals), np.nan)
    rows = np.nonzero(count)[0]
    lo = vals[rows, (count[rows] - 1) // 2]
    hi = vals[rows, count[rows] // 2]
    med[rows] = 0.5 * (lo + hi)
    out[inside] = med
    return out


def lift_landmarks(pixels_xy, visibility, depth_image, intrinsics, depth_scale=None, window=5,
                   min_m=0.2, max_m=6.0, min_visibility=0.5):
    """(33, 2) pixel landmarks + aligned depth -> (33, 3) camera points, NaN rows missing.

    ``depth_image``: 2D uint16 (millimetres, ``depth_scale`` 0.001 by default) or float
    (metres, 1.0 by default). ``visibility`` (33,) may be None to keep every landmark.
    """
    pts = np.asarray(pixels_xy, dtype=float)
    depth_image = np.asarray(depth_image)
    if depth_scale is None:
        depth_scale = 1.0 if np.issubdtype(depth_image.dtype, np.floating) else 0.001
    z = robust_depths(pts, depth_image, depth_scale, window, min_m, max_m)
    if visibility is not None:
        z[~(np.asarray(visibility, dtype=float) >= min_visibility)] = np.nan
    fx, fy, cx, cy = intrinsics
    out = np.empty((len(pts), 3))
    out[:, 0] = (pts[:, 0] - cx) * z / fx
    out[:, 1] = (pts[:, 1] - cy) * z / fy
    out[:, 2] = z
    out[np.isnan(z)] = np.nan
    return out


def depth_in_millimetres(depth, scale):
    """Raw depth units -> uint16 millimetres (what realsense2_camera publishes)."""
    if abs(scale - 0.001) < 1e-9:
        return depth.astype(np.uint16, copy=False)
    mm = np.rint(depth.astype(np.float32) * (scale * 1000.0))
    return np.clip(mm, 0, 65535).astype(np.uint16)
