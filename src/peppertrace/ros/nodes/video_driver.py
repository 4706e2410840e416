"""video_driver node executable: its parameters, then playback on the camera's topics
(peppertrace.ros.video_driver; parameters listed there).
"""
import sys
import time

import rospy

from peppertrace.core import topics
from peppertrace.ros import video_driver
from peppertrace.ros.camera_publisher import FRAME_ID, CameraPublisher


def main():
    rospy.init_node("video_driver")
    path = rospy.get_param("~path", "")
    width = int(rospy.get_param("~width", 0))
    if width < 0 or 0 < width < 16:
        rospy.logfatal(f"video_driver: ~width {width} is not a frame width: use 0 (as recorded) "
                       "or at least 16 pixels")
        return 1
    if not path:
        rospy.logfatal("video_driver: no ~path given: pass video:=/path/to/file (a RealSense "
                       ".bag, a video or a folder of images)")
        return 1
    camera = CameraPublisher(rospy.get_param("~color_topic", topics.COLOR_IMAGE),
                             rospy.get_param("~depth_topic", topics.DEPTH_IMAGE),
                             rospy.get_param("~info_topic", topics.CAMERA_INFO),
                             rospy.get_param("~frame_id", FRAME_ID))
    camera.wait_for_subscribers(float(rospy.get_param("~wait_s", 10.0)))
    time.sleep(0.2)
    return video_driver.run(camera, path, fps=float(rospy.get_param("~fps", 0)) or None,
                            loop=bool(rospy.get_param("~loop", False)),
                            max_frames=int(rospy.get_param("~max_frames", 0)) or None,
                            width=width)


if __name__ == "__main__":
    sys.exit(main())
