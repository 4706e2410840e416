"""Per-frame cost of imitating the arms, the head and the hands, as a share of MediaPipe full.

Issue 16's target: retarget + filter + safety for arms, head and hands <= 2% of MediaPipe
full's inference time per frame, on the same machine, in the same run. The pipeline is
core.imitation.ImitationPipeline.step with every part on (`imitate: {arms, head, hands}`),
the skeletal model's default filter (config/skeletal_model.yaml) and speed fraction, on real
MediaPipe output: the 100 recorded frames of the Pose2Sim sample (test/data
pose2sim_cam01_moving_{world,visibility}.npy, 60 fps). MediaPipe full runs on the same
sample video letterboxed to 1280x720 (one and all usable threads; the faster is the
reference, as the node's thread chooser settles on it).

Each part is also timed alone, fed the inputs it got inside the pipeline (recorded in one
pass): arms retarget (arms_in_view, hold_hidden_arms, PepperRetargeter), filter (arms and
head/hands instances), safety (core.safety.SafetyStage and imitation.ExtraSafety), head
(core.head.head_angles) and hands (imitation.PoseHands: both hands' openness). "glue" is the
pipeline's total less those parts (its own bookkeeping).

Rounds alternate inference and the pipeline and the best round of each is kept, so that the
load of other users of the machine hits both alike; the 1-minute load average is printed
beside them. It runs in a child process (threads other benchmarks leave behind stall
XNNPACK).

    .venv/bin/python -m peppertrace.bench part_cost
"""
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from peppertrace.bench._child import print_rows, rows_in_child

REPO = Path(__file__).resolve().parents[3]
DATA = REPO / "test" / "data"
RATE_HZ = 60.0
TARGET = "<= 2"
PARTS = ("arms retarget", "filter", "safety", "head", "hands")


def load_recorded():
    """(points (frames, 33, 3), visibility (frames, 33)) of real MediaPipe output, float."""
    world = np.load(DATA / "pose2sim_cam01_moving_world.npy").astype(float)
    vis = np.load(DATA / "pose2sim_cam01_moving_visibility.npy").astype(float)
    return world, vis


def _pipeline_settings():
    from ..core import skeletal_config
    cfg = skeletal_config.load(REPO / "config" / "skeletal_model.yaml")
    return cfg["filter"], dict(cfg.get("filter_params") or {}), cfg["speed_fraction"]


class _Tap:
    """Forwards to a filter (call) or safety stage (apply) and records what it was given."""

    def __init__(self, inner, method):
        self.inner, self.method, self.seen = inner, method, []

    def __call__(self, vector, t):
        self.seen.append((np.array(vector, dtype=float), t))
        return self.inner(vector, t)

    def apply(self, vector, t):
        self.seen.append((np.array(vector, dtype=float), t))
        return self.inner.apply(vector, t)

    def __getattr__(self, name):
        return getattr(self.inner, name)


def make_pipeline():
    from ..core.imitation import ImitationPipeline
    name, params, fraction = _pipeline_settings()
    return ImitationPipeline(name, RATE_HZ, params, fraction,
                             imitate={"arms": True, "head": True, "hands": True})


def record_inputs(points, vis):
    """What the filters and safety stages of a pipeline got per frame, in one pass."""
    pipe = make_pipeline()
    pipe.step(points[0], 0.0, vis[0])   # builds the filters as a stream does
    pipe.reset()
    taps = {"arm_filter": _Tap(pipe.arms.filter, "call"),
            "extra_filter": _Tap(pipe.extra_filter, "call"),
            "arm_safety": _Tap(pipe.arms.safety, "apply"),
            "extra_safety": _Tap(pipe.extra_safety, "apply")}
    pipe.arms.filter, pipe.extra_filter = taps["arm_filter"], taps["extra_filter"]
    pipe.arms.safety, pipe.extra_safety = taps["arm_safety"], taps["extra_safety"]
    for k, (p, v) in enumerate(zip(points, vis)):
        pipe.step(p, k / RATE_HZ, v)
    return {k: tap.seen for k, tap in taps.items()}


