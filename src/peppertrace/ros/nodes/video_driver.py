"""video_driver node executable: its parameters (core/camera_config.VIDEO_DRIVER, through
ros/params.py), then playback on the camera's topics (peppertrace.ros.video_driver).
"""
import sys
import time

import rospy

from peppertrace.core import camera_config
from peppertrace.core.config import ConfigError
from peppertrace.ros import params, video_driver
from peppertrace.ros.camera_publisher import CameraPublisher

SCHEMA = camera_config.VIDEO_DRIVER


def main():
    rospy.init_node("video_driver")
    try:
        p = params.camera_params(SCHEMA, "video_driver")
    except ConfigError as exc:
        rospy.logfatal(str(exc))
        return 1
    if not p["path"]:
        rospy.logfatal("video_driver: no ~path given: pass video:=/path/to/file (a RealSense "
                       ".bag, a video or a folder of images)")
        return 1
    camera = CameraPublisher(p["color_topic"], p["depth_topic"], p["info_topic"], p["frame_id"])
    camera.wait_for_subscribers(p["wait_s"])
    time.sleep(0.2)
    return video_driver.run(camera, p["path"], fps=p["fps"] or None, loop=p["loop"],
                            max_frames=p["max_frames"] or None, width=p["width"],
                            color_topic=p["bag_color_topic"] or None,
                            depth_topic=p["bag_depth_topic"] or None,
                            rate=p["camera_fps"] or None)


if __name__ == "__main__":
    sys.exit(main())
