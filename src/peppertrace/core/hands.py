"""Pepper's LHand/RHand (0 closed .. 1 open) from the hand landmarks, with hysteresis.

Input: the same (33, 3) landmarks the arms are retargeted from (core.retargeting; NaN rows for
landmarks not found) and, optionally, MediaPipe's visibility (33,). MediaPipe Pose gives four
points a hand: wrist, pinky, index and thumb (the model's guesses of the hand's extent). An
open hand is long and its fingers splay; a fist is short: the openness is the hand's length
(the mean of wrist->pinky, wrist->index and wrist->thumb) against the forearm's, mapped
linearly from CLOSED_RATIO (0) to OPEN_RATIO (1).

Where MediaPipe Hands' 21 landmarks of a hand are at hand (io.hand_crop runs its landmark
model on a crop around each hand Pose found; mediapipe 0.10.21 ships it, offline),
`openness_from_hand21` reads the fingers themselves: each fingertip's distance from the wrist
against its knuckle's. Full-frame MediaPipe Hands finds only about 30% of the small hands of
the Pose2Sim views; the wrist crops find about 72% (`make bench`, bench/hands.py, which also
measures the cost against Pose).

`HandOpenness` turns either into a command without flicker: a backlash of HYSTERESIS (the
output moves only once the raw value has moved that far past it), and None while the hand
cannot be seen (missing or less visible than `min_visibility`, or a degenerate hand). A hand
the crop stage read holds that reading for up to HOLD_FRAMES frames in which it has no new
one (not its turn, or the model missed it) before falling back to the Pose points: the two
read on different scales (a relaxed hand: about 0.5 from its fingers, near 1 from Pose's
points), and switching between them every other frame would be flicker.
"""
import math

import numpy as np

from .landmarks import (L_ELBOW, L_INDEX, L_PINKY, L_WRIST, R_ELBOW, R_INDEX, R_PINKY, R_WRIST,
                        landmark_rows, visibility_list)
from .pepper import OTHER_JOINT_LIMITS

L_THUMB, R_THUMB = 21, 22
_ROWS = {"L": (L_ELBOW, L_WRIST, L_PINKY, L_INDEX, L_THUMB),
         "R": (R_ELBOW, R_WRIST, R_PINKY, R_INDEX, R_THUMB)}

# Hand length / forearm length read as closed and as open (MediaPipe Pose world landmarks).
# Real open hands measure 0.15..0.30 (Pose2Sim's four views, 5th..95th percentile; Messi's
# spread fingers 0.22): they read open. No real photo of a whole person making a fist was
# found in a registry package, so the closed end is a guess; MediaPipe Pose's hand points
# barely follow the fingers. MediaPipe Hands (openness_from_hand21) is the measured path.
CLOSED_RATIO, OPEN_RATIO = 0.10, 0.22
# Output backlash: a still hand's jitter stays inside it.
HYSTERESIS = 0.15
# Frames a crop stage reading is held without a new one (1 s at 15 Hz).
HOLD_FRAMES = 15
MIN_HAND_VISIBILITY = 0.5
HAND_RANGE = OTHER_JOINT_LIMITS["LHand"]

# MediaPipe Hands (21 landmarks): wrist 0; per finger (MCP knuckle, tip).
_FINGERS = ((5, 8), (9, 12), (13, 16), (17, 20))
# Tip-to-wrist over knuckle-to-wrist of a fist and of a stretched finger (real photos through
# MediaPipe Hands: npm fingerpose's fist 0.0, its pointing hand 0.1, Messi's open hands
# 0.6..0.8 on this scale; test_perception_images.py).
FIST_TIP_RATIO, OPEN_TIP_RATIO = 1.0, 1.9


def _ramp(x, lo, hi):
    return min(1.0, max(0.0, (x - lo) / (hi - lo)))


def _dist(a, b):
    x, y, z = a[0] - b[0], a[1] - b[1], a[2] - b[2]
    return math.sqrt(x * x + y * y + z * z)


def openness_from_pose(points, side, visibility=None, min_visibility=MIN_HAND_VISIBILITY):
    """Raw openness in [0, 1] of arm `side` ("L"/"R") from MediaPipe Pose landmarks, or None."""
    rows = _ROWS[side]
    return _openness(landmark_rows(points), rows, visibility_list(visibility), min_visibility)


