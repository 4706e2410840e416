"""MediaPipe alone on the demo's own frames, fed like the camera: what `make demo` compares to.

The demo's figures (the skeletal model's frames per second, image stamp -> command latency)
are only meaningful beside what MediaPipe itself manages on the same machine, the same
frames, at the same input rate, measured right after the run (back to back, so the machine's
other load is about the same). The frames are the clip the video driver played, read and
resampled the same way (a 30 fps camera's frames, scaled to the demo's width). MediaPipe is
its legacy solutions API with its defaults (what a user would write), model as configured.

Fed like the camera: frame k arrives at k / rate; whenever MediaPipe is free it takes the
newest frame that has arrived (older ones are dropped, as the node's one-frame queue does),
and the latency of a frame is the time from its arrival to its landmarks. So `fps` counts
frames through MediaPipe per second of wall time (at most the camera's rate), as the node's
processing_fps does, and `latency_ms_p95` is the floor for the node's image -> command time.
"""
import time

import numpy as np

MODEL_COMPLEXITY = {"lite": 0, "full": 1, "heavy": 2}


def camera_frames_of(video, width=0, rate=30.0, max_frames=None):
    """The colour frames (BGR arrays) the video driver publishes for one pass of `video`."""
    from peppertrace.core.camera_rate import camera_frames
    from peppertrace.io.sources import open_source
    from peppertrace.ros.video_driver import resize_frame
    with open_source(video, max_frames=max_frames) as source:
        return [resize_frame(f, width).bgr for f in camera_frames(source, rate)]


def fed_like_a_camera(process, frames, rate=30.0, seconds=8.0, warmup=10):
    """{fps, latency_ms_p50/p95, inference_ms_mean, frames_done, seconds} of `process(bgr)`
    fed `frames` (looped) at `rate` frames a second for `seconds`."""
    for img in frames[:warmup]:
        process(img)
    start = time.perf_counter()
    last = -1
    latency, work = [], []
    while True:
        now = time.perf_counter() - start
        if now >= seconds:
            break
        k = int(now * rate)          # the newest frame that has arrived
        if k == last:                # caught up: sleep until the next one arrives
            time.sleep(max(0.0, (k + 1) / rate - now))
            continue
        t0 = time.perf_counter()
        process(frames[k % len(frames)])
        done = time.perf_counter()
        work.append(done - t0)
        latency.append(done - start - k / rate)
        last = k
    lat = np.array(latency) * 1000.0
    return {"fps": round(len(latency) / seconds, 2),
            "latency_ms_p50": round(float(np.percentile(lat, 50)), 1) if lat.size else None,
            "latency_ms_p95": round(float(np.percentile(lat, 95)), 1) if lat.size else None,
            "inference_ms_mean": round(1000.0 * float(np.mean(work)), 1) if work else None,
            "frames_done": len(latency), "seconds": seconds, "rate": rate}


def mediapipe_alone(frames, model="full", rate=30.0, seconds=8.0):
    """MediaPipe Pose (solutions API, its defaults, `model`) fed like a camera (see above)."""
    import cv2
    import mediapipe as mp
    with mp.solutions.pose.Pose(model_complexity=MODEL_COMPLEXITY[model]) as pose:
        result = fed_like_a_camera(
            lambda bgr: pose.process(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)), frames, rate,
            seconds)
    result["model"] = model
    return result


def targets(demo_fps, demo_p95, alone, fps_ratio=0.9, latency_margin_ms=35.0):
    """The demo against MediaPipe alone: the figures, the targets and MET/MISSED."""
    out = {"demo_fps": demo_fps, "mediapipe_alone_fps": alone.get("fps"),
           "fps_ratio": None, "fps_ratio_target": f">= {fps_ratio:g}",
           "demo_latency_ms_p95": demo_p95,
           "mediapipe_alone_latency_ms_p95": alone.get("latency_ms_p95"),
           "latency_p95_target_ms": None}
    if demo_fps and alone.get("fps"):
        out["fps_ratio"] = round(demo_fps / alone["fps"], 3)
        out["fps_ratio_result"] = "MET" if out["fps_ratio"] >= fps_ratio else "MISSED"
    if demo_p95 is not None and alone.get("latency_ms_p95") is not None:
        limit = alone["latency_ms_p95"] + latency_margin_ms
        out["latency_p95_target_ms"] = f"<= {limit:.1f} (MediaPipe alone + {latency_margin_ms:g})"
        out["latency_p95_result"] = "MET" if demo_p95 <= limit else "MISSED"
    return out
