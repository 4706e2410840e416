"""`peppertrace offline INPUT --out DIR [--filter NAME]`: the skeletal model without ROS.

Runs the node's own pipeline (peppertrace.io.skeletal) over a RealSense recording, a video file
or an image folder, frame by frame (none dropped), and writes into DIR:

- angles.csv: ``t,tracked,left_tracked,right_tracked,`` then the imitated joints
  (IMITATED_JOINTS: the ten arm joints, then HeadYaw, HeadPitch, LHand, RHand) per input
  frame; ``t`` in seconds from the first frame; ``tracked`` is either arm; each arm is
  tracked on its own, and a part not tracked holds its last command (the rest posture
  before its first; the whole row is empty before any part is tracked);
- trajectory.bag: per tracked part its controller topic (arms, head, hands) and the joint
  angles topic, stamped at the frame's time (start of the run + t), for replay: the
  messages the node would send for these frames (ros/messages.py builds both, with the
  node's speed-aware time_from_start);
- angles.png: the ten joints over time against Pepper's limits (shaded), untracked gaps
  left blank;
- summary.json: frames, tracked_frames (either arm), per_arm (each arm's imitated share of
  the frames against MediaPipe's own share of frames with that arm's shoulder, elbow and
  wrist visible, and their ratio), tracked_frames_per_part, fps (processing speed), mode (depth or world),
  clamped, speed_limited and refused counts, what ran, and ``reader``: how the input was read
  (e.g. an old RealSense .bag "read with rosbag", a .db3 "read by pyrealsense2").

A plain ROS 1 bag (not a RealSense recording) plays when ``--color-topic`` and
``--depth-topic`` name its colour and aligned depth sensor_msgs/Image topics.

Exit status: 0 on success (also when nobody is in the video: a warning, all-untracked
output), 2 for a missing or unreadable input or a bad configuration.
"""
import csv
import json
import sys
import time
from pathlib import Path

import numpy as np

from peppertrace.core import skeletal_config
from peppertrace.core.camera_session import FrameStats, resolve_intrinsics
from peppertrace.core.config import ConfigError, check_config
from peppertrace.core.imitation import ARM_GROUPS, GROUP_NAMES
from peppertrace.core.pepper import ARM_JOINTS, IMITATED_JOINTS
from peppertrace.io.angle_plot import plot_joint_angles
from peppertrace.paths import config_dir

DEFAULT_CONFIG = config_dir() / "skeletal_model.yaml"


class OfflineError(Exception):
    """An input or option that cannot be used; the message says what to do."""


