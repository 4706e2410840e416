"""Hand openness: what reading the fingers costs against MediaPipe Pose, and how often it works.

core.hands reads a hand's openness from MediaPipe Pose's four hand points (free: Pose runs
anyway, but they barely follow the fingers) or from MediaPipe Hands' 21 landmarks. Two ways to
get those, measured side by side on the Pose2Sim sample's four views (1080x1920, 100 frames
each, tracking mode, one thread each, every model on the same frames in one run):

- full-frame MediaPipe Hands (palm detector on the whole image, then landmarks, two hands);
- the wrist-crop stage (io.hand_crop: the landmark model alone on a crop around each hand Pose
  found), reading both hands every frame with the full and the lite model, and as configured
  by default (hand_model, hand_crop_every).

Found share: of the hands Pose sees (wrist, index and pinky visible), the share each finds
(full-frame Hands: its hand count, up to Pose's, a frame); for the default stage, the share
of its reads that found the hand (a miss is cut another way at the hand's next read). Cost: ms a frame (median; the crop
stages' mean, as most frames read one hand or none at hand_crop_every > 1) against Pose
full's median in the same run. The robot's hands take the crop stage's reading where the config's
hand_crops is on (its default: config/skeletal_model.yaml).
"""
import time
from pathlib import Path

import cv2
import numpy as np

REPO = Path(__file__).resolve().parents[3]
VIDEOS = REPO / ".cache" / "samples" / "pose2sim" / "videos"
VIEWS = ("cam01", "cam02", "cam03", "cam04")
# A second model is not glue (the 2% budget of retarget, filter and safety): the crop stage
# as configured should cost well under Pose itself.
COST_TARGET = "<= 0.35"


def _frames(view):
    cap = cv2.VideoCapture(str(VIDEOS / f"{view}.mp4"))
    out = []
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        out.append(cv2.cvtColor(frame, cv2.COLOR_BGR2RGB))
    cap.release()
    if not out:
        raise FileNotFoundError(f"{VIDEOS / view}.mp4 missing or unreadable: run 'make setup'")
    return out


def _visible(pose, min_visibility=0.5):
    from peppertrace.core.hand_crop import HAND_GROUPS, hand_square
    if pose is None:
        return []
    return [g for g in HAND_GROUPS if hand_square(pose.pixels, pose.visibility, g,
                                                  min_visibility) is not None]


def _view(view, stages, hands, pose_s, hand_s, crop_s, tally, openness):
    from peppertrace.core.hands import openness_from_hand21
    from peppertrace.io.pose import PoseEstimator
    with PoseEstimator(model="full", threads=1) as est:
        for rgb in _frames(view):
            pose = est.process(rgb, order="rgb")
            pose_s.append(est.last_s)
            t0 = time.perf_counter()
            res = hands.process(rgb)
            hand_s.append(time.perf_counter() - t0)
            seen = _visible(pose)
            tally["visible"] += len(seen)
            tally["full_frame"] += min(len(res.multi_hand_landmarks or []), len(seen))
            for name, stage in stages.items():
                out = stage.process(rgb, "rgb", pose)
                crop_s[name].append(stage.last_s)
                if name != "default":
                    for g in seen:
                        if out[g] is not None:
                            tally[name] += 1
                            if name == "full":
                                openness.append(openness_from_hand21(out[g]))


def bench_hands_cost():
    import mediapipe as mp

    from peppertrace.core import skeletal_config
    from peppertrace.io.hand_crop import HandCropStage
    every = skeletal_config.SCHEMA["hand_crop_every"][1]
    model = skeletal_config.SCHEMA["hand_model"][1]
    pose_s, hand_s = [], []
    crop_s = {"full": [], "lite": [], "default": []}
    tally = dict.fromkeys(("visible", "full_frame", "full", "lite", "default_found",
                           "default_tried"), 0)
    openness = []
    for view in VIEWS:
        stages = {"full": HandCropStage("full", every=1), "lite": HandCropStage("lite", every=1),
                  "default": HandCropStage(model, every=every)}
        try:
            with mp.solutions.hands.Hands(static_image_mode=False, max_num_hands=2,
                                          model_complexity=1) as hands:
                _view(view, stages, hands, pose_s, hand_s, crop_s, tally, openness)
        finally:
            tally["default_found"] += stages["default"].counts["found"]
            tally["default_tried"] += stages["default"].counts["tried"]
            for stage in stages.values():
                stage.close()
    pose_ms = 1000 * float(np.median(pose_s))
    hand_ms = 1000 * float(np.median(hand_s))
    crop_ms = {name: 1000 * float(np.mean(v)) for name, v in crop_s.items()}
    default_found, default_tried = tally["default_found"], tally["default_tried"]
    seen = max(tally["visible"], 1)
    p10, p50, p90 = np.percentile(openness, [10, 50, 90]) if openness else (np.nan,) * 3
    return [("hands.mediapipe_pose_full_ms", pose_ms, "ms", None),
            ("hands.full_frame_hands_ms", hand_ms, "ms", None),
            ("hands.full_frame_hands_to_pose_ratio", hand_ms / pose_ms, "ratio", None),
            ("hands.full_frame_hands_found_share", tally["full_frame"] / seen, "share", None),
            ("hands.wrist_crop_full_found_share", tally["full"] / seen, "share", ">= 0.6"),
            ("hands.wrist_crop_lite_found_share", tally["lite"] / seen, "share", None),
            (f"hands.wrist_crop_{model}_every_{every}_found_share_of_reads",
             default_found / max(default_tried, 1), "share", ">= 0.6"),
            ("hands.wrist_crop_full_every_frame_ms", crop_ms["full"], "ms", None),
            ("hands.wrist_crop_full_every_frame_to_pose_ratio", crop_ms["full"] / pose_ms,
             "ratio", None),
            ("hands.wrist_crop_lite_every_frame_to_pose_ratio", crop_ms["lite"] / pose_ms,
             "ratio", None),
            (f"hands.wrist_crop_{model}_every_{every}_to_pose_ratio", crop_ms["default"] / pose_ms,
             "ratio", COST_TARGET),
            ("hands.wrist_crop_full_openness_p10", float(p10), "0..1", None),
            ("hands.wrist_crop_full_openness_p50", float(p50), "0..1", None),
            ("hands.wrist_crop_full_openness_p90", float(p90), "0..1", None)]
