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

from peppertrace.core import camera_config
from peppertrace.core.config import ConfigError
from peppertrace.core.depth import Intrinsics
from peppertrace.ros import params
from peppertrace.ros.camera_publisher import CameraPublisher

SCHEMA = camera_config.STUB_CAMERA


def main():
    rospy.init_node("stub_camera")
    try:
        p = params.camera_params(SCHEMA, "stub camera")
    except ConfigError as exc:
        rospy.logfatal(str(exc))
        return 1
    path, depth_m, count, period = p["image"], p["depth_m"], p["count"], p["period"]
    bgr = cv2.imread(path)
    if bgr is None:
        rospy.logfatal(f"stub camera: cannot read image {path!r}: give an existing photo as "
                       f"~image (opencv-doc installs {camera_config.DEFAULT_PHOTO})")
        return 1
    h, w = bgr.shape[:2]
    depth = np.full((h, w), int(round(depth_m * 1000)), np.uint16)
    # A plausible RealSense-like focal length for any resolution: 0.7 x width.
    intr = Intrinsics(0.7 * w, 0.7 * w, w / 2, h / 2)
    camera = CameraPublisher(p["color_topic"], p["depth_topic"], p["info_topic"],
                             latch_info=True)
    wait_s = p["wait_s"]
    deadline = rospy.get_time() + wait_s
    if not camera.wait_for_subscribers(wait_s, depth_too=True):
        rospy.logerr("stub camera: nobody subscribed to the image topics; giving up")
        return 1
    rospy.sleep(0.3)  # let the subscriber finish connecting both topics
    if p["wait_for_go"]:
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
