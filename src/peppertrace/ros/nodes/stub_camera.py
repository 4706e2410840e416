"""Stub camera for the skeletal model's unit test (spec section 7).

Publishes one colour photo with a depth image made for it, several times: the depth is a
constant plane (``~depth_m``, 2.5 m by default; 16UC1 millimetres like a RealSense), since
no RGB-D recording of a person exists in any package. Colour, depth and CameraInfo share one
stamp per round. It waits until someone subscribes to both image topics (so the first round
is not lost while the skeletal model loads MediaPipe), publishes ``~count`` rounds every
``~period`` seconds, then logs what it did and exits.
"""
import sys

import cv2
import numpy as np
import rospy

from peppertrace.core import topics
from peppertrace.core.depth import Intrinsics
from peppertrace.ros.camera_publisher import CameraPublisher

DEFAULT_IMAGE = "/usr/share/doc/opencv-doc/examples/data/messi5.jpg"


def main():
    rospy.init_node("stub_camera")
    path = rospy.get_param("~image", DEFAULT_IMAGE)
    depth_m = float(rospy.get_param("~depth_m", 2.5))
    count = int(rospy.get_param("~count", 5))
    period = float(rospy.get_param("~period", 1.0))
    bgr = cv2.imread(path)
    if bgr is None:
        rospy.logfatal(f"stub camera: cannot read image {path!r}: give an existing photo as "
                       f"~image (opencv-doc installs {DEFAULT_IMAGE})")
        return 1
    h, w = bgr.shape[:2]
    depth = np.full((h, w), int(round(depth_m * 1000)), np.uint16)
    # A plausible RealSense-like focal length for any resolution: 0.7 x width.
    intr = Intrinsics(0.7 * w, 0.7 * w, w / 2, h / 2)
    camera = CameraPublisher(rospy.get_param("~color_topic", topics.COLOR_IMAGE),
                             rospy.get_param("~depth_topic", topics.DEPTH_IMAGE),
                             rospy.get_param("~info_topic", topics.CAMERA_INFO), latch_info=True)
    wait_s = float(rospy.get_param("~wait_s", 60.0))
    deadline = rospy.get_time() + wait_s
    if not camera.wait_for_subscribers(wait_s, depth_too=True):
        rospy.logerr("stub camera: nobody subscribed to the image topics; giving up")
        return 1
    rospy.sleep(0.3)  # let the subscriber finish connecting both topics
    if rospy.get_param("~wait_for_go", False):
        # A test first connects to the skeletal model's outputs, then sets ~go.
        while not rospy.is_shutdown() and not rospy.get_param("~go", False):
            if rospy.get_time() > deadline:
                rospy.logerr("stub camera: ~go was never set; giving up")
                return 1
            rospy.sleep(0.05)
    for i in range(count):
        if rospy.is_shutdown():
            break
        camera.publish(bgr, depth, intr)
        rospy.loginfo(f"stub camera: published image pair {i + 1}/{count} ({w}x{h}, "
                      f"depth plane {depth_m} m)")
        rospy.sleep(period)
    rospy.loginfo(f"stub camera: published a single pair of images {count} times; shutting down")
    return 0


if __name__ == "__main__":
    sys.exit(main())
