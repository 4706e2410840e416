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
machine: 45 ms median wait, latency p95 128 ms). ``take_fresh(now, max_wait_s)`` skips
(drops) a frame that has waited longer than ``max_wait_s`` while a newer one waits behind
it: after one slow frame the next has waited less than a period and is done; behind a
worker that stays slow the newest is taken, as with a one-frame slot.
"""
from collections import deque


class FrameQueue:
    def __init__(self, depth=2):
        if int(depth) < 1:
            raise ValueError(f"frame queue depth {depth!r}: it needs room for one frame at least")
        self._items = deque()
        self.depth = int(depth)

    def put(self, item):
        """Queue ``item``; returns the frame it pushed out (a drop) or None."""
        self._items.append(item)
        return self._items.popleft() if len(self._items) > self.depth else None

    def take(self):
        """The oldest waiting frame, or None."""
        return self._items.popleft() if self._items else None

    def take_fresh(self, now, max_wait_s, arrived=lambda item: item[-1]):
        """(the oldest frame that has not waited over ``max_wait_s`` while a newer one waits,
        or None; how many older ones were skipped: drops). ``arrived(item)`` is a frame's
        arrival time on ``now``'s clock; ``max_wait_s`` None skips nothing."""
        skipped = 0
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
