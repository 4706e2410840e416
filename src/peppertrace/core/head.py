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

from .landmarks import landmark_rows, visibility_list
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


# Plain floats on 3-vectors: a numpy call on one costs more than the arithmetic (per frame).
_isfinite, _sqrt = math.isfinite, math.sqrt


def _unit(v):
    x, y, z = v
    n = _sqrt(x * x + y * y + z * z)
    if not 0.0 < n < math.inf:
        return None
    return (x / n, y / n, z / n)


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _finite(*vectors):
    for v in vectors:
        if not (_isfinite(v[0]) and _isfinite(v[1]) and _isfinite(v[2])):
            return False
    return True


def _body_frame(rows):
    ls, rs, lh, rh = (rows[i] for i in _BODY)
    if not _finite(ls, rs, lh, rh):
        return None
    by = _unit((ls[0] - rs[0], ls[1] - rs[1], ls[2] - rs[2]))
    if by is None:
        return None
    up = [0.5 * (ls[k] + rs[k] - lh[k] - rh[k]) for k in range(3)]
    d = up[0] * by[0] + up[1] * by[1] + up[2] * by[2]
    bz = _unit((up[0] - d * by[0], up[1] - d * by[1], up[2] - d * by[2]))
    if bz is None:
        return None
    return _cross(by, bz), by, bz


def body_frame(pts):
    """(x, y, z) unit axes (3-tuples) of the body frame from (33, 3) landmarks, or None (see
    module)."""
    return _body_frame(landmark_rows(pts))


def _head_frame(rows, vis, min_visibility):
    le, leo, re, reo, ml, mr = (rows[i] for i in _FACE_USED)
    if not _finite(le, leo, re, reo, ml, mr):
        return None
    if vis is not None:
        if not sum(vis[i] for i in _FACE_USED) / len(_FACE_USED) >= min_visibility:
            return None
    left = _unit((leo[0] - reo[0], leo[1] - reo[1], leo[2] - reo[2]))
    if left is None:
        return None
    rise = [0.5 * (le[k] + re[k] - ml[k] - mr[k]) for k in range(3)]
    d = rise[0] * left[0] + rise[1] * left[1] + rise[2] * left[2]
    up = _unit((rise[0] - d * left[0], rise[1] - d * left[1], rise[2] - d * left[2]))
    if up is None:
        return None
    return _cross(left, up), left, up


def head_frame(pts, visibility=None, min_visibility=MIN_FACE_VISIBILITY):
    """(forward, left, up) unit axes (3-tuples) of the head from the face landmarks, or None."""
    return _head_frame(landmark_rows(pts), visibility_list(visibility), min_visibility)


def head_angles(points, visibility=None, min_visibility=MIN_FACE_VISIBILITY):
    """(HeadYaw, HeadPitch) in radians for MediaPipe landmarks, or None without a face.

    `points`: (33, 3) as core.retargeting takes them (camera axes: z away from the camera);
    `visibility`: (33,) or None (then only NaN rows count as missing). None when the
    shoulders, hips or face landmarks are missing, the face is less visible than
    `min_visibility`, it looks away from the camera (MAX_AWAY), or the frames are degenerate. Both angles
    are clipped into HEAD_YAW_RANGE and HEAD_PITCH_RANGE.
    """
    return angles_from_rows(landmark_rows(points), visibility_list(visibility), min_visibility)


def angles_from_rows(rows, vis=None, min_visibility=MIN_FACE_VISIBILITY):
    """head_angles on landmarks already as a list of [x, y, z] float lists (`rows`) and
    visibility as a list of floats or None: the pipeline converts a frame once for all parts."""
    body = _body_frame(rows)
    head = _head_frame(rows, vis, min_visibility) if body is not None else None
    if head is None:
        return None
    bx, by, bz = body
    fwd = head[0]
    if fwd[2] > MAX_AWAY:
        return None
    fx = fwd[0] * bx[0] + fwd[1] * bx[1] + fwd[2] * bx[2]
    fy = fwd[0] * by[0] + fwd[1] * by[1] + fwd[2] * by[2]
    fz = fwd[0] * bz[0] + fwd[1] * bz[1] + fwd[2] * bz[2]
    yaw = math.atan2(fy, fx)
    pitch = math.atan2(-fz, math.hypot(fx, fy)) - NEUTRAL_PITCH
    if not (math.isfinite(yaw) and math.isfinite(pitch)):
        return None
    yaw = min(max(yaw, HEAD_YAW_RANGE[0]), HEAD_YAW_RANGE[1])
    pitch = min(max(pitch, HEAD_PITCH_RANGE[0]), HEAD_PITCH_RANGE[1])
    return yaw, pitch
