"""Live RealSense camera node: realsense2_camera where installed, else pyrealsense2.

With the RealSense ROS driver installed this node hands over to it (`roslaunch
realsense2_camera rs_camera.launch` with the same arguments, so the topics are the
driver's own). Without it, it streams colour (bgr8) and depth aligned to colour (16UC1 mm)
with pyrealsense2 on the same topics, plus the colour CameraInfo.

Parameters: ~align_depth (true), ~color_fps (15), ~color_width (1280), ~color_height (720),
~use_ros_driver (true: prefer realsense2_camera when installed).
"""
import os
import shutil
import sys

import rospy

from peppertrace.ros import params


def ros_driver_installed():
    import rospkg
    try:
        rospkg.RosPack().get_path("realsense2_camera")
        return True
    except rospkg.ResourceNotFound:
        return False


def main():
    rospy.myargv()
    param = params.param_before_init
    align = param("align_depth", True)
    fps = int(param("color_fps", 15))
    width = int(param("color_width", 1280))
    height = int(param("color_height", 720))
    if param("use_ros_driver", True) and ros_driver_installed() and shutil.which("roslaunch"):
        args = ["roslaunch", "realsense2_camera", "rs_camera.launch",
                f"align_depth:={str(align).lower()}", f"color_fps:={fps}",
                f"color_width:={width}", f"color_height:={height}"]
        print(f"realsense_camera: handing over to {' '.join(args)}", flush=True)
        os.execvp("roslaunch", args)
    return stream(width, height, fps, bool(align))


def stream(width, height, fps, align):
    from peppertrace.io.realsense import NoCameraError, RealSenseStream
    from peppertrace.ros.camera_publisher import CameraPublisher

    rospy.init_node("camera")
    try:
        camera = RealSenseStream(width, height, fps, align)
    except NoCameraError as exc:
        rospy.logfatal(f"realsense_camera: {exc} (or play a recording: video:=/path/file.bag)")
        return 1
    out = CameraPublisher()
    rospy.loginfo(f"realsense_camera: streaming {camera.size[0]}x{camera.size[1]} at {fps} fps "
                  "with pyrealsense2 (realsense2_camera not installed)")
    with camera:
        while not rospy.is_shutdown():
            frame = camera.next_frame()
            if frame is None:
                rospy.logwarn_throttle(5, "realsense_camera: no frames from the camera")
                continue
            out.publish(*frame)
    return 0


if __name__ == "__main__":
    sys.exit(main())
