"""Wrist yaw on real video: how often LWristYaw/RWristYaw sit at their limits, and where.

The Pose2Sim sample's four views (a man swinging his arms; between swings his hands hang
relaxed, palms toward the body) go through MediaPipe Pose (full model, tracking mode, as the
offline command runs it) and the arms' retargeting (PepperRetargeter: the URDF's wrist zero,
poor hands held). Per arm: the share of retargeted frames whose wrist yaw is within 1 deg of
a limit, and the median. Issue 16 measured 42% / 30% at the limit (medians +1.74 / -1.31
rad) with the old -y zero; a relaxed hand belongs near 0, away from the limits.
"""
import math
from pathlib import Path

import cv2
import numpy as np

REPO = Path(__file__).resolve().parents[3]
VIDEOS = REPO / ".cache" / "samples" / "pose2sim" / "videos"
CAMS = ("cam01", "cam02", "cam03", "cam04")
NEAR_LIMIT = math.radians(1.0)


def _video(path):
    cap = cv2.VideoCapture(str(path))
    try:
        while True:
            ok, frame = cap.read()
            if not ok:
                return
            yield frame
    finally:
        cap.release()


def wrist_yaws(cams=CAMS):
    """(left, right) arrays of the retargeted wrist yaws over the views' frames."""
    from peppertrace.core.retargeting import PepperRetargeter
    from peppertrace.core.skeletal_config import SCHEMA
    from peppertrace.io.pose import PoseEstimator
    min_vis = SCHEMA["min_visibility"][1]  # the skeletal model's default, as the node runs
    left, right = [], []
    for cam in cams:
        path = VIDEOS / f"{cam}.mp4"
        if not path.exists():
            raise FileNotFoundError(f"{path} missing: run 'make setup' (scripts/fetch_sample.py)")
        retarget = PepperRetargeter()
        with PoseEstimator(model="full") as est:
            for frame in _video(path):
                res = est.process(frame)
                if res is None or res.world is None:
                    continue
                pts = res.world.copy()
                pts[~(res.visibility >= min_vis)] = np.nan
                out = retarget.to_vector(pts)
                if out is not None:
                    left.append(out[4])
                    right.append(out[9])
    return np.array(left), np.array(right)


def bench_wrist_yaw_at_limit():
    from peppertrace.core.pepper import JOINT_LIMITS
    left, right = wrist_yaws()
    rows = []
    for name, yaws in (("LWristYaw", left), ("RWristYaw", right)):
        lo, hi = JOINT_LIMITS[name]
        at = float(np.mean((yaws <= lo + NEAR_LIMIT) | (yaws >= hi - NEAR_LIMIT))) if len(yaws) else None
        rows.append((f"wrist.{name}_at_limit_share", at, "share", "<= 0.1"))
        rows.append((f"wrist.{name}_median", float(np.median(yaws)) if len(yaws) else None, "rad", None))
    rows.append(("wrist.frames_retargeted", len(left), "frames", None))
    return rows
