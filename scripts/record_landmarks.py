#!/usr/bin/env python3
"""Record MediaPipe Pose landmarks from the pose2sim sample video into small .npy arrays.

The filter tests need real MediaPipe output. Two sequences come from
.cache/samples/pose2sim/videos/cam01.mp4 (scripts/fetch_sample.py unpacks it):

- moving: all 100 frames (60 fps) of the man moving his arms;
- still: the clip has no still stretch (the man moves from its first frame: his nose travels
  about 150 px in the first 25 frames), so a still person is made from its real first frame,
  fed 300 times with fresh sensor-like noise (Gaussian, sigma 3 grey levels, seeded): what
  MediaPipe then reports is its own jitter on a person who does not move.

Each runs through mediapipe.solutions.pose (tracking mode, model_complexity=1, the model
inside the 0.10.21 wheel). Written per sequence, float32, NaN rows where no person was found:
<name>_image.npy (x, y in [0, 1] of the frame, z MediaPipe's relative depth), <name>_world.npy
(metres, hip-centred, x right, y down) and <name>_visibility.npy.

    .venv/bin/python scripts/record_landmarks.py [--out test/data]
"""
import argparse
from pathlib import Path

import cv2
import numpy as np

REPO = Path(__file__).resolve().parent.parent
STILL_FRAMES = 300
NOISE_SIGMA = 3.0


def run_pose(frames):
    import mediapipe as mp
    image, world, vis = [], [], []
    with mp.solutions.pose.Pose(static_image_mode=False, model_complexity=1) as pose:
        for frame in frames:
            res = pose.process(cv2.cvtColor(frame, cv2.COLOR_BGR2RGB))
            if res.pose_landmarks is None:
                image.append(np.full((33, 3), np.nan))
                world.append(np.full((33, 3), np.nan))
                vis.append(np.zeros(33))
                continue
            image.append([(p.x, p.y, p.z) for p in res.pose_landmarks.landmark])
            world.append([(p.x, p.y, p.z) for p in res.pose_world_landmarks.landmark])
            vis.append([p.visibility for p in res.pose_landmarks.landmark])
    return (np.asarray(image, np.float32), np.asarray(world, np.float32),
            np.asarray(vis, np.float32))


def video_frames(path):
    cap = cv2.VideoCapture(str(path))
    while True:
        ok, frame = cap.read()
        if not ok:
            return
        yield frame


def still_frames(frame, n, sigma, seed=0):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        noisy = frame.astype(np.float32) + rng.normal(0.0, sigma, frame.shape)
        yield np.clip(noisy, 0, 255).astype(np.uint8)


def save(out, name, arrays):
    image, world, vis = arrays
    np.save(out / f"{name}_image.npy", image)
    np.save(out / f"{name}_world.npy", world)
    np.save(out / f"{name}_visibility.npy", vis)
    print(f"{name}: {len(world)} frames, person in {int(np.isfinite(world[:, 0, 0]).sum())}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--video", default=str(REPO / ".cache/samples/pose2sim/videos/cam01.mp4"))
    ap.add_argument("--out", default=str(REPO / "test/data"))
    args = ap.parse_args(argv)
    video = Path(args.video)
    if not video.exists():
        raise SystemExit(f"{video} not found: run scripts/fetch_sample.py (make setup) first")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    save(out, "pose2sim_cam01_moving", run_pose(video_frames(video)))
    first = next(video_frames(video))
    save(out, "pose2sim_cam01_still", run_pose(still_frames(first, STILL_FRAMES, NOISE_SIGMA)))


if __name__ == "__main__":
    main()
