"""Hand openness: what MediaPipe Hands would cost against MediaPipe Pose, and what it finds.

core.hands reads a hand's openness from MediaPipe Pose's four hand points (free: Pose runs
anyway) or from MediaPipe Hands' 21 landmarks (the fingers themselves, but a second model).
On the Pose2Sim sample's cam01 (1080x1920, tracking mode, one thread each): the median time
a frame of Hands (full model, two hands) and of Pose (full), their ratio, and the share of the
two hands a frame that Hands finds. The robot's hands follow the Pose points by default;
these figures say what switching to Hands would buy.
"""
from pathlib import Path

import cv2
import numpy as np

REPO = Path(__file__).resolve().parents[3]
VIDEO = REPO / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"


def _frames():
    cap = cv2.VideoCapture(str(VIDEO))
    out = []
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        out.append(cv2.cvtColor(frame, cv2.COLOR_BGR2RGB))
    cap.release()
    if not out:
        raise FileNotFoundError(f"{VIDEO} missing or unreadable: run 'make setup'")
    return out


def bench_hands_cost():
    import time

    import mediapipe as mp

    from peppertrace.io.pose import PoseEstimator
    frames = _frames()
    hand_s, found = [], []
    with mp.solutions.hands.Hands(static_image_mode=False, max_num_hands=2,
                                  model_complexity=1) as hands:
        for rgb in frames:
            t0 = time.perf_counter()
            res = hands.process(rgb)
            hand_s.append(time.perf_counter() - t0)
            found.append(len(res.multi_hand_landmarks or []))
    pose_s = []
    with PoseEstimator(model="full", threads=1) as est:
        for rgb in frames:
            est.process(rgb, order="rgb")
            pose_s.append(est.last_s)
    hand_ms, pose_ms = 1000 * float(np.median(hand_s)), 1000 * float(np.median(pose_s))
    return [("hands.mediapipe_hands_ms", hand_ms, "ms", None),
            ("hands.mediapipe_pose_full_ms", pose_ms, "ms", None),
            ("hands.hands_to_pose_time_ratio", hand_ms / pose_ms, "ratio", None),
            ("hands.hands_found_share", float(np.mean(found)) / 2.0, "share", None)]
