"""video_driver node executable: parameters, then playback on the camera's topics
(peppertrace.ros.video_driver).
"""
import sys
import time

import rospy

from peppertrace.io.sources import SourceError
from peppertrace.ros.realsense_bag import open_recording
from peppertrace.ros.video_driver import CameraFramePublisher, FrameCache, play, resize_frame


def main():
    rospy.init_node("video_driver")
    path = rospy.get_param("~path", "")
    fps = float(rospy.get_param("~fps", 0)) or None
    loop = bool(rospy.get_param("~loop", False))
    max_frames = int(rospy.get_param("~max_frames", 0)) or None
    frame_id = rospy.get_param("~frame_id", "camera_color_optical_frame")
    width = int(rospy.get_param("~width", 0))
    # A plain ROS 1 bag's colour and aligned depth Image topics (a RealSense .bag needs none).
    bag_topics = {"color_topic": rospy.get_param("~bag_color_topic", "") or None,
                  "depth_topic": rospy.get_param("~bag_depth_topic", "") or None}
    if width < 0 or 0 < width < 16:
        rospy.logfatal(f"video_driver: ~width {width} is not a frame width: use 0 (as recorded) "
                       "or at least 16 pixels")
        return 1
    if not path:
        rospy.logfatal("video_driver: no ~path given: pass video:=/path/to/file (a RealSense "
                       ".bag, a video or a folder of images)")
        return 1
    camera = CameraFramePublisher(rospy.get_param("~color_topic", "/camera/color/image_raw"),
                                  rospy.get_param("~depth_topic",
                                                  "/camera/aligned_depth_to_color/image_raw"),
                                  rospy.get_param("~info_topic", "/camera/color/camera_info"),
                                  frame_id)
    publish, pub_c = camera.publish, camera.color

    # Give subscribers a moment to connect, so the first frames are not lost.
    wait_until = time.monotonic() + float(rospy.get_param("~wait_s", 10.0))
    while (pub_c.get_num_connections() == 0 and time.monotonic() < wait_until
           and not rospy.is_shutdown()):
        time.sleep(0.05)
    time.sleep(0.2)
    total = 0
    cache = None
    while not rospy.is_shutdown():
        if cache is not None and cache.usable:
            total += play(cache, publish, fps, rospy.is_shutdown)
            continue
        try:
            source = open_recording(path, fps=fps, max_frames=max_frames, **bag_topics)
        except SourceError as exc:
            rospy.logfatal(f"video_driver: {exc}")
            return 1
        with source:
            if total == 0:
                mode = "depth" if source.has_depth else "no depth: world landmarks"
                rospy.loginfo(f"video_driver: playing {source.describe()} ({mode})"
                              + (f", scaled to {width} px wide" if width else ""))
            if loop and cache is None:
                cache = FrameCache(source.fps)
            keep = cache.keep if cache is not None and not cache.full else (lambda f: None)

            def resized(frame):
                frame = resize_frame(frame, width)
                keep(frame)
                publish(frame)
            try:
                total += play(source, resized, fps, rospy.is_shutdown)
            except SourceError as exc:
                rospy.logerr(f"video_driver: {exc}")
                return 1
        if not loop:
            break
    rospy.loginfo(f"video_driver: finished {path} ({total} frames)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
