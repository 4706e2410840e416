"""Where a hand is in the image, from MediaPipe Pose's landmarks: the square a hand model reads.

MediaPipe Hands finds few of the small hands of a whole-person frame (its palm detector sees the
whole image shrunk to 192 px: about 30% of the hands Pose sees on the Pose2Sim views,
bench/hands.py). Pose has found the hand already: its wrist, index and pinky (15/16, 19/20,
17/18) say where the hand is and which way it points. `hand_square` turns them into a square
around the hand, turned so that the fingers point up (as MediaPipe's hand landmark model was
trained: its crops come from a palm detection rotated wrist-to-knuckles upright), and
`crop_matrix` into the affine map cv2.warpAffine cuts it with; io.hand_crop runs the model.

Size: the larger of a hand scale times the hand's own extent in Pose (wrist to the knuckles'
middle, or index to pinky) and a forearm scale times the forearm (Pose's hand points are short
and noisy; the forearm is a steadier scale, and a hand is about 0.75 of it). Centre: from the
wrist toward the fingers by a shift of the size. CROP_VARIANTS holds (hand scale, forearm
scale, shift) triples: on the four Pose2Sim views (every other frame, both hands; the hand
model full) the first alone found 69% of the hands Pose sees, the others 65%, 59%, 59%, but
the first or the second 76% and any of the four 84%: each misses different hands. So a hand
the model missed is cut the next variant's way at its next read (io.hand_crop), at no cost:
72% of the reads find the hand then (bench/hands.py), against 69% with the first alone.
"""
import math

import numpy as np

from .landmarks import L_ELBOW, L_INDEX, L_PINKY, L_WRIST, R_ELBOW, R_INDEX, R_PINKY, R_WRIST

CROP_VARIANTS = ((2.7, 1.0, 0.35), (2.2, 0.75, 0.3), (3.5, 1.4, 0.3), (2.7, 1.0, 0.1))
# The hand landmark model's input side (pixels): the crop is cut at it, so the model does not
# resize again.
CROP_SIDE = 224
# Below this many pixels a side the hand is too small to read (the crop would be mostly
# upsampling blur).
MIN_SIDE_PX = 16.0
_ROWS = {"left_hand": (L_ELBOW, L_WRIST, L_INDEX, L_PINKY),
         "right_hand": (R_ELBOW, R_WRIST, R_INDEX, R_PINKY)}
HAND_GROUPS = tuple(_ROWS)


def hand_square(pixels, visibility, group, min_visibility=0.5, variant=CROP_VARIANTS[0]):
    """(cx, cy, side, ux, uy) of `group`'s hand ("left_hand"/"right_hand") in pixels, u the unit
    wrist-to-fingers direction, cut as `variant` (hand scale, forearm scale, shift) says; None
    when its wrist, index or pinky is less visible than `min_visibility`, not finite, or the
    square would be under MIN_SIDE_PX."""
    elbow_r, wrist_r, index_r, pinky_r = _ROWS[group]
    vis = np.asarray(visibility, dtype=float)
    if not all(vis[r] >= min_visibility for r in (wrist_r, index_r, pinky_r)):
        return None
    px = np.asarray(pixels, dtype=float)
    wrist, index, pinky, elbow = px[wrist_r], px[index_r], px[pinky_r], px[elbow_r]
    if not np.all(np.isfinite([wrist, index, pinky])):
        return None
    knuckles = (index + pinky) / 2.0 - wrist
    reach = float(np.hypot(*knuckles))
    fore_vec = wrist - elbow
    forearm = float(np.hypot(*fore_vec)) if np.all(np.isfinite(elbow)) else 0.0
    if reach > 1e-6:
        up = knuckles / reach
    elif forearm > 1e-6:
        up = fore_vec / forearm
    else:
        return None
    hand_scale, forearm_scale, shift = variant
    side = max(hand_scale * max(reach, float(np.hypot(*(index - pinky)))),
               forearm_scale * forearm)
    if not (math.isfinite(side) and side >= MIN_SIDE_PX):
        return None
    centre = wrist + up * shift * side
    return (float(centre[0]), float(centre[1]), side, float(up[0]), float(up[1]))


def crop_matrix(square, out_side=CROP_SIDE):
    """The 2x3 map from crop pixels to image pixels (cv2.warpAffine with WARP_INVERSE_MAP) of a
    `hand_square`: the crop's up (-y) is the hand's wrist-to-fingers direction."""
    cx, cy, side, ux, uy = square
    s = side / out_side
    # Crop +y (down) runs from the fingers to the wrist, and +x is +y turned a quarter
    # counter-clockwise on screen (as image x is to image y): the crop is the image turned,
    # never mirrored (a mirrored left hand would look like a right one).
    ey = (-ux * s, -uy * s)
    ex = (ey[1], -ey[0])
    half = out_side / 2.0
    return np.array([[ex[0], ey[0], cx - (ex[0] + ey[0]) * half],
                     [ex[1], ey[1], cy - (ex[1] + ey[1]) * half]])
