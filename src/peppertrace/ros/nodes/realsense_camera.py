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


def ros_driver_installed():
    import rospkg
    try:
        rospkg.RosPack().get_path("realsense2_camera")
        return True
    except rospkg.ResourceNotFound:
        return False


def _param(name, default):
    # Read before init_node from the parameter server (the handover must not register a node).
    import rosgraph
    try:
        master = rosgraph.Master("/realsense_camera_probe")
        return master.getParam(rospy.names.resolve_name(f"~{name}", caller_id=_caller()))
    except Exception:
        return default


def _caller():
    from rospy.names import get_mappings
    name = get_mappings().get("__name", "camera")
    ns = os.environ.get("ROS_NAMESPACE", "/")
    return rospy.names.ns_join(ns if ns.startswith("/") else "/" + ns, name)


def main():
    rospy.myargv()
    align = _param("align_depth", True)
    fps = int(_param("color_fps", 15))
    width = int(_param("color_width", 1280))
    height = int(_param("color_height", 720))
    if _param("use_ros_driver", True) and ros_driver_installed() and shutil.which("roslaunch"):
        args = ["roslaunch", "realsense2_camera", "rs_camera.launch",
                f"align_depth:={str(align).lower()}", f"color_fps:={fps}",
                f"color_width:={width}", f"color_height:={height}"]
        print(f"realsense_camera: handing over to {' '.join(args)}", flush=True)
        os.execvp("roslaunch", args)
    return stream(width, height, fps, bool(align))


def stream(width, height, fps, align):
    import numpy as np
    import pyrealsense2 as rs
    from cv_bridge import CvBridge
    from sensor_msgs.msg import CameraInfo, Image

    from peppertrace.io.realsense import NoCameraError, color_intrinsics, start_pipeline
    from peppertrace.ros.video_driver import camera_info_msg, depth_in_millimetres

    rospy.init_node("camera")
    try:
        pipe, profile = start_pipeline(width, height, fps, depth=True)
    except NoCameraError as exc:
        rospy.logfatal(f"realsense_camera: {exc} (or play a recording: video:=/path/file.bag)")
        return 1
    intr, size = color_intrinsics(profile)
    scale = float(profile.get_device().first_depth_sensor().get_depth_scale())
    aligner = rs.align(rs.stream.color) if align else None
    bridge = CvBridge()
    pub_c = rospy.Publisher("/camera/color/image_raw", Image, queue_size=2)
    pub_d = rospy.Publisher("/camera/aligned_depth_to_color/image_raw", Image, queue_size=2)
    pub_i = rospy.Publisher("/camera/color/camera_info", CameraInfo, queue_size=2)
    rospy.loginfo(f"realsense_camera: streaming {size[0]}x{size[1]} at {fps} fps with "
                  f"pyrealsense2 (realsense2_camera not installed)")
    frame_id = "camera_color_optical_frame"
    try:
        while not rospy.is_shutdown():
            ok, frames = pipe.try_wait_for_frames(1000)
            if not ok:
                rospy.logwarn_throttle(5, "realsense_camera: no frames from the camera")
                continue
            if aligner is not None:
                frames = aligner.process(frames)
            c, d = frames.get_color_frame(), frames.get_depth_frame()
            if not c or not d:
                continue
            stamp = rospy.Time.now()
            cmsg = bridge.cv2_to_imgmsg(np.asanyarray(c.get_data()), "bgr8")
            dmsg = bridge.cv2_to_imgmsg(depth_in_millimetres(np.asanyarray(d.get_data()), scale),
                                        "16UC1")
            for m in (cmsg, dmsg):
                m.header.stamp, m.header.frame_id = stamp, frame_id
            pub_i.publish(camera_info_msg(intr, size[0], size[1], stamp, frame_id))
            pub_d.publish(dmsg)
            pub_c.publish(cmsg)
    finally:
        pipe.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
