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

MediaPipe alone and both pipelines (each with its own graph) run over the frames one after
the other, for three rounds; the ratios are the median of the rounds' (each round's is
printed), so that a stretch of load on the machine does not decide them.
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


def _time_rounds(fn, names, frames, rounds, warmup=5):
    """{name: one array of per-frame seconds per round} of ``fn(name, i, frame)``: in each
    round, every name runs over all the frames, one name after the other. Single runs of 60
    frames differed by up to 1.5x on the shared 2-core machine (a stretch of another
    process's load falls on one of them). Frame by frame in turn was no fairer: heavy at
    1280x720 came out at 0.87-0.91 in three runs against 0.97-1.0 so, each graph starting
    while the one before it had just run (its XNNPACK threads spin a while after work)."""
    times = {name: [] for name in names}
    for _ in range(rounds):
        for name in names:
            times[name].append(_time_each(lambda i, f: fn(name, i, f), frames, warmup))
    return times


def bench_skeletal(frames=60, models=None, rounds=3):
    """MediaPipe alone against the node's pipeline on the same frames, in a fresh child
    process: threads that other benchmarks left in this one (rospy's) stall XNNPACK's
    two-thread inference and would make the figures meaningless."""
    return _in_child("pipeline", {"frames": frames, "models": models, "rounds": rounds})


def _pipeline_bench(frames=60, models=None, rounds=3):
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
            est = PoseEstimator(model, cfg["inference_threads"])
            threads = est.threads
            pipes = {crops: SkeletalPipeline({**cfg, "hand_crops": crops})
                     for crops in (False, True)}
            tracked = []

            def run(name, i, f):
                if name == "mediapipe":
                    return est.process(f)
                if i == 0:   # each round from the frames' first time again
                    pipes[name].reset(30.0)
                res = pipes[name].process(f, i / 30.0, depth, 0.001, intr)
                if name is False:
                    tracked.append(res.tracked)
            try:
                times = _time_rounds(run, ("mediapipe", False, True), imgs, rounds)
            finally:
                est.close()
                for pipe in pipes.values():
                    pipe.close()
            mean = {k: np.array([np.mean(r) for r in v]) for k, v in times.items()}
            ratios = mean["mediapipe"] / mean[False]
            mp_fps, pl_fps = 1 / np.median(mean["mediapipe"]), 1 / np.median(mean[False])
            pl_t = np.concatenate(times[False])
            name = f"skeletal {model} {tag} ({threads} threads)"
            rounds_text = ", ".join(f"{r:.2f}" for r in ratios)
            rows += [
                (f"{name} mediapipe_fps", round(mp_fps, 1), "fps", None),
                (f"{name} pipeline_fps", round(pl_fps, 1), "fps",
                 TARGET_FPS.get(model) if size == (1280, 720) else None),
                (f"{name} pipeline/mediapipe, median of {rounds} alternated rounds "
                 f"({rounds_text})", round(float(np.median(ratios)), 3), "ratio", ">= 0.9"),
                (f"{name} pipeline_latency_p50", round(1000 * np.percentile(pl_t, 50), 1), "ms",
                 None),
                (f"{name} pipeline_latency_p95", round(1000 * np.percentile(pl_t, 95), 1), "ms",
                 "< 45" if model == "full" else None),
                (f"{name} tracked", round(float(np.mean(tracked)), 3), "fraction", None),
                (f"{name} pipeline_with_hand_crops/mediapipe",
                 round(float(np.median(mean["mediapipe"] / mean[True])), 3), "ratio", None),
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
