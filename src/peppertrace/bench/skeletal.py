"""Skeletal model benchmark: pipeline vs MediaPipe alone, and latency (the real node:
bench/skeletal_node.py).

Frames: the sample video (a real person, portrait 1080x1920) letterboxed to 640x480 and
1280x720, with a made depth plane at 2.5 m so the depth path runs. For each installed model:

- ``mediapipe_fps``: PoseEstimator.process alone on the frames;
- ``pipeline_fps``: SkeletalPipeline.process (the function the node runs: MediaPipe, depth
  lifting, retargeting, filter, safety) on the same frames, and the ratio (target >= 0.9),
  with the wrist-crop hand model off: that ratio is the pipeline's own work;
- ``pipeline_latency_p50/p95``: per-frame time from frame to command without queueing;
- ``pipeline_with_hand_crops/mediapipe``: the same pipeline as configured by default (the
  hand landmark model on wrist crops, a second model: io.hand_crop, bench/hands.py).
"""
import json
import sys
import time
from pathlib import Path

import cv2
import numpy as np

from peppertrace.bench._child import print_rows, rows_in_child

REPO = Path(__file__).resolve().parents[3]
VIDEO = REPO / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"
SIZES = ((640, 480), (1280, 720))
TARGET_FPS = {"lite": ">= 45", "full": ">= 30"}


def letterbox(img, size):
    w, h = size
    s = min(w / img.shape[1], h / img.shape[0])
    small = cv2.resize(img, (int(img.shape[1] * s), int(img.shape[0] * s)),
                       interpolation=cv2.INTER_AREA)
    out = np.zeros((h, w, 3), np.uint8)
    x = (w - small.shape[1]) // 2
    y = (h - small.shape[0]) // 2
    out[y:y + small.shape[0], x:x + small.shape[1]] = small
    return out


def load_frames(n, size):
    cap = cv2.VideoCapture(str(VIDEO))
    frames = []
    while len(frames) < n:
        ok, f = cap.read()
        if not ok:
            cap.set(cv2.CAP_PROP_POS_FRAMES, 0)
            continue
        frames.append(letterbox(f, size))
    cap.release()
    return frames


def _time_each(fn, frames, warmup=5):
    times = []
    for i, f in enumerate(frames):
        t = time.perf_counter()
        fn(i, f)
        if i >= warmup:
            times.append(time.perf_counter() - t)
    return np.array(times)


def bench_skeletal(frames=60, models=None):
    """MediaPipe alone against the node's pipeline on the same frames, in a fresh child
    process: threads that other benchmarks left in this one (rospy's) stall XNNPACK's
    two-thread inference and would make the figures meaningless."""
    return _in_child("pipeline", {"frames": frames, "models": models})


def _pipeline_bench(frames=60, models=None):
    from ..core import skeletal_config
    from ..core.depth import Intrinsics
    from peppertrace.io.pose import PoseEstimator, available_models
    from peppertrace.io.skeletal import SkeletalPipeline
    rows = []
    for size in SIZES:
        imgs = load_frames(frames, size)
        depth = np.full((size[1], size[0]), 2500, np.uint16)
        intr = Intrinsics(0.7 * size[0], 0.7 * size[0], size[0] / 2, size[1] / 2)
        tag = f"{size[0]}x{size[1]}"
        for model in models or available_models():
            cfg = skeletal_config.from_dict({"model": model})
            with PoseEstimator(model, cfg["inference_threads"]) as est:
                threads = est.threads
                mp_t = _time_each(lambda i, f: est.process(f), imgs)
            times = {}
            for crops in (False, True):
                pipe = SkeletalPipeline({**cfg, "hand_crops": crops})
                pipe.reset(30.0)
                tracked = []
                times[crops] = _time_each(lambda i, f: tracked.append(
                    pipe.process(f, i / 30.0, depth, 0.001, intr).tracked), imgs)
                pipe.close()
            pl_t = times[False]
            mp_fps, pl_fps = 1 / np.mean(mp_t), 1 / np.mean(pl_t)
            name = f"skeletal {model} {tag} ({threads} threads)"
            rows += [
                (f"{name} mediapipe_fps", round(mp_fps, 1), "fps", None),
                (f"{name} pipeline_fps", round(pl_fps, 1), "fps",
                 TARGET_FPS.get(model) if size == (1280, 720) else None),
                (f"{name} pipeline/mediapipe", round(pl_fps / mp_fps, 3), "ratio", ">= 0.9"),
                (f"{name} pipeline_latency_p50", round(1000 * np.percentile(pl_t, 50), 1), "ms",
                 None),
                (f"{name} pipeline_latency_p95", round(1000 * np.percentile(pl_t, 95), 1), "ms",
                 "< 45" if model == "full" else None),
                (f"{name} tracked", round(float(np.mean(tracked)), 3), "fraction", None),
                (f"{name} pipeline_with_hand_crops/mediapipe",
                 round(float(np.mean(mp_t) / np.mean(times[True])), 3), "ratio", None),
            ]
    return rows


def _in_child(which, kwargs, module="peppertrace.bench.skeletal", timeout=600):
    """Rows of ``module``'s ``which`` benchmark, run in a fresh Python (see bench_skeletal)."""
    return rows_in_child(module, ["--rows", which, json.dumps(kwargs)], which, timeout)


def main():
    if sys.argv[1:2] == ["--rows"]:
        run = {"pipeline": _pipeline_bench}[sys.argv[2]]
        print_rows(run(**json.loads(sys.argv[3])))
        return 0
    rows = bench_skeletal()
    for name, value, unit, target in rows:
        print(f"{name:60s} {value!s:>8} {unit:8s} {'' if target is None else f'target {target}'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
