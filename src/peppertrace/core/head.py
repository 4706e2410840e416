"""Pepper's HeadYaw and HeadPitch from MediaPipe Pose's face landmarks, against the body.

Input: the same (33, 3) landmarks the arms are retargeted from (core.retargeting: MediaPipe's
world landmarks, or camera optical-frame points; NaN rows for landmarks not found) and,
optionally, MediaPipe's per-landmark visibility (33,). The body frame is the arms' one (y:
right shoulder -> left shoulder; z: mid-hip -> mid-shoulder, made orthogonal to y; x = y
cross z, forward), so a person who turns as a whole does not turn Pepper's head: only the
head's turn on the shoulders does.

The head frame comes from the face itself rather than from the nose's place between the
shoulders (which mixes a head turn with a lean and a shrug): its y axis runs right -> left
outer eye corner, its up axis mouth -> eyes, and its forward axis is their cross product.
(The ears, a longer baseline, agreed worse between two synchronised Pose2Sim views: median
yaw difference 18.6 deg against 13.9 with the eye corners.) Then, as Pepper's neck turns (HeadYaw about z, then
HeadPitch about y; pepper.urdf): yaw = atan2(forward . y, forward . x), pitch =
-asin(forward . z) less the face's own tilt at rest (NEUTRAL_PITCH). Signs as Pepper's:
HeadYaw + turns left, HeadPitch + looks down.

The result is inside Aldebaran's documented ranges (HEAD_YAW_RANGE, HEAD_PITCH_RANGE); the
narrowing of the pitch range with |yaw| is the safety rule's (core.command_rule), which
applies it to every path to the robot.
"""
import math

import numpy as np

from .pepper import OTHER_JOINT_LIMITS

NOSE = 0
L_EYE_INNER, L_EYE, L_EYE_OUTER, R_EYE_INNER, R_EYE, R_EYE_OUTER = 1, 2, 3, 4, 5, 6
L_EAR, R_EAR, MOUTH_LEFT, MOUTH_RIGHT = 7, 8, 9, 10
FACE_LANDMARKS = tuple(range(11))
_BODY = (11, 12, 23, 24)  # shoulders (left, right), hips (left, right)
_FACE_USED = (L_EYE, L_EYE_OUTER, R_EYE, R_EYE_OUTER, MOUTH_LEFT, MOUTH_RIGHT)

HEAD_YAW_RANGE = OTHER_JOINT_LIMITS["HeadYaw"]
HEAD_PITCH_RANGE = OTHER_JOINT_LIMITS["HeadPitch"]
# The face's forward axis (eyes-mouth plane) leans this far from the looking direction in
# MediaPipe's world landmarks of a person looking straight ahead (radians, + = down).
NEUTRAL_PITCH = 0.0
# Face landmarks less visible than this (mean of the eyes and mouth) mean no face.
MIN_FACE_VISIBILITY = 0.5
# MediaPipe reports a face (visibility ~1) even from behind, facing wherever the body does:
# a head whose forward axis points away from the camera more than this (the z component, in
# the camera's axes: z away from it) is not seen, so None. Pose2Sim's back views: 0.57..0.99
# (5th..95th percentile); its front views: -0.85..-0.24.
MAX_AWAY = 0.3


def _unit(v):
    n = float(np.linalg.norm(v))
    if not 0.0 < n < math.inf:
        return None
    return v / n


def body_frame(pts):
    """(x, y, z) unit axes of the body frame from (33, 3) landmarks, or None (see module)."""
    ls, rs, lh, rh = (pts[i] for i in _BODY)
    if not all(np.all(np.isfinite(p)) for p in (ls, rs, lh, rh)):
        return None
    by = _unit(ls - rs)
    if by is None:
        return None
    up = 0.5 * (ls + rs - lh - rh)
    bz = _unit(up - (up @ by) * by)
    if bz is None:
        return None
    return np.cross(by, bz), by, bz


def head_frame(pts, visibility=None, min_visibility=MIN_FACE_VISIBILITY):
    """(forward, left, up) unit axes of the head from the face landmarks, or None."""
    if not np.all(np.isfinite(pts[list(_FACE_USED)])):
        return None
    if visibility is not None:
        vis = np.asarray(visibility, dtype=float)
        if not float(np.mean(vis[list(_FACE_USED)])) >= min_visibility:
            return None
    left = _unit(pts[L_EYE_OUTER] - pts[R_EYE_OUTER])
    rise = 0.5 * (pts[L_EYE] + pts[R_EYE] - pts[MOUTH_LEFT] - pts[MOUTH_RIGHT])
    if left is None:
        return None
    up = _unit(rise - (rise @ left) * left)
    if up is None:
        return None
    return np.cross(left, up), left, up


def head_angles(points, visibility=None, min_visibility=MIN_FACE_VISIBILITY):
    """(HeadYaw, HeadPitch) in radians for MediaPipe landmarks, or None without a face.

    `points`: (33, 3) as core.retargeting takes them (camera axes: z away from the camera);
    `visibility`: (33,) or None (then only NaN rows count as missing). None when the
    shoulders, hips or face landmarks are missing, the face is less visible than
    `min_visibility`, it looks away from the camera (MAX_AWAY), or the frames are degenerate. Both angles
    are clipped into HEAD_YAW_RANGE and HEAD_PITCH_RANGE.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or pts.shape[0] < 25:
        raise ValueError(f"landmarks have shape {pts.shape}: expected (33, 3) MediaPipe Pose "
                         "landmarks (x, y, z per row, NaN rows for landmarks not found)")
    body = body_frame(pts)
    head = head_frame(pts, visibility, min_visibility) if body is not None else None
    if head is None:
        return None
    bx, by, bz = body
    fwd = head[0]
    if fwd[2] > MAX_AWAY:
        return None
    fx, fy, fz = float(fwd @ bx), float(fwd @ by), float(fwd @ bz)
    yaw = math.atan2(fy, fx)
    pitch = math.atan2(-fz, math.hypot(fx, fy)) - NEUTRAL_PITCH
    if not (math.isfinite(yaw) and math.isfinite(pitch)):
        return None
    yaw = min(max(yaw, HEAD_YAW_RANGE[0]), HEAD_YAW_RANGE[1])
    pitch = min(max(pitch, HEAD_PITCH_RANGE[0]), HEAD_PITCH_RANGE[1])
    return yaw, pitch
