"""The frames waiting for the skeletal model's worker: a short queue, oldest first.

A camera sends a frame every 33 ms and inference takes ~20 ms, but not every frame: a
thread-chooser probe, a colder cache or another process now and then make one take 40-70 ms.
With room for one frame only, the frame after such a slow one is replaced by the next before
the worker is free: dropped though the worker catches up at once. ``depth`` frames (2: one
more than the slot) absorb one slow frame; when the worker truly falls behind, the queue
stays full and the oldest frame is pushed out, so no frame waits behind more than
``depth - 1`` others (latency stays bounded). A frame pushed out unprocessed is a drop.

The queue absorbs a slow frame, not a slow worker: when inference is slower than the camera
all the time, a full queue would make every frame wait a period more (the demo on a busy
machine: 45 ms median wait, latency p95 128 ms). ``take_fresh(now, period_s)`` skips (drops)
a frame that has waited longer than its allowance while a newer one waits behind it. The
allowance is a period plus what the worker gains on the camera in ``CATCH_UP`` frames
(``worked``: the median cost of its latest frames): behind a frame kept there the wait falls
by that gain each frame, so the worker is back on time (the next frame waits under a period)
two frames later. After a slow frame of up to about three periods (MediaPipe's own 60-70 ms
now and then, or the thread chooser's probe of one thread, behind ~20 ms frames; with
``depth`` 2 a longer one pushes a frame out anyway) the frames that waited are done, not
dropped: latency only on those frames. Behind a worker as slow as the camera the allowance
is one period, and behind one that stays slower the newest frame is taken, as with a
one-frame slot. A median, not a mean: the slow frames that make a frame wait must not
shrink its allowance (the frames that catch up run at the usual cost).
"""
from collections import deque
from statistics import median


class FrameQueue:
    def __init__(self, depth=2):
        if int(depth) < 1:
            raise ValueError(f"frame queue depth {depth!r}: it needs room for one frame at least")
        self._items = deque()
        self.depth = int(depth)
        self._work = deque(maxlen=self.WORK_FRAMES)
        self.work_s = None   # the median seconds of the worker's latest frames (worked)

    WORK_FRAMES = 31   # ~1 s of camera: a slower machine shows in half of it

    def worked(self, seconds):
        """The worker spent ``seconds`` on a frame (without work it skips while frames wait:
        the hand model)."""
        self._work.append(float(seconds))
        self.work_s = median(self._work)

    def put(self, item):
        """Queue ``item``; returns the frame it pushed out (a drop) or None."""
        self._items.append(item)
        return self._items.popleft() if len(self._items) > self.depth else None

    def take(self):
        """The oldest waiting frame, or None."""
        return self._items.popleft() if self._items else None

    def take_fresh(self, now, period_s, arrived=lambda item: item[-1]):
        """(the oldest frame that has not waited over its allowance (``wait_allowance``)
        while a newer one waits, or None; how many older ones were skipped: drops).
        ``arrived(item)`` is a frame's arrival time on ``now``'s clock; ``period_s`` is the
        camera's (None, rate unknown yet: nothing is skipped)."""
        skipped = 0
        max_wait_s = wait_allowance(period_s, self.work_s)
        if max_wait_s is not None:
            while len(self._items) > 1 and now - arrived(self._items[0]) > max_wait_s:
                self._items.popleft()
                skipped += 1
        return self.take(), skipped

    def clear(self):
        """Forget the waiting frames (not drops: the node was disabled); returns how many."""
        n = len(self._items)
        self._items.clear()
        return n

    def __len__(self):
        return len(self._items)


def ends_before_next_frame(now, arrived, rate_hz, cost_s):
    """Whether work of ``cost_s`` seconds begun at ``now`` ends before the camera's next frame
    is due: one period (``rate_hz``) after this frame ``arrived`` (``now``'s clock). Work that
    ends later makes that frame wait, and the one after it if the frame is slow too (a drop).
    An unknown rate or cost (None): True, so that the work is timed once."""
    if not rate_hz or cost_s is None:
        return True
    return now + cost_s <= arrived + 1.0 / rate_hz


CATCH_UP = 2   # frames the worker may take to be back on time behind a slow one


def wait_allowance(period_s, work_s):
    """How long a frame may wait while a newer one waits behind it (core.frame_queue's
    rule): ``period_s`` plus what ``CATCH_UP`` frames of ``work_s`` gain on the camera; one
    period when the work is unknown (None) or as slow as the camera; None when the period is
    unknown."""
    if period_s is None:
        return None
    if work_s is None:
        return period_s
    return period_s + CATCH_UP * max(0.0, period_s - work_s)