def _openness(pts, rows, vis, min_visibility):
    """openness_from_pose on a list of [x, y, z] rows (plain floats: a numpy call on a
    3-vector costs more than its arithmetic, and this runs per hand per frame)."""
    if vis is not None:
        for r in rows[1:]:
            if not vis[r] >= min_visibility:
                return None
    elbow, wrist, pinky, index, thumb = (pts[r] for r in rows)
    for p in (elbow, wrist, pinky, index, thumb):
        if not (math.isfinite(p[0]) and math.isfinite(p[1]) and math.isfinite(p[2])):
            return None
    fore = _dist(wrist, elbow)
    if not fore > 0.0:
        return None
    length = (_dist(pinky, wrist) + _dist(index, wrist) + _dist(thumb, wrist)) / 3.0
    ratio = length / fore
    if not math.isfinite(ratio):
        return None
    return _ramp(ratio, CLOSED_RATIO, OPEN_RATIO)


def openness_from_hand21(hand):
    """Raw openness in [0, 1] from MediaPipe Hands' (21, 3) landmarks of one hand, or None."""
    h = np.asarray(hand, dtype=float)
    if h.shape != (21, 3) or not np.all(np.isfinite(h)):
        return None
    wrist = h[0]
    ratios = []
    for mcp, tip in _FINGERS:
        base = float(np.linalg.norm(h[mcp] - wrist))
        if not base > 0.0:
            return None
        ratios.append(float(np.linalg.norm(h[tip] - wrist)) / base)
    return _ramp(float(np.mean(ratios)), FIST_TIP_RATIO, OPEN_TIP_RATIO)


class HandOpenness:
    """One hand's openness command (0 closed .. 1 open) through time, with hysteresis.

    `update(points, visibility=None, hand21=None)`: (33, 3) Pose landmarks (as the arms'
    retargeting takes them) and their visibility; `hand21`, MediaPipe Hands' landmarks of this
    hand where the caller has them, wins over the Pose guess while Pose sees the hand, and is
    held for `hold_frames` frames without one. Returns the openness inside Pepper's
    LHand/RHand range, or None while the hand is not visible (the caller holds the last
    command). After a gap the hand starts afresh from its raw value.
    """

    def __init__(self, side, hysteresis=HYSTERESIS, min_visibility=MIN_HAND_VISIBILITY,
                 hold_frames=HOLD_FRAMES):
        side = str(side)[:1].upper()
        if side not in _ROWS:
            raise ValueError(f"side {side!r} is neither 'L' nor 'R'")
        self.side = side
        self.hysteresis = float(hysteresis)
        self.min_visibility = float(min_visibility)
        self.hold_frames = int(hold_frames)
        self.reset()

    def reset(self):
        self._state = None
        self._held = None     # the last crop stage reading, and frames since it
        self._age = 0

    def update(self, points, visibility=None, hand21=None):
        return self.update_rows(landmark_rows(points), visibility_list(visibility), hand21)

    def update_rows(self, rows, vis=None, hand21=None):
        """`update` on landmarks already as a list of [x, y, z] float lists and visibility as
        a list of floats (or None): one conversion per frame shared by both hands."""
        raw = _openness(rows, _ROWS[self.side], vis, self.min_visibility)
        if raw is None:
            # The hand is not in the frame's landmarks (hidden, or no depth there): not seen,
            # whatever the crop stage read, as the arm it hangs on would not be.
            return self.from_raw(None)
        fresh = openness_from_hand21(hand21) if hand21 is not None else None
        if fresh is not None:
            self._held, self._age, raw = fresh, 0, fresh
        elif self._held is not None and self._age < self.hold_frames:
            self._age += 1
            raw = self._held
        else:
            self._held = None
        return self.from_raw(raw)

    def from_raw(self, raw):
        """The command for one frame's raw openness (None: the hand is not seen)."""
        if raw is None:
            self._state = self._held = None
            return None
        b = self.hysteresis
        # Stretched so that the backlash still reaches fully open and fully closed.
        x = raw * (1.0 + 2.0 * b) - b
        s = self._state
        if s is None:
            s = min(1.0, max(0.0, x))
        elif x > s + b:
            s = x - b
        elif x < s - b:
            s = x + b
        self._state = min(1.0, max(0.0, s))
        lo, hi = HAND_RANGE
        return lo + (hi - lo) * self._state
