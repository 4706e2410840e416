"""video_driver node executable: parameters, then playback on the camera's topics
(peppertrace.ros.video_driver).
"""
import sys
import time

import rospy
from cv_bridge import CvBridge
from sensor_msgs.msg import CameraInfo, Image

from peppertrace.io.sources import SourceError, open_source
from peppertrace.ros.video_driver import (FrameCache, camera_info_msg, depth_in_millimetres,
                                       play, resize_frame)


def main():
    rospy.init_node("video_driver")
    path = rospy.get_param("~path", "")
    fps = float(rospy.get_param("~fps", 0)) or None
    loop = bool(rospy.get_param("~loop", False))
    max_frames = int(rospy.get_param("~max_frames", 0)) or None
    frame_id = rospy.get_param("~frame_id", "camera_color_optical_frame")
    width = int(rospy.get_param("~width", 0))
    if width < 0 or 0 < width < 16:
        rospy.logfatal(f"video_driver: ~width {width} is not a frame width: use 0 (as recorded) "
                       "or at least 16 pixels")
        return 1
    if not path:
        rospy.logfatal("video_driver: no ~path given: pass video:=/path/to/file (a RealSense "
                       ".bag, a video or a folder of images)")
        return 1
    bridge = CvBridge()
    pub_c = rospy.Publisher(rospy.get_param("~color_topic", "/camera/color/image_raw"), Image,
                            queue_size=2)
    pub_d = rospy.Publisher(rospy.get_param("~depth_topic",
                                            "/camera/aligned_depth_to_color/image_raw"), Image,
                            queue_size=2)
    pub_i = rospy.Publisher(rospy.get_param("~info_topic", "/camera/color/camera_info"),
                            CameraInfo, queue_size=2)

    def publish(frame):
        stamp = rospy.Time.now()
        cmsg = bridge.cv2_to_imgmsg(frame.bgr, "bgr8")
        cmsg.header.stamp, cmsg.header.frame_id = stamp, frame_id
        if frame.intrinsics is not None:
            pub_i.publish(camera_info_msg(frame.intrinsics, frame.bgr.shape[1],
                                          frame.bgr.shape[0], stamp, frame_id))
        if frame.depth is not None:
            dmsg = bridge.cv2_to_imgmsg(depth_in_millimetres(frame.depth, frame.depth_scale),
                                        "16UC1")
            dmsg.header.stamp, dmsg.header.frame_id = stamp, frame_id
            pub_d.publish(dmsg)
        pub_c.publish(cmsg)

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
            source = open_source(path, fps=fps, max_frames=max_frames)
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
