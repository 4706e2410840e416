"""video_driver node: plays a recording on the camera's topics at the recorded rate.

A RealSense recording (.bag, or .db3 from librealsense 2.56+) gives colour, depth aligned to
colour (16UC1 millimetres) and CameraInfo; a plain video or an image folder gives colour only
(the skeletal model then switches to MediaPipe's world landmarks by itself). Frames are
stamped with the time they are published, like a live camera's.

Parameters: ~path (required), ~fps (0: the recorded rate; image folders 15), ~loop (false),
~max_frames (0: all), ~width (0: as recorded; else frames are scaled to this width, keeping
the aspect ratio: a 1080x1920 phone video costs 6 MB a frame on every hop otherwise),
~color_topic, ~depth_topic, ~info_topic, ~frame_id (what it publishes on), ~bag_color_topic and
~bag_depth_topic (a plain ROS 1 bag's colour and aligned depth Image topics; a RealSense .bag
needs neither). Old RealSense .bag files play through pyrealsense2 or rosbag, whichever can
read them (peppertrace.ros.realsense_bag); the log says which. The node's executable is
peppertrace.ros.nodes.video_driver.
"""
import time

import numpy as np
import rospy
from cv_bridge import CvBridge
from sensor_msgs.msg import CameraInfo, Image

from ..core.depth import scale_intrinsics


def camera_info_msg(intr, width, height, stamp, frame_id):
    info = CameraInfo()
    info.header.stamp = stamp
    info.header.frame_id = frame_id
    info.width, info.height = width, height
    info.distortion_model = "plumb_bob"
    info.D = [0.0] * 5
    info.K = [intr.fx, 0.0, intr.cx, 0.0, intr.fy, intr.cy, 0.0, 0.0, 1.0]
    info.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    info.P = [intr.fx, 0.0, intr.cx, 0.0, 0.0, intr.fy, intr.cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    return info


def depth_in_millimetres(depth, scale):
    """Raw depth units -> uint16 millimetres (what realsense2_camera publishes)."""
    if abs(scale - 0.001) < 1e-9:
        return depth.astype(np.uint16, copy=False)
    mm = np.rint(depth.astype(np.float32) * (scale * 1000.0))
    return np.clip(mm, 0, 65535).astype(np.uint16)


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


class CameraFramePublisher:
    """Publishes frames as a live camera does: colour (bgr8), aligned depth (16UC1 mm) and
    the colour CameraInfo, stamped when sent. The video driver and the player (a RealSense
    recording chosen for replay) share it."""

    def __init__(self, color_topic, depth_topic, info_topic,
                 frame_id="camera_color_optical_frame"):
        self.bridge, self.frame_id = CvBridge(), frame_id
        self.color = rospy.Publisher(color_topic, Image, queue_size=2)
        self.depth = rospy.Publisher(depth_topic, Image, queue_size=2)
        self.info = rospy.Publisher(info_topic, CameraInfo, queue_size=2)
        self.publishers = {"color": self.color, "depth": self.depth, "info": self.info}

    def publish(self, frame):
        stamp = rospy.Time.now()
        cmsg = self.bridge.cv2_to_imgmsg(frame.bgr, "bgr8")
        cmsg.header.stamp, cmsg.header.frame_id = stamp, self.frame_id
        if frame.intrinsics is not None:
            self.info.publish(camera_info_msg(frame.intrinsics, frame.bgr.shape[1],
                                              frame.bgr.shape[0], stamp, self.frame_id))
        if frame.depth is not None:
            dmsg = self.bridge.cv2_to_imgmsg(depth_in_millimetres(frame.depth, frame.depth_scale),
                                             "16UC1")
            dmsg.header.stamp, dmsg.header.frame_id = stamp, self.frame_id
            self.depth.publish(dmsg)
        self.color.publish(cmsg)

    def close(self):
        for pub in self.publishers.values():
            pub.unregister()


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


def play(source, publish, fps=None, stop=lambda: False):
    """Call publish(frame) for each frame at the source's pace; returns frames played."""
    period_scale = 1.0 if not fps else source.fps / fps
    start = time.monotonic()
    n = 0
    for frame in source:
        if stop():
            break
        due = start + frame.t * period_scale
        delay = due - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        publish(frame)
        n += 1
    return n
