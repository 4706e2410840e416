"""HeadYaw/HeadPitch against the body, on two calibrated real views of the same head.

Pose2Sim's sample (scripts/fetch_sample.py) films one man with four synchronised, calibrated
cameras; cam01 and cam02 see him from the front. The head's turn on the shoulders is one fact,
so its angles must agree between the two views, though each camera sees head and body from
its own direction (the calibration: about 52 deg apart). A head angle measured against the
camera instead of the body would differ by about that much; test/data/README.md.
"""
import math
import re
from pathlib import Path

import cv2
import numpy as np
import pytest

from peppertrace.core.head import HEAD_PITCH_RANGE, head_angles, head_frame

pytestmark = pytest.mark.slow
ROOT = Path(__file__).resolve().parents[2]
SAMPLE = ROOT / ".cache/samples/pose2sim"
VIEWS = ("cam01", "cam02")
STRIDE = 4  # every 4th of the 100 frames (60 fps): 25 synchronised pairs


def _view_azimuth(cam):
    """Horizontal direction (deg) from the scene toward camera `cam`, from Calib.qca.txt:
    a Qualisys camera looks along its -z, the third row of its rotation."""
    text = (SAMPLE / "calibration/Calib.qca.txt").read_text()
    block = re.search(rf'serial="{cam}".*?<transform (.*?)/>', text, re.S)
    assert block, f"{cam} not in the calibration: run scripts/fetch_sample.py (make setup)"
    kv = dict(re.findall(r'(\w+)="([-\d.e]+)"', block.group(1)))
    return math.degrees(math.atan2(float(kv["r32"]), float(kv["r31"])))


def _camera_yaw(pts, vis):
    """The face's turn in the camera's own axes (x right, z away): the wrong reference."""
    forward = head_frame(pts, vis)[0]
    return math.atan2(forward[0], -forward[2])


@pytest.fixture(scope="module")
def views():
    from peppertrace.io.pose import PoseEstimator
    est = PoseEstimator(model="full", threads=1, static_image_mode=True)
    out = {}
    try:
        for cam in VIEWS:
            cap = cv2.VideoCapture(str(SAMPLE / "videos" / f"{cam}.mp4"))
            frames = []
            for i in range(100):
                ok, img = cap.read()
                assert ok, f"{cam} frame {i} unreadable: run scripts/fetch_sample.py (make setup)"
                if i % STRIDE:
                    continue
                res = est.process(img)
                if res is None or res.world is None:
                    frames.append(None)
                    continue
                pts = np.array(res.world, dtype=float)
                pts[~(res.visibility >= 0.5)] = np.nan
                frames.append((pts, res.visibility))
            cap.release()
            out[cam] = frames
    finally:
        est.close()
    return out


def _pairs(views):
    body, camera = [], []
    for a, b in zip(*(views[c] for c in VIEWS)):
        if a is None or b is None:
            continue
        ha, hb = head_angles(*a), head_angles(*b)
        if ha is None or hb is None:
            continue
        body.append((ha, hb))
        camera.append((_camera_yaw(*a), _camera_yaw(*b)))
    return np.array(body), np.array(camera)


def test_the_two_front_views_really_look_from_different_directions():
    gap = abs(_view_azimuth(VIEWS[0]) - _view_azimuth(VIEWS[1]))
    assert 40.0 < gap < 70.0, f"cam01/cam02 {gap:.0f} deg apart"


def test_head_angles_against_the_body_agree_across_views(views):
    body, camera = _pairs(views)
    # Both views see a face in most frames (cam02 loses it while the man turns his back).
    assert len(body) >= 15, f"only {len(body)} frame pairs with a head in both views"
    yaw_gap = np.degrees(np.abs(body[:, 0, 0] - body[:, 1, 0]))
    pitch_gap = np.degrees(np.abs(body[:, 0, 1] - body[:, 1, 1]))
    cam_gap = np.degrees(np.abs(camera[:, 0] - camera[:, 1]))
    msg = (f"median |yaw cam01 - cam02|: body frame {np.median(yaw_gap):.1f} deg, camera frame "
           f"{np.median(cam_gap):.1f} deg; pitch {np.median(pitch_gap):.1f} deg")
    # MediaPipe's monocular faces differ between views (median ~19 deg here); the camera's
    # own frame differs by the views' angle (MediaPipe's estimate of it: ~42 deg).
    assert np.median(yaw_gap) < 25.0, msg
    assert np.median(cam_gap) > 32.0, msg
    assert np.median(pitch_gap) < 12.0, msg


def test_head_angles_in_range_and_looking_down_a_little(views):
    """The man keeps his head up, looking a little down at the floor in front of him."""
    body, _ = _pairs(views)
    yaw, pitch = body[..., 0].ravel(), body[..., 1].ravel()
    assert np.all(np.abs(yaw) < math.radians(45)), np.degrees(yaw).round(0)
    assert 0.0 < np.median(pitch) < math.radians(30), np.degrees(pitch).round(0)
    lo, hi = HEAD_PITCH_RANGE
    assert np.all((lo <= pitch) & (pitch <= hi)), np.degrees(pitch).round(0)
