"""Which frames of a recording a camera at a given rate delivers (core/camera_rate.py)."""
import pytest

from peppertrace.core.camera_rate import camera_frames


def kept(fps, rate, seconds=2.0, start=0.0):
    times = [start + i / fps for i in range(int(round(seconds * fps)))]
    return list(camera_frames(times, rate, time_of=float)), times


def test_a_60_fps_clip_as_a_30_fps_camera_plays_every_other_frame():
    out, times = kept(60, 30)
    assert out == times[::2]
    assert len(out) == 60


def test_a_clip_slower_than_the_camera_keeps_every_frame():
    for fps in (15, 25, 30):
        out, times = kept(fps, 30)
        assert out == times, fps


def test_an_uneven_ratio_keeps_the_camera_rate_and_never_two_frames_in_one_period():
    out, _ = kept(40, 30, seconds=10.0)
    assert len(out) == pytest.approx(300, abs=2)
    gaps = [b - a for a, b in zip(out, out[1:])]
    assert min(gaps) >= 1 / 30 - 1 / 40 * 0.5 and max(gaps) <= 2 / 40 + 1e-9


def test_times_count_from_the_first_frame_and_rate_0_keeps_all():
    out, times = kept(60, 30, start=1234.5)
    assert out == times[::2]
    out, times = kept(60, 0)
    assert out == times
    assert list(camera_frames(times, None, time_of=float)) == times


def test_jittered_stamps_still_give_one_frame_per_tick():
    # A phone's timestamps wobble around 1/60 s: still every other frame, none skipped twice.
    times = [i / 60 + (0.002 if i % 3 == 0 else -0.001) for i in range(120)]
    out = list(camera_frames(times, 30, time_of=float))
    assert 58 <= len(out) <= 62
    assert max(b - a for a, b in zip(out, out[1:])) < 3 / 60
