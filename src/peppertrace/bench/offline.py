"""Offline conversion speed: `peppertrace offline` on the sample video of a real person."""
import json
import tempfile
import time
from pathlib import Path

from peppertrace.paths import SOURCE_ROOT

VIDEO = SOURCE_ROOT / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"


def bench_offline(video=VIDEO):
    from peppertrace.apps.cli import build_parser

    if not Path(video).exists():
        return [("offline: sample video", "missing: run make setup", "", None)]
    with tempfile.TemporaryDirectory() as out:
        args = build_parser().parse_args(["offline", str(video), "--out", out, "--quiet"])
        start = time.monotonic()
        code = args.func(args)
        wall = time.monotonic() - start
        summary = json.loads((Path(out) / "summary.json").read_text())
    if code != 0:
        return [("offline: conversion", f"failed with exit code {code}", "", None)]
    frames = summary["frames"]
    import cv2

    cap = cv2.VideoCapture(str(video))
    video_fps = cap.get(cv2.CAP_PROP_FPS) or 30.0
    cap.release()
    return [
        ("offline: frames converted (cam01.mp4)", frames, "frames", None),
        ("offline: conversion speed (whole command)", frames / wall, "fps", None),
        ("offline: speed / video's own rate", (frames / wall) / video_fps, "x real time", None),
        ("offline: tracked share", summary["tracked_frames"] / max(frames, 1), "", ">= 0.9"),
    ]
