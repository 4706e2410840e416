"""A camera's three topics, as realsense2_camera publishes them: colour (bgr8), depth aligned
to colour (16UC1 millimetres) and the colour CameraInfo, one stamp per frame.

Used by every camera node (video_driver, stub_camera, realsense_camera's pyrealsense2 path),
so their messages and frames agree.
"""
import time

import numpy as np
import rospy
from cv_bridge import CvBridge
from sensor_msgs.msg import CameraInfo, Image

from peppertrace.core import topics

FRAME_ID = "camera_color_optical_frame"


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


class CameraPublisher:
    def __init__(self, color_topic=topics.COLOR_IMAGE, depth_topic=topics.DEPTH_IMAGE,
                 info_topic=topics.CAMERA_INFO, frame_id=FRAME_ID, latch_info=False):
        self.frame_id = frame_id
        self.bridge = CvBridge()
        self.color = rospy.Publisher(color_topic, Image, queue_size=2)
        self.depth = rospy.Publisher(depth_topic, Image, queue_size=2)
        self.info = rospy.Publisher(info_topic, CameraInfo, queue_size=2, latch=latch_info)

    @property
    def publishers(self):
        """{"color", "depth", "info": rospy.Publisher}."""
        return {"color": self.color, "depth": self.depth, "info": self.info}

    def close(self):
        for pub in self.publishers.values():
            pub.unregister()

    def wait_for_subscribers(self, wait_s, depth_too=False):
        """Wait up to `wait_s` for a subscriber (to both images with `depth_too`), so the
        first frames are not lost; True when one came."""
        deadline = time.monotonic() + wait_s
        while not rospy.is_shutdown() and time.monotonic() < deadline:
            if self.color.get_num_connections() and (
                    not depth_too or self.depth.get_num_connections()):
                return True
            time.sleep(0.05)
        return False

    def publish(self, bgr, depth_mm=None, intrinsics=None, stamp=None):
        """One frame: CameraInfo (with intrinsics), depth (uint16 mm), then colour."""
        stamp = stamp or rospy.Time.now()
        cmsg = self.bridge.cv2_to_imgmsg(bgr, "bgr8")
        cmsg.header.stamp, cmsg.header.frame_id = stamp, self.frame_id
        if intrinsics is not None:
            self.info.publish(camera_info_msg(intrinsics, bgr.shape[1], bgr.shape[0], stamp,
                                              self.frame_id))
        if depth_mm is not None:
            dmsg = self.bridge.cv2_to_imgmsg(depth_mm, "16UC1")
            dmsg.header.stamp, dmsg.header.frame_id = stamp, self.frame_id
            self.depth.publish(dmsg)
        self.color.publish(cmsg)
