"""The frames a camera running at `rate` frames a second would deliver from a recording.

A recording made at 60 fps, played on the camera's topics as it is, is twice the work of the
30 fps camera it stands for, for every node downstream. A camera samples the scene at its own
ticks (k / rate); the frame it delivers at a tick is the newest one taken by then. So a frame
is kept when its time reaches the next tick (within a tenth of a period, which absorbs the
rounding of timestamps such as 2/60 against 1/30), and the next tick is the first one after
it. A recording slower than `rate` keeps every frame; kept frames keep their own times, so
motion plays at its true speed. Pure logic: the video driver (ros/video_driver.py) uses it.
"""
import math

# Timestamps this close under a tick count as on it (a fraction of the period).
TICK_TOLERANCE = 0.1


def camera_frames(frames, rate, time_of=lambda f: f.t):
    """Yield the items of `frames` (in time order) that a camera at `rate` Hz would deliver.

    `time_of(item)`: the item's time in seconds; rate 0 or None keeps every item.
    """
    if not rate:
        yield from frames
        return
    period = 1.0 / float(rate)
    tol = TICK_TOLERANCE * period
    next_tick = None
    origin = None
    for item in frames:
        t = float(time_of(item))
        if origin is None:
            origin = t
        t -= origin
        if next_tick is not None and t < next_tick - tol:
            continue
        yield item
        next_tick = (math.floor((t + tol) / period) + 1) * period

