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
from cv_bridge import CvBridge
from sensor_msgs.msg import CameraInfo, Image

from peppertrace.core.depth import Intrinsics
from peppertrace.ros.video_driver import camera_info_msg

DEFAULT_IMAGE = "/usr/share/doc/opencv-doc/examples/data/messi5.jpg"


def camera_info(width, height, stamp, frame_id):
    # A plausible RealSense-like focal length for any resolution: 0.7 x width.
    f = 0.7 * width
    return camera_info_msg(Intrinsics(f, f, width / 2, height / 2), width, height, stamp,
                           frame_id)


def main():
    rospy.init_node("stub_camera")
    path = rospy.get_param("~image", DEFAULT_IMAGE)
    depth_m = float(rospy.get_param("~depth_m", 2.5))
    count = int(rospy.get_param("~count", 5))
    period = float(rospy.get_param("~period", 1.0))
    color_topic = rospy.get_param("~color_topic", "/camera/color/image_raw")
    depth_topic = rospy.get_param("~depth_topic", "/camera/aligned_depth_to_color/image_raw")
    info_topic = rospy.get_param("~info_topic", "/camera/color/camera_info")
    bgr = cv2.imread(path)
    if bgr is None:
        rospy.logfatal(f"stub camera: cannot read image {path!r}: give an existing photo as "
                       f"~image (opencv-doc installs {DEFAULT_IMAGE})")
        return 1
    h, w = bgr.shape[:2]
    depth = np.full((h, w), int(round(depth_m * 1000)), np.uint16)
    bridge = CvBridge()
    pub_c = rospy.Publisher(color_topic, Image, queue_size=2)
    pub_d = rospy.Publisher(depth_topic, Image, queue_size=2)
    pub_i = rospy.Publisher(info_topic, CameraInfo, queue_size=2, latch=True)
    deadline = rospy.get_time() + float(rospy.get_param("~wait_s", 60.0))
    while not rospy.is_shutdown() and (pub_c.get_num_connections() == 0
                                       or pub_d.get_num_connections() == 0):
        if rospy.get_time() > deadline:
            rospy.logerr("stub camera: nobody subscribed to the image topics; giving up")
            return 1
        rospy.sleep(0.1)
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
        stamp = rospy.Time.now()
        cmsg = bridge.cv2_to_imgmsg(bgr, "bgr8")
        dmsg = bridge.cv2_to_imgmsg(depth, "16UC1")
        for m in (cmsg, dmsg):
            m.header.stamp = stamp
            m.header.frame_id = "camera_color_optical_frame"
        pub_i.publish(camera_info(w, h, stamp, "camera_color_optical_frame"))
        pub_c.publish(cmsg)
        pub_d.publish(dmsg)
        rospy.loginfo(f"stub camera: published image pair {i + 1}/{count} ({w}x{h}, "
                      f"depth plane {depth_m} m)")
        rospy.sleep(period)
    rospy.loginfo(f"stub camera: published a single pair of images {count} times; shutting down")
    return 0


if __name__ == "__main__":
    sys.exit(main())
