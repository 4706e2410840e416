"""The skeletal model's camera rules without ROS (core.camera_session, core.command_timing)."""
import numpy as np
import pytest

from peppertrace.core.camera_session import (CameraWatch, DepthModeChooser, FrameStats,
                                             resolve_intrinsics)
from peppertrace.core.command_timing import CommandTiming
from peppertrace.core.depth import Intrinsics
from peppertrace.core.pepper import MAX_VELOCITY_VECTOR, REST_VECTOR

K = [[600.0, 0, 320.0], [0, 600.0, 240.0], [0, 0, 1]]


def test_a_plain_video_goes_to_world_mode_after_a_few_frames():
    m = DepthModeChooser(wait_s=1.0)
    alone = [m.color(0.1 * k) for k in range(8)]
    assert alone == [False] * 5 + [True] * 3   # six colour frames without any depth


def test_depth_keeps_frames_paired_and_a_stopped_depth_gets_wait_s_to_return():
    m = DepthModeChooser(wait_s=1.0)
    for k in range(16):
        m.depth(0.125 * k)
        assert m.color(0.125 * k) is False
    # depth stops at 1.875 s: colour frames wait until 1.0 s have passed without it
    assert [m.color(1.875 + 0.125 * k) for k in range(1, 11)] == [False] * 7 + [True] * 3


def test_a_gap_in_the_colour_stream_starts_over():
    m = DepthModeChooser(wait_s=1.0)
    for k in range(10):
        m.color(0.1 * k)
    assert m.color(5.0) is False   # a new stream: its depth gets its chance again
    assert m.use("depth") and not m.use("depth") and m.use("world")


def test_camera_lost_and_back_once_each_and_the_person_is_forgotten():
    w = CameraWatch(timeout_s=2.0, color_topic="/cam")
    assert w.camera(True) is None                     # first frames: nothing to report
    assert w.person_found()[0] == "person_found" and w.person_found() is None
    lost = w.camera(False)
    assert lost == ("camera_lost", "camera lost: no images on /cam for 2.0 s", "WARN")
    assert w.camera(False) is None and w.person is None
    assert w.camera(True)[0] == "camera_ok"
    assert w.person_lost(pose_seen=False)[1].startswith("person lost (nobody in view)")
    assert w.person_lost(pose_seen=True) is None


def test_stale_frames_are_those_older_than_the_timeout_once_the_camera_is_lost():
    w = CameraWatch(timeout_s=2.0, color_topic="/cam")
    assert not w.stale(arrived=0.0, now=10.0)         # camera not lost: never stale
    w.camera(False)
    assert w.stale(arrived=0.0, now=2.5) and not w.stale(arrived=1.0, now=2.5)
    assert w.silent(None, 5.0) is None and w.silent(3.0, 5.0) and not w.silent(2.0, 5.0)


def test_frame_stats_rate_and_reports():
    s = FrameStats()
    assert s.frame_rate() is None
    for k in range(10):
        s.stamp(100.0 + k / 30.0)
    s.stamp(0.0)                                      # unstamped frames do not count
    assert s.frame_rate() == pytest.approx(30.0)
    assert s.bad_frame("depth_size") and not s.bad_frame("depth_size")
    assert s.counts["bad_frames"] == 2 and s.bad_kinds == {"depth_size": 2}
    assert s.first_time("no_frames") and not s.first_time("no_frames")
    assert s.processing_rate(now=1.0, enabled=True) is None
    s.done_at.extend([0.0, 0.1, 0.2])
    assert s.processing_rate(now=0.3, enabled=True) == pytest.approx(10.0)
    assert s.processing_rate(now=0.3, enabled=False) is None


def test_intrinsics_from_the_camera_first_then_the_config_scaled_to_the_frame():
    own = Intrinsics(500.0, 500.0, 160.0, 120.0)
    assert resolve_intrinsics(320, 240, K, (640, 480), own) == (own, "camera")
    scaled, source = resolve_intrinsics(640, 480, K, (640, 480), own, (320, 240))
    assert source == "camera" and scaled.fx == pytest.approx(1000.0)
    base, source = resolve_intrinsics(640, 480, K, (640, 480))
    assert source == "config" and base.cx == pytest.approx(320.0)
    half, source = resolve_intrinsics(320, 240, K, (640, 480))
    assert source == "config scaled" and half.fx == pytest.approx(300.0)


def test_command_timing_is_a_frame_period_or_what_the_move_needs():
    timing = CommandTiming(speed_fraction=0.5)
    assert timing.time_from_start(REST_VECTOR, rate_hz=30.0) == pytest.approx(1 / 30)
    far = REST_VECTOR + 0.5
    need = float(np.max(0.5 / (MAX_VELOCITY_VECTOR * 0.5)))
    assert timing.time_from_start(far, rate_hz=30.0) == pytest.approx(max(need, 1 / 30))
    assert timing.time_from_start(far + np.nan, rate_hz=30.0) is None   # never sent
    assert timing.time_from_start(far, rate_hz=30.0) == pytest.approx(1 / 30)
    assert CommandTiming(0.5, command_time_s=0.2).time_from_start(far, 30.0) == 0.2
