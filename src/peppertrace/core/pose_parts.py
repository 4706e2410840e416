"""The head's and hands' default parts of the imitation pipeline (core.imitation.HeadHands),
and the one per-frame conversion of MediaPipe's landmarks that they share.

The per-frame parts work on plain floats: a numpy call on a 3-vector costs more than its
arithmetic (FACTS.md section 6), so a frame's (33, 3) landmarks and (33,) visibility are
turned into lists once (core.landmarks `landmark_rows`, `visibility_list`) and each part
reads its rows there.
"""
from .hands import HandOpenness
from .head import angles_from_rows, head_angles
from .landmarks import landmark_rows, visibility_list


class PoseHead:
    """Head yaw and pitch from the Pose landmarks (core.head), as the HeadHands seam calls it;
    `from_rows` on a frame already converted."""

    def __call__(self, points, visibility=None):
        return head_angles(points, visibility)

    @staticmethod
    def from_rows(rows, vis=None):
        return angles_from_rows(rows, vis)


class PoseHands:
    """Both hands' openness from the Pose landmarks (core.hands.HandOpenness, hysteresis
    included), as the HeadHands seam calls it; `hand21` ({"left_hand": (21, 3) or None,
    "right_hand": ...}, io.hand_crop's answer) gives a hand's MediaPipe Hands landmarks,
    which win over the Pose points."""

    def __init__(self):
        self.sides = {"left_hand": HandOpenness("L"), "right_hand": HandOpenness("R")}

    def reset(self):
        for hand in self.sides.values():
            hand.reset()

    def __call__(self, points, visibility=None, hand21=None):
        return self.from_rows(landmark_rows(points), visibility_list(visibility), hand21)

    def from_rows(self, rows, vis=None, hand21=None):
        """`__call__` on landmark_rows / visibility_list (one conversion for both hands)."""
        out = {}
        hand21 = hand21 or {}
        for g, hand in self.sides.items():
            v = hand.update_rows(rows, vis, hand21.get(g))
            out[g] = None if v is None else (v,)
        return out
