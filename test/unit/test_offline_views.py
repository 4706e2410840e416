"""Wrist yaw and head on whole real clips of two calibrated views, through `peppertrace offline`.

Issue 16 item 4 found, on real video of a person with relaxed hands (palms mostly toward the
body), LWristYaw at its limit in 42% of the imitated frames (median +1.74 rad) and RWristYaw in
30%: the palm convention was a quarter turn off. Here the whole Pose2Sim clip (100 frames at
60 fps; scripts/fetch_sample.py) of each front view goes through `peppertrace offline`
(MediaPipe Pose in tracking mode, the retargeting with its wrist hold, the filter and the
safety rule) and the wrist yaws in angles.csv must stay clear of the limits. His hands hang or
swing with the arms, relaxed; none of the frames looked at by eye shows a palm turned forward
or up (test/data/README.md).

The same clips give the head through the whole pipeline: the two views (52 deg apart by the
calibration, test_head_views.py) see one head turn on the shoulders, so HeadYaw and HeadPitch
in the two angles.csv must agree frame by frame.
"""
import argparse
import csv
import math
from pathlib import Path

import numpy as np
import pytest

from peppertrace.apps import offline
from peppertrace.core.pepper import JOINT_LIMITS

pytestmark = pytest.mark.slow
VIDEOS = Path(__file__).resolve().parents[2] / ".cache/samples/pose2sim/videos"
NEAR = math.radians(5.0)  # this close to a limit counts as at it


def _offline(video, out):
    parser = argparse.ArgumentParser()
    offline.add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["offline", str(video), "--out", str(out), "--quiet"])
    assert args.func(args) == 0
    with open(out / "angles.csv") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.fixture(scope="module")
def clips(tmp_path_factory):
    out = {}
    for cam in ("cam01", "cam02"):
        video = VIDEOS / f"{cam}.mp4"
        assert video.exists(), "run 'make setup' (scripts/fetch_sample.py) for the sample videos"
        out[cam] = _offline(video, tmp_path_factory.mktemp(cam))
    return out


def _wrist(head, body, joint):
    flag = head.index("left_tracked" if joint[0] == "L" else "right_tracked")
    k = head.index(joint)
    return np.array([float(r[k]) for r in body if r[flag] == "1"])


def _column(head, body, joint):
    k = head.index(joint)
    return np.array([float(r[k]) if r[k] else np.nan for r in body])


@pytest.mark.parametrize("cam", ["cam01", "cam02"])
def test_relaxed_swinging_hands_keep_the_wrists_off_their_limits(clips, cam):
    head, body = clips[cam]
    for joint in ("LWristYaw", "RWristYaw"):
        yaw = _wrist(head, body, joint)
        assert len(yaw) >= 90, f"{cam} {joint}: only {len(yaw)} frames imitated"
        lo, hi = JOINT_LIMITS[joint]
        at_limit = float(np.mean((yaw < lo + NEAR) | (yaw > hi - NEAR)))
        msg = (f"{cam} {joint}: {at_limit:.0%} of frames at a limit, median "
               f"{math.degrees(np.median(yaw)):.0f} deg, 5..95th percentile "
               f"{np.degrees(np.percentile(yaw, [5, 95])).round(0)} deg")
        # Measured: no frame at a limit, medians -25..+34 deg (a quarter turn off: 50..100%).
        assert at_limit <= 0.05, msg
        assert abs(np.median(yaw)) < math.radians(45), msg
        assert np.percentile(np.abs(yaw), 90) < hi - math.radians(15), msg


def test_head_through_the_pipeline_agrees_across_views(clips):
    (h1, b1), (h2, b2) = clips["cam01"], clips["cam02"]
    assert len(b1) == len(b2) == 100
    for joint, most in (("HeadYaw", 20.0), ("HeadPitch", 12.0)):
        a, b = _column(h1, b1, joint), _column(h2, b2, joint)
        both = np.isfinite(a) & np.isfinite(b)
        assert both.sum() >= 80, f"{joint}: only {both.sum()} frames with a head in both views"
        gap = np.degrees(np.median(np.abs(a[both] - b[both])))
        # Measured: HeadYaw 10.7 deg, HeadPitch 6.2 deg (measured against the camera instead
        # of the body, HeadYaw differs by about the views' angle as MediaPipe sees it).
        assert gap < most, f"{joint}: median |cam01 - cam02| {gap:.1f} deg"