def part_runs(points, vis):
    """{part: fn()} each running one part over the whole recording from a fresh state."""
    from ..core.filters import SwitchableFilter
    from ..core.head import head_angles
    from ..core.imitation import ExtraSafety, PoseHands, arms_in_view, hold_hidden_arms
    from ..core.retargeting import PepperRetargeter
    from ..core.safety import SafetyStage
    name, params, fraction = _pipeline_settings()
    seen = record_inputs(points, vis)
    times = [k / RATE_HZ for k in range(len(points))]

    pipe = make_pipeline()

    def total():
        pipe.reset()    # a new demonstration: fresh filters, safety and holds
        for p, t, v in zip(points, times, vis):
            pipe.step(p, t, v)

    def retarget():
        r = PepperRetargeter()
        for p in points:
            view = arms_in_view(p)
            r.to_vector(hold_hidden_arms(p, view) if any(view.values()) else None)

    def filters():
        arm = SwitchableFilter(name, RATE_HZ, params)
        extra = SwitchableFilter(name, RATE_HZ, params, size=4)
        for x, t in seen["arm_filter"]:
            arm(x, t)
        for x, t in seen["extra_filter"]:
            extra(x, t)

    def safety():
        arm, extra = SafetyStage(fraction), ExtraSafety(fraction)
        for x, t in seen["arm_safety"]:
            arm.apply(x, t)
        for x, t in seen["extra_safety"]:
            extra.apply(x, t)

    def head():
        for p, v in zip(points, vis):
            head_angles(p, v)

    def hands():
        both = PoseHands()
        for p, v in zip(points, vis):
            both(p, v)

    return {"total": total, "arms retarget": retarget, "filter": filters, "safety": safety,
            "head": head, "hands": hands}


def _per_frame_us(fn, frames):
    t = time.perf_counter()
    fn()
    return (time.perf_counter() - t) / frames * 1e6


def time_parts(points, vis, rounds=5, repeat=3):
    """{part: best per-frame us} over `rounds` rounds of `repeat` passes each."""
    runs = part_runs(points, vis)
    best = {k: math.inf for k in runs}
    for _ in range(rounds):
        for k, fn in runs.items():
            for _ in range(repeat):
                best[k] = min(best[k], _per_frame_us(fn, len(points)))
    return best


def rows_from(best, infer_us, threads, load):
    rows = [("part-cost machine load average (1 min)", load, "", None),
            (f"part-cost MediaPipe full 1280x720 inference ({threads} threads)",
             infer_us / 1000.0, "ms/frame", None)]
    for part in PARTS:
        rows += [(f"part-cost {part}", best[part], "us/frame", None),
                 (f"part-cost {part} share of inference", 100.0 * best[part] / infer_us, "%",
                  None)]
    glue = best["total"] - sum(best[p] for p in PARTS)
    rows += [("part-cost pipeline glue (total less the parts)", glue, "us/frame", None),
             ("part-cost ImitationPipeline.step arms+head+hands", best["total"], "us/frame",
              None),
             ("part-cost retarget+filter+safety arms, head, hands share of inference",
              100.0 * best["total"] / infer_us, "%", TARGET)]
    return rows


def _cost_rows(frames=30, rounds=5):
    from peppertrace.io.pose import PoseEstimator, usable_cores
    from .skeletal import _time_each, load_frames
    imgs = load_frames(frames, (1280, 720))
    points, vis = load_recorded()
    runs = part_runs(points, vis)
    estimators = [PoseEstimator("full", n) for n in sorted({1, usable_cores()})]
    infer = {est.threads: math.inf for est in estimators}
    best = {k: math.inf for k in runs}
    try:
        for _ in range(rounds):
            for est in estimators:
                t = float(np.median(_time_each(lambda i, f: est.process(f), imgs))) * 1e6
                infer[est.threads] = min(infer[est.threads], t)
            for k, fn in runs.items():
                for _ in range(3):
                    best[k] = min(best[k], _per_frame_us(fn, len(points)))
    finally:
        for est in estimators:
            est.close()
    threads = min(infer, key=infer.get)
    return rows_from(best, infer[threads], threads, os.getloadavg()[0])


def bench_part_cost():
    """The rows, measured in a fresh child process."""
    return rows_in_child("peppertrace.bench.part_cost", ["--cost"], "part cost")


if __name__ == "__main__":
    if sys.argv[1:] == ["--cost"]:
        os.environ.setdefault("GLOG_minloglevel", "2")
        print_rows(_cost_rows())
    elif sys.argv[1:] == ["--parts"]:
        # The pipeline alone, without MediaPipe: for profiling.
        for k, v in time_parts(*load_recorded()).items():
            print(f"{k:>14}: {v:8.1f} us/frame")
    else:
        from .__main__ import print_rows
        print_rows(bench_part_cost())
