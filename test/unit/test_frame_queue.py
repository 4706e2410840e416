"""core.frame_queue.FrameQueue: the frames waiting for the skeletal model's worker."""
import pytest

from peppertrace.core.frame_queue import FrameQueue, ends_before_next_frame, wait_allowance


def test_one_slow_frame_is_absorbed_without_a_drop():
    """The worker is busy while two frames arrive: both wait, the oldest is taken first."""
    q = FrameQueue(2)
    assert q.put("a") is None and q.put("b") is None
    assert q.take() == "a" and q.take() == "b" and q.take() is None


def test_a_worker_that_falls_behind_drops_the_oldest():
    q = FrameQueue(2)
    dropped = [q.put(f) for f in "abcde"]
    assert dropped == [None, None, "a", "b", "c"]
    assert len(q) == 2 and q.take() == "d"


def test_depth_one_is_the_newest_frame_slot():
    q = FrameQueue(1)
    assert q.put("a") is None and q.put("b") == "a" and q.take() == "b"


def test_clear_forgets_without_dropping():
    q = FrameQueue(3)
    for f in "ab":
        q.put(f)
    assert q.clear() == 2 and len(q) == 0 and q.take() is None


def test_a_queue_without_room_is_refused():
    with pytest.raises(ValueError, match="room for one frame"):
        FrameQueue(0)


def test_a_frame_that_waited_over_a_period_is_skipped_only_for_a_newer_one():
    """After one slow frame the next has waited less than a period: it is done. Behind a
    worker that stays slow the older frame has waited longer: the newest is taken instead."""
    q = FrameQueue(2)
    q.put(("a", 0.000))
    q.put(("b", 0.033))
    assert q.take_fresh(0.030, 0.033) == (("a", 0.000), 0)     # waited 30 ms: done
    q.put(("c", 0.066))
    assert q.take_fresh(0.120, 0.033) == (("c", 0.066), 1)     # b waited 87 ms: skipped
    q.put(("d", 0.100))
    assert q.take_fresh(0.500, 0.033) == (("d", 0.100), 0)     # the last frame is never skipped
    q.put(("e", 0.2))
    q.put(("f", 0.233))
    assert q.take_fresh(0.5, None) == (("e", 0.2), 0)          # no camera rate yet: no skipping


def test_work_is_allowed_only_if_it_ends_before_the_next_frame_is_due():
    # A frame arrived at 1.000 from a 30 fps camera: the next is due at 1.0333.
    assert ends_before_next_frame(1.020, 1.000, 30.0, 0.010)
    assert not ends_before_next_frame(1.020, 1.000, 30.0, 0.020)
    assert not ends_before_next_frame(1.040, 1.000, 30.0, 0.0)     # already late
    assert ends_before_next_frame(1.020, 1.000, 15.0, 0.040)       # a slower camera leaves more
    # Nothing known yet: allowed, so that the work is timed once.
    assert ends_before_next_frame(1.020, 1.000, None, 0.020)
    assert ends_before_next_frame(1.020, 1.000, 30.0, None)


def test_a_frame_behind_slow_frames_is_kept_while_the_worker_gains_on_the_camera():
    """A worker of 20-ms frames (33-ms camera) gains 13 ms a frame: a frame may wait a
    period and two frames' gain more while a newer one waits (the worker is back on time two
    frames later), so after a 90-ms inference the frame that waited 57 ms is done, not
    dropped. The slow frames do not shrink the allowance (a median of the latest frames); a
    worker that stays as slow as the camera gains nothing: one period, as before any frame
    was timed."""
    period = 0.033
    q = FrameQueue(depth=2)
    assert wait_allowance(period, None) == period and wait_allowance(None, 0.02) is None
    for _ in range(30):
        q.worked(0.020)
    for _ in range(5):                       # a probe of one thread, say
        q.worked(0.045)
    assert q.work_s == pytest.approx(0.020)
    assert wait_allowance(period, q.work_s) == pytest.approx(0.059)
    q.put(("b", 0.033))
    q.put(("c", 0.066))
    assert q.take_fresh(0.090, period) == (("b", 0.033), 0)
    q.put(("d", 0.099))
    assert q.take_fresh(0.130, period) == (("d", 0.099), 1)      # c waited 64 ms: skipped
    for _ in range(16):                     # slow for half a second: the median follows
        q.worked(0.040)
    assert q.work_s == pytest.approx(0.040) and wait_allowance(period, q.work_s) == period
    q.put(("e", 0.200))
    q.put(("f", 0.233))
    assert q.take_fresh(0.240, period) == (("f", 0.233), 1)