def add_parser(subparsers):
    p = subparsers.add_parser(
        "offline", help="turn a recording or video into Pepper arm angles, without ROS",
        description=__doc__.split("\n\n")[0] + " Writes angles.csv, trajectory.bag, angles.png "
                    "and summary.json into --out.")
    p.add_argument("input", help="RealSense .bag/.db3, a video (.mp4 .avi .mov ...), a folder "
                                 "of images, or a ROS 1 .bag with --color-topic/--depth-topic")
    p.add_argument("--out", required=True, help="output folder (created if missing)")
    p.add_argument("--filter", help="filter on the angles (default: the config's)")
    p.add_argument("--model", choices=skeletal_config.MODELS,
                   help="MediaPipe model (default: the config's)")
    p.add_argument("--config", default=str(DEFAULT_CONFIG),
                   help="skeletal model configuration (default: %(default)s)")
    p.add_argument("--max-frames", type=int, help="stop after this many frames")
    p.add_argument("--fps", type=float, help="frame rate of an image folder (default 15)")
    p.add_argument("--color-topic", help="a plain ROS 1 bag's colour sensor_msgs/Image topic "
                                         "(not needed for RealSense recordings)")
    p.add_argument("--depth-topic", help="its depth topic, aligned to colour (16UC1 mm or "
                                         "32FC1 m)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)
    return p


def run(args):
    """The command's body; returns the exit status."""
    try:
        summary = process(args.input, args.out, filter_name=args.filter, model=args.model,
                          config=args.config, max_frames=args.max_frames, fps=args.fps,
                          progress=not args.quiet, color_topic=args.color_topic,
                          depth_topic=args.depth_topic)
    except (OfflineError, ConfigError) as exc:
        print(f"peppertrace offline: error: {exc}", file=sys.stderr)
        return 2
    if summary["tracked_frames"] == 0:
        print(f"peppertrace offline: warning: no person tracked in {args.input} "
              f"({summary['frames']} frames): the outputs hold no angles. Is a person's upper "
              f"body (shoulders, elbows, wrists, hips) in view?", file=sys.stderr)
    else:
        arms = "; ".join(f"{arm.replace('_', ' ')} imitated {v['imitated_share']:.0%} of "
                         f"the frames, MediaPipe saw it in {v['mediapipe_visible_share']:.0%}"
                         for arm, v in summary["per_arm"].items())
        print(f"peppertrace offline: {summary['tracked_frames']}/{summary['frames']} frames "
              f"tracked ({arms}; {summary['mode']} mode, {summary['fps']:.1f} fps); wrote "
              f"{args.out}", file=sys.stderr)
    return 0


class _Progress:
    def __init__(self, total, enabled):
        self.total, self.enabled = total, enabled
        self.start = self.last = time.monotonic()

    def update(self, n, final=False):
        now = time.monotonic()
        if not self.enabled or (now - self.last < 0.5 and not final):
            return
        self.last = now
        rate = n / max(now - self.start, 1e-9)
        if self.total:
            frac = min(n / self.total, 1.0)
            bar = "#" * int(30 * frac)
            text = f"\r[{bar:<30}] {n}/{self.total} frames, {rate:.1f} fps"
        else:
            text = f"\r{n} frames, {rate:.1f} fps"
        sys.stderr.write(text + ("\n" if final else ""))
        sys.stderr.flush()


def process(input_path, out_dir, filter_name=None, model=None, config=None, max_frames=None,
            fps=None, progress=False, color_topic=None, depth_topic=None):
    """Run the pipeline over ``input_path`` and write the outputs; returns the summary."""
    from peppertrace.io.skeletal import SkeletalPipeline, visible_arms
    from peppertrace.io.sources import SourceError
    from peppertrace.ros.realsense_bag import open_recording

    cfg = skeletal_config.load(config or DEFAULT_CONFIG)
    overrides = {k: v for k, v in (("filter", filter_name), ("model", model)) if v}
    cfg = check_config({**cfg, **overrides}, skeletal_config.SCHEMA, source="command line")
    try:
        source = open_recording(input_path, fps=fps, max_frames=max_frames,
                                color_topic=color_topic, depth_topic=depth_topic)
    except SourceError as exc:
        raise OfflineError(str(exc)) from exc
    print(f"peppertrace offline: reading {source.describe()}", file=sys.stderr)
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OfflineError(f"cannot create the output folder {out}: {exc.strerror}") from exc
    try:
        pipeline = SkeletalPipeline(cfg)
    except ValueError as exc:
        raise OfflineError(str(exc)) from exc
    pipeline.reset(source.fps)
    total = source.frame_count
    if max_frames is not None and total:
        total = min(total, max_frames)
    bar = _Progress(total, progress)
    rows = []
    base = time.time()
    started = time.monotonic()
    mode = "depth" if source.has_depth else "world"
    problems = set()
    with source:
        bag = BagWriter(out / "trajectory.bag", cfg, base)
        try:
            for n, frame in enumerate(source, 1):
                intr = None
                if frame.depth is not None:
                    intr = frame_intrinsics(cfg, frame)
                res = pipeline.process(frame.bgr, frame.t, frame.depth, frame.depth_scale, intr)
                if res.problem:
                    problems.add(res.problem)
                rows.append((frame.t, res.command, res.groups,
                             visible_arms(res, cfg["min_visibility"])))
                bag.frame(frame.t, res.command, res.groups)
                bar.update(n)
        except SourceError as exc:
            raise OfflineError(str(exc)) from exc
        finally:
            bag.close()
            pipeline.close()
    bar.update(len(rows), final=True)
    elapsed = time.monotonic() - started
    if not rows:
        raise OfflineError(f"{input_path}: no frame could be read: is the file damaged?")
    _write_csv(out / "angles.csv", rows)
    _write_plot(out / "angles.png", rows, str(input_path))
    counts = pipeline.counts
    summary = {
        "input": str(input_path), "source": source.kind, "source_fps": source.fps,
        "reader": source.describe(),
        "frames": len(rows), "tracked_frames": sum(_either_arm(r[2]) for r in rows),
        "per_arm": per_arm_shares(rows),
        "tracked_frames_per_part": {g: sum(bool(r[2][g]) for r in rows) for g in GROUP_NAMES},
        "fps": len(rows) / elapsed if elapsed > 0 else None, "mode": mode,
        "clamped": counts["clamped"], "speed_limited": counts["speed_limited"],
        "refused": counts["refused"], "filter": pipeline.filter_name, "model": cfg["model"],
        "depth_problems": sorted(problems),
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def frame_intrinsics(cfg, frame):
    """The recording's own intrinsics, else the config's for the frame's size (as the node)."""
    h, w = frame.bgr.shape[:2]
    return resolve_intrinsics(w, h, cfg["camera_intrinsics"],
                              (cfg["image_width"], cfg["image_height"]), frame.intrinsics)[0]


def _either_arm(groups):
    return any(groups[g] for g in ARM_GROUPS)


def per_arm_shares(rows):
    """Per arm: the share of frames it was imitated in, MediaPipe's own share of frames with
    its shoulder, elbow and wrist visible, and imitated / visible (None when never visible)."""
    n = max(len(rows), 1)
    out = {}
    for arm in ARM_GROUPS:
        imitated = sum(bool(r[2][arm]) for r in rows) / n
        visible = sum(bool(r[3][arm]) for r in rows) / n
        out[arm] = {"imitated_share": imitated, "mediapipe_visible_share": visible,
                    "ratio": imitated / visible if visible else None}
    return out


def _write_csv(path, rows):
    held = None
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", "tracked", "left_tracked", "right_tracked", *IMITATED_JOINTS])
        for t, command, groups, _ in rows:
            if command is not None:
                held = command
            values = [""] * len(IMITATED_JOINTS) if held is None else [f"{v:.6f}" for v in held]
            w.writerow([f"{t:.6f}", int(_either_arm(groups)), int(groups["left_arm"]),
                        int(groups["right_arm"]), *values])


def _write_plot(path, rows, title):
    t = np.array([r[0] for r in rows])
    # The arms (the figure's ten panels); an arm's gaps are the frames it was not tracked in.
    q = np.full((len(rows), len(ARM_JOINTS)), np.nan)
    for i, (_, command, groups, _) in enumerate(rows):
        if command is not None:
            for k, arm in enumerate(ARM_GROUPS):
                if groups[arm]:
                    q[i, 5 * k:5 * k + 5] = command[5 * k:5 * k + 5]
    plot_joint_angles(path, t, q, f"Pepper arm commands from {Path(title).name} (green: joint "
                                  f"limits, gaps: no person tracked)")


class BagWriter:
    """The node's output topics into a rosbag: per tracked frame its tracked parts' commands
    and the joint angles.

    Every frame's time goes into the frame rate, as the camera's stamps do in the node, and
    the messages are the node's own (ros/messages.py): the same time_from_start rule.
    """

    def __init__(self, path, cfg, base):
        import rosbag
        import rospy

        from peppertrace.ros.messages import ArmCommandMessages
        self.rospy = rospy
        self.base = base
        self.rate = FrameStats()
        self.output = ArmCommandMessages(cfg)
        self.bag = rosbag.Bag(str(path), "w")

    def frame(self, t, command, groups=None):
        """One frame at `t` s from the start; `command` None when untracked; `groups` the
        tracked parts ({group: bool}; None: a ten-angle command for both arms)."""
        stamp = self.rospy.Time.from_sec(self.base + t)
        self.rate.stamp(stamp.to_sec())
        if command is None:
            return
        sent = None if groups is None else [g for g, on in groups.items() if on]
        for topic, msg in self.output.messages(command, stamp, self.rate.frame_rate(), sent):
            self.bag.write(topic, msg, stamp)

    def close(self):
        self.bag.close()


def main(argv=None):
    import argparse
    parser = argparse.ArgumentParser(prog="peppertrace")
    add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
