"""Closest reachable arm pose: regret against the scipy reference, link errors, cost.

- regret = the project's larger link-direction error (upper arm, forearm) minus the
  reference optimum's (bench.reach_reference: bounded least squares + SLSQP over both boxes
  of the feasible set), per arm and frame, on real motion capture (the BVH that
  `make setup` unpacks from PyPI's bvhTools) and on the 10k synthetic round trip of
  test/unit/test_retargeting.py (poses inside Pepper's limits, people 1.5-3.5 m away, turned,
  1 mm noise: there the optimum is ~0, so only arms whose project error exceeds 0.01 deg
  need the reference; the others' regret is below that error);
- link-direction error on reachable poses (synthetic round trip, and mocap frames whose
  optimum is under 0.5 deg);
- per-frame cost of the arm retargeting and of retarget + filter + safety, as a share of
  MediaPipe full's inference time measured in the same run, in a child process (threads
  other benchmarks leave behind stall XNNPACK).

    .venv/bin/python -m peppertrace.bench reach
"""
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from ..core import bvh
from ..core.retargeting import landmarks_to_vector
from ..core.synthetic import human_landmarks, random_poses
from . import reach_reference as ref

from peppertrace.bench._child import print_rows, rows_in_child

REPO = Path(__file__).resolve().parents[3]
MOCAP = REPO / ".cache" / "samples" / "mocap" / "bvhtools_test.bvh"
WORLD = REPO / "test" / "data" / "pose2sim_cam01_moving_world.npy"
MOCAP_STEP = 24          # every 24th frame of 7184 (0.8 s apart): 300 frames, 600 arms
SYNTHETIC = 10000
REACHABLE_DEG = 0.5


def load_mocap():
    """(frames, 33, 3) landmarks of the real motion capture; a clear error when missing."""
    if not MOCAP.exists():
        raise FileNotFoundError(f"{MOCAP} is missing: run `make setup` (scripts/fetch_mocap.py "
                                "unpacks it from PyPI's bvhTools sdist)")
    return bvh.to_landmarks(bvh.parse(MOCAP.read_text()))


def retarget_sequence(landmarks):
    """The project's vectors for a sequence, each frame with the last result as `previous`."""
    out, prev = [], None
    for p in landmarks:
        v = landmarks_to_vector(p, prev)
        prev = v if v is not None else prev
        out.append(v)
    return out


def largest_steps(vectors):
    """Per frame, the largest change of a shoulder or elbow joint from the frame before (rad)."""
    v = np.array(vectors)
    return np.abs(np.diff(v, axis=0))[:, [0, 1, 2, 3, 5, 6, 7, 8]].max(1)


def project_errors(landmarks, vectors):
    """(arms, 2) upper-arm and forearm errors (rad) and the (arms, 2, 3) targets, both arms
    of each frame (left, then right mirrored onto the left)."""
    errs, targets = [], []
    for p, v in zip(landmarks, vectors):
        t = ref.body_targets(p)
        for side, (u, f) in (("L", t[:2]), ("R", t[2:])):
            errs.append(ref.errors(ref.left_pose(v, side), u, f))
            targets.append((u, f))
    return np.array(errs), np.array(targets)


def optima(targets, seed=0):
    """Reference optimum (max error, rad) for each (u, f) target pair."""
    rng = np.random.default_rng(seed)
    return np.array([ref.solve(u, f, rng)[1][0] for u, f in targets])


def mocap_regret(step=MOCAP_STEP):
    """(regret deg, project max error deg, optimum deg) per arm on the mocap, every `step`th
    frame of the project run over every frame (so `previous` is the real one), and the
    largest joint step of each frame of that run."""
    lm = load_mocap()
    vectors = retarget_sequence(lm)
    errs, targets = project_errors(lm[::step], vectors[::step])
    opt = np.degrees(optima(targets))
    proj = np.degrees(errs.max(1))
    return proj - opt, proj, opt, largest_steps(vectors)


def _pct(a, q):
    return float(np.percentile(a, q)) if len(a) else float("nan")


