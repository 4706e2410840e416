"""Offline conversion speed: `peppertrace offline` on the sample video of a real person, and
on an old RealSense ROS 1 .bag made from it (its frames plus a made depth plane: no RGB-D
recording of a person exists in any package), and its two readers (rosbag, pyrealsense2)."""
import json
import tempfile
import time
from pathlib import Path

from peppertrace.paths import SOURCE_ROOT

VIDEO = SOURCE_ROOT / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"
BAG_FRAMES = 60


def _convert(path, *extra):
    from peppertrace.apps.cli import build_parser

    with tempfile.TemporaryDirectory() as out:
        args = build_parser().parse_args(["offline", str(path), "--out", out, "--quiet", *extra])
        start = time.monotonic()
        code = args.func(args)
        wall = time.monotonic() - start
        summary = json.loads((Path(out) / "summary.json").read_text()) if code == 0 else None
    return code, wall, summary


def bench_offline(video=VIDEO):
    if not Path(video).exists():
        return [("offline: sample video", "missing: run make setup", "", None)]
    code, wall, summary = _convert(video)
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


def bench_offline_realsense_bag(video=VIDEO):
    """The same command on a RealSense .bag (depth mode), LZ4 and bz2, and the two readers
    alone on one LZ4 bag (the rosbag reader aligns depth itself; pyrealsense2 uses rs.align)."""
    if not Path(video).exists():
        return [("offline .bag: sample video", "missing: run make setup", "", None)]
    import cv2
    import numpy as np
    from peppertrace.io.sources import RealSenseSource
    from peppertrace.ros.realsense_bag import open_recording
    from peppertrace.ros.realsense_bag_writer import write_realsense_bag

    cap = cv2.VideoCapture(str(video))
    frames = [cv2.resize(cap.read()[1], (540, 960)) for _ in range(BAG_FRAMES)]
    cap.release()
    # Depth in the depth camera's own image (smaller, other intrinsics), as a D400 records it.
    depth = np.full((480, 270), 2500, np.uint16)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        bags = {}
        reader = "rosbag"      # what open_recording reads every version 2 .bag with
        for compression in ("lz4", "bz2"):
            bag = bags[compression] = Path(tmp) / f"recording_{compression}.bag"
            write_realsense_bag(bag, frames, [depth] * len(frames), fps=30,
                                depth_intrinsics=(270 * 0.7, 270 * 0.7, 135, 240),
                                compression=compression)
            code, wall, summary = _convert(bag)
            if code != 0 or reader not in summary["reader"]:
                rows.append((f"offline .bag ({compression})", f"failed (exit {code}, "
                             f"{summary and summary['reader']})", "", None))
                continue
            rows.append((f"offline .bag ({compression}): conversion speed, {reader} "
                         f"({summary['mode']} mode)", summary["frames"] / wall, "fps", None))
        per_frame = {}
        for reader in ("pyrealsense2", "rosbag"):
            source = (RealSenseSource(bags["lz4"]) if reader == "pyrealsense2"
                      else open_recording(bags["lz4"]))
            start = time.monotonic()
            with source:
                n = sum(1 for _ in source)
            per_frame[reader] = (time.monotonic() - start) / max(n, 1) * 1000
            rows.append((f"offline .bag (lz4): reading, {reader}", per_frame[reader],
                         "ms/frame", None))
        rows.append(("offline .bag: rosbag reader / pyrealsense2 (reading)",
                     per_frame["rosbag"] / per_frame["pyrealsense2"], "x", None))
    return rows
