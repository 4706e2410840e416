"""Where the skeletal model's time per frame goes, stage by stage, and how much of it is not
inference (the node's status and `make bench` report these).

Stages, in seconds per frame (the node measures them, this only keeps and sums them):
transport (camera stamp -> our callback: the same clock only), receive (CPU of the threads
receiving the colour and depth messages: socket, buffers, deserialising), wait (callback ->
worker: queueing, no work), decode (the message's pixels as arrays: views), convert (colours
for MediaPipe), inference (MediaPipe), hands (the hand landmark model on the wrist crops: a
second model, reported beside inference), lift (its landmarks to 3D points), arms (retargeting,
filter, safety), rest (the pipeline's own bookkeeping), publish (CPU time of sending events
and commands), feed (CPU time of drawing, encoding and publishing the skeleton image, charged
to the next frame processed) and frame (callback -> done). CPU time rather than wall time
where another thread does the work: on a busy machine its wall time is mostly waiting.

Overhead is the work done for a frame outside inference: every stage but transport, wait,
inference, hands and frame. Target: under 10% of inference.
"""
import threading
from collections import deque

import numpy as np

STAGES = ("transport", "receive", "wait", "decode", "convert", "inference", "hands", "lift",
          "arms", "rest", "publish", "feed", "frame")
NOT_OVERHEAD = ("transport", "wait", "inference", "hands", "frame")
OVERHEAD = tuple(s for s in STAGES if s not in NOT_OVERHEAD)
OVERHEAD_TARGET = 0.10


class StageTimes:
    """The latest frames' stage times, and running totals for the change over a run."""

    def __init__(self, frames=300):
        self.recent = deque(maxlen=frames)   # one STAGES tuple per frame
        self.totals = dict.fromkeys(STAGES, 0.0)
        self.frames = 0
        self._feed_pending = 0.0
        self._lock = threading.Lock()

    def feed(self, seconds):
        """A feed image took ``seconds`` (another thread): the next frame is charged."""
        with self._lock:
            self._feed_pending += seconds

    def frame(self, **seconds):
        """One processed frame's stages (names of STAGES; a missing one is 0)."""
        unknown = set(seconds) - set(STAGES)
        if unknown:
            raise ValueError(f"unknown stage(s) {sorted(unknown)}: stages are {STAGES}")
        with self._lock:
            seconds["feed"] = seconds.get("feed", 0.0) + self._feed_pending
            self._feed_pending = 0.0
        row = tuple(float(seconds.get(s, 0.0)) for s in STAGES)
        self.recent.append(row)
        for s, v in zip(STAGES, row):
            self.totals[s] += v
        self.frames += 1

    def timing_ms(self):
        """Per stage {p50, p95, mean} in ms over the latest frames, or None before any."""
        if not self.recent:
            return None
        t = np.array(self.recent) * 1000.0
        p = np.percentile(t, [50, 95], axis=0)
        m = t.mean(axis=0)
        return {name: {"p50": round(float(p[0, i]), 2), "p95": round(float(p[1, i]), 2),
                       "mean": round(float(m[i]), 2)} for i, name in enumerate(STAGES)}

    def overhead(self):
        """Over the latest frames: mean ms per overhead stage, their sum, the mean inference,
        and the sum's share of it (None before any frame or without inference)."""
        if not self.recent:
            return None
        return overhead_share({s: float(np.mean([r[STAGES.index(s)] for r in self.recent]))
                               for s in STAGES})


def overhead_share(mean_s):
    """{stage: mean seconds} -> {"stages_ms", "outside_inference_ms", "inference_ms",
    "share", "target"}; share None when no inference time was measured."""
    outside = sum(mean_s.get(s, 0.0) for s in OVERHEAD)
    inference = mean_s.get("inference", 0.0)
    return {"stages_ms": {s: round(1000.0 * mean_s.get(s, 0.0), 3) for s in OVERHEAD},
            "outside_inference_ms": round(1000.0 * outside, 3),
            "inference_ms": round(1000.0 * inference, 3),
            "share": round(outside / inference, 4) if inference > 0 else None,
            "target": OVERHEAD_TARGET}