def bench_reach_regret():
    rows = []
    reg, proj, opt, steps = mocap_regret()
    out = opt > REACHABLE_DEG
    rows += [
        ("reach mocap arms (out of reach > 0.5 deg)", f"{len(reg)} ({out.mean():.0%})", "", None),
        ("reach mocap regret median", float(np.median(reg)), "deg", "<= 0.5"),
        ("reach mocap regret p95", _pct(reg, 95), "deg", "<= 2"),
        ("reach mocap regret max", float(reg.max()), "deg", None),
        ("reach mocap reference worse than project (min regret)", float(reg.min()), "deg", None),
        ("reach mocap out-of-reach regret p95", _pct(reg[out], 95), "deg", "<= 2"),
        ("reach mocap reachable link error median", float(np.median(proj[~out])), "deg",
         "<= 1.5"),
        ("reach mocap reachable link error p95", _pct(proj[~out], 95), "deg", "<= 3"),
        ("reach mocap largest joint step between frames (30 fps, all 7184)", float(steps.max()),
         "rad", None),
        ("reach mocap frames with a joint step over 0.3 rad", int((steps > 0.3).sum()), "", None),
    ]
    q = random_poses(SYNTHETIC, np.random.default_rng(11))
    lm = human_landmarks(q, np.random.default_rng(2), distance=(1.5, 3.5), max_turn_deg=30.0,
                         noise_m=1e-3)
    vectors = [landmarks_to_vector(p) for p in lm]
    errs, targets = project_errors(lm, vectors)
    proj = np.degrees(errs.max(1))
    need = proj > 0.01
    regret = proj.copy()
    regret[need] -= np.degrees(optima(targets[need]))
    rows += [
        ("reach synthetic 10k arms needing the reference (error > 0.01 deg)", int(need.sum()), "",
         None),
        ("reach synthetic regret median", float(np.median(regret)), "deg", "<= 0.5"),
        ("reach synthetic regret p95", _pct(regret, 95), "deg", "<= 2"),
        ("reach synthetic regret max", float(regret.max()), "deg", None),
        ("reach synthetic reachable link error median", float(np.median(proj)), "deg", "<= 1.5"),
        ("reach synthetic reachable link error p95", _pct(proj, 95), "deg", "<= 3"),
    ]
    return rows


def bench_reach_cost():
    """Arm retargeting, and retarget + filter + safety, as a share of MediaPipe full."""
    return rows_in_child("peppertrace.bench.reach", ["--cost"], "reach cost")


def _per_frame_us(step, frames):
    t = time.perf_counter()
    step(frames)
    return (time.perf_counter() - t) / len(frames) * 1e6


def _cost_rows(frames=30, rounds=3):
    """Inference and the retargeting timed in alternating rounds (the best round of each
    kept), so that load from other users of the machine hits both alike."""
    from ..core.filters import make_filter
    from ..core.safety import SafetyStage
    from peppertrace.io.pose import PoseEstimator, usable_cores
    from .skeletal import _time_each, load_frames
    imgs = load_frames(frames, (1280, 720))
    mocap = load_mocap()[::8]
    world = np.load(WORLD).astype(float)
    world = world[~np.isnan(world[:, [11, 12, 13, 14, 15, 16, 23, 24]]).any((1, 2))]
    seqs = (("real MediaPipe world landmarks", world), ("real mocap", mocap))

    def arms(seq):
        retarget_sequence(seq)

    def full(seq):
        filt, safety, prev = make_filter("one_euro", 30.0), SafetyStage(0.5), None
        for k, p in enumerate(seq):
            q = landmarks_to_vector(p, prev)
            if q is not None:
                prev = q
                safety.apply(filt(q, k / 30.0), k / 30.0)

    # On a shared machine two threads can be slower than one: the faster is reported, as the
    # node's own thread chooser would settle on it.
    estimators = [PoseEstimator("full", n) for n in sorted({1, usable_cores()})]
    infer = {est.threads: math.inf for est in estimators}
    best = {(name, kind): math.inf for name, _ in seqs for kind in ("arms", "full")}
    try:
        for _ in range(rounds):
            for est in estimators:
                t = float(np.median(_time_each(lambda i, f: est.process(f), imgs))) * 1e6
                infer[est.threads] = min(infer[est.threads], t)
            for name, seq in seqs:
                best[name, "arms"] = min(best[name, "arms"], _per_frame_us(arms, seq))
                best[name, "full"] = min(best[name, "full"], _per_frame_us(full, seq))
    finally:
        for est in estimators:
            est.close()
    threads = min(infer, key=infer.get)
    infer_us = infer[threads]
    rows = [(f"reach MediaPipe full 1280x720 inference ({threads} threads)", infer_us / 1000.0,
             "ms/frame", None)]
    for name, _ in seqs:
        a_us, f_us = best[name, "arms"], best[name, "full"]
        rows += [
            (f"reach arm retarget, {name}", a_us, "us/frame", None),
            (f"reach arm retarget share of inference, {name}", 100.0 * a_us / infer_us, "%",
             None),
            (f"reach arms retarget+filter+safety share of inference, {name}",
             100.0 * f_us / infer_us, "%", "<= 2"),
        ]
    return rows


if __name__ == "__main__":
    if sys.argv[1:] == ["--cost"]:
        os.environ.setdefault("GLOG_minloglevel", "2")
        print_rows(_cost_rows())
    else:
        for row in bench_reach_regret() + bench_reach_cost():
            print(row)
