"""video_driver node: plays a recording on the camera's topics at the recorded rate.

A RealSense recording (.bag, or .db3 from librealsense 2.56+) gives colour, depth aligned to
colour (16UC1 millimetres) and CameraInfo; a plain video or an image folder gives colour only
(the skeletal model then switches to MediaPipe's world landmarks by itself). Frames are
stamped with the time they are published, like a live camera's.

Parameters: ~path (required), ~fps (0: the recorded rate; image folders 15), ~camera_fps
(30: a recording made faster, such as a 60 fps phone clip, plays as a 30 fps camera would
deliver it, every other frame; 0: every frame), ~loop (false),
~max_frames (0: all), ~width (0: as recorded; else frames are scaled to this width, keeping
the aspect ratio: a 1080x1920 phone video costs 6 MB a frame on every hop otherwise),
~color_topic, ~depth_topic, ~info_topic, ~frame_id (what it publishes on), ~bag_color_topic and
~bag_depth_topic (a plain ROS 1 bag's colour and aligned depth Image topics; a RealSense .bag
needs neither). Old RealSense .bag files play through rosbag, every frame in order
(peppertrace.ros.realsense_bag); the log says which reader played the input.
"""
import time

import rospy

from ..core.camera_rate import camera_frames
from ..core.depth import depth_in_millimetres, scale_intrinsics
from ..io.sources import SourceError
from .realsense_bag import open_recording


def resize_frame(frame, width):
    """The frame scaled to `width` pixels wide (aspect kept), intrinsics and depth with it."""
    import cv2
    h, w = frame.bgr.shape[:2]
    if not width or width == w:
        return frame
    size = (int(width), max(1, int(round(h * width / w))))
    bgr = cv2.resize(frame.bgr, size, interpolation=cv2.INTER_AREA)
    # Nearest neighbour: averaging depth across an edge makes points that exist nowhere.
    depth = (None if frame.depth is None
             else cv2.resize(frame.depth, size, interpolation=cv2.INTER_NEAREST))
    intr = (None if frame.intrinsics is None
            else scale_intrinsics(frame.intrinsics, (w, h), size))
    return frame._replace(bgr=bgr, depth=depth, intrinsics=intr)


# A looped clip is decoded once and replayed from memory up to this size (decoding a 1080p
# video at 60 fps takes most of a core that inference needs).
LOOP_CACHE_BYTES = 512 * 2 ** 20


class FrameCache:
    """The first pass of a looped source, kept to play again without decoding."""

    def __init__(self, fps, limit=LOOP_CACHE_BYTES):
        self.fps, self.limit = fps, limit
        self.frames, self.bytes, self.full = [], 0, False

    def keep(self, frame):
        if self.full:
            return
        self.bytes += frame.bgr.nbytes + (0 if frame.depth is None else frame.depth.nbytes)
        if self.bytes > self.limit:
            self.full, self.frames = True, []
        else:
            self.frames.append(frame)

    @property
    def usable(self):
        return not self.full and bool(self.frames)

    def __iter__(self):
        return iter(self.frames)


def play(source, publish, fps=None, stop=lambda: False, rate=None, start_delay=0.0):
    """Call publish(frame) for each frame at the source's pace; returns frames played.

    `fps` changes the pace (slow motion: every frame, each `1 / fps` apart); `rate` is the
    camera's: only the frames a camera at `rate` Hz would deliver are published
    (core/camera_rate.py), the rest are neither converted nor sent. Between frames the
    thread sleeps until the next one is due (no spinning).
    """
    period_scale = 1.0 if not fps else source.fps / fps
    start = time.monotonic() + start_delay
    n = 0
    for frame in camera_frames(source, rate, time_of=lambda f: f.t * period_scale):
        if stop():
            break
        delay = start + frame.t * period_scale - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        publish(frame)
        n += 1
    return n


def publish_frame(camera, frame):
    """A source frame on the camera's topics, stamped now (like a live camera's frame)."""
    depth = (None if frame.depth is None
             else depth_in_millimetres(frame.depth, frame.depth_scale))
    camera.publish(frame.bgr, depth, frame.intrinsics)


def run(camera, path, fps=None, loop=False, max_frames=None, width=0, color_topic=None,
        depth_topic=None, rate=None):
    """Play `path` on `camera` (a CameraPublisher) until done or shutdown; the exit status.

    `rate`: the camera's frame rate (frames resampled by time, see play). Looping plays
    from the frames kept in memory when they fit (FrameCache: the kept frames only, scaled
    and converted once), else from the file again; a pass starts one camera period after
    the last one ended, as a camera's next frame would.
    """
    total = 0
    cache = None
    gap = 1.0 / rate if rate else 0.0
    while not rospy.is_shutdown():
        if cache is not None and cache.usable:
            total += play(cache, lambda f: publish_frame(camera, f), fps, rospy.is_shutdown,
                          rate, start_delay=gap)
            continue
        try:
            source = open_recording(path, fps=fps, max_frames=max_frames,
                                    color_topic=color_topic, depth_topic=depth_topic)
        except SourceError as exc:
            rospy.logfatal(f"video_driver: {exc}")
            return 1
        with source:
            if total == 0:
                mode = "depth" if source.has_depth else "no depth: world landmarks"
                rospy.loginfo(f"video_driver: playing {source.describe()} ({mode})"
                              + (f", scaled to {width} px wide" if width else "")
                              + (f", as a {rate:g} fps camera" if rate else ""))
            if loop and cache is None:
                cache = FrameCache(source.fps)
            keep = cache.keep if cache is not None and not cache.full else (lambda f: None)

            def resized(frame):
                frame = resize_frame(frame, width)
                keep(frame)
                publish_frame(camera, frame)
            try:
                total += play(source, resized, fps, rospy.is_shutdown, rate,
                              start_delay=gap if total else 0.0)
            except SourceError as exc:
                rospy.logerr(f"video_driver: {exc}")
                return 1
        if not loop:
            break
    rospy.loginfo(f"video_driver: finished {path} ({total} frames)")
    return 0
