"""The camera nodes' parameters (video_driver, stub_camera) as schemas: checked at start like
every other node's configuration (ros/params.py), documented in docs/configuration.md.

They have no file: each key is a private parameter (the launch files set them); a private
parameter that is no key is an error, so a misspelt one does not go unnoticed.
"""
from . import topics
from .config import check_config, non_negative, positive, ros_name

FRAME_ID = "camera_color_optical_frame"
# A photo of a person that Debian's opencv-doc installs (the spec's stub camera test).
DEFAULT_PHOTO = "/usr/share/doc/opencv-doc/examples/data/messi5.jpg"


def _frame_width(value):
    if value == 0 or value >= 16:
        return None
    return "is not a frame width: use 0 (as recorded) or at least 16 pixels"


_TOPICS = {
    "color_topic": (str, topics.COLOR_IMAGE, "colour image topic (bgr8)", ros_name),
    "depth_topic": (str, topics.DEPTH_IMAGE, "depth aligned to colour (16UC1 mm)", ros_name),
    "info_topic": (str, topics.CAMERA_INFO, "colour CameraInfo", ros_name),
}

VIDEO_DRIVER = {
    "path": (str, "", "RealSense .bag/.db3, a video or a folder of images to play (required)"),
    "fps": (float, 0.0, "playback rate; 0: the recorded rate (image folders 15)", non_negative),
    "camera_fps": (float, 30.0, "the camera it stands for: a recording made faster plays "
                                "only the frames a camera at this rate would deliver (by "
                                "their times, core/camera_rate.py); 0: every frame",
                   non_negative),
    "loop": (bool, False, "start over at the end"),
    "max_frames": (int, 0, "stop after this many frames; 0: all", non_negative),
    "width": (int, 0, "scale frames to this width, keeping the aspect ratio; 0: as recorded",
              _frame_width),
    "wait_s": (float, 10.0, "seconds to wait for a subscriber before playing", non_negative),
    "frame_id": (str, FRAME_ID, "frame_id of the published images"),
    "bag_color_topic": (str, "", "a plain ROS 1 bag's colour sensor_msgs/Image topic (a "
                                 "RealSense .bag needs none)"),
    "bag_depth_topic": (str, "", "that bag's depth topic, aligned to colour (16UC1 mm or "
                                 "32FC1 m)"),
    **_TOPICS,
}

STUB_CAMERA = {
    "image": (str, DEFAULT_PHOTO, "the colour photo published"),
    "depth_m": (float, 2.5, "distance of the constant depth plane (m)", positive),
    "count": (int, 5, "how many times the pair is published", positive),
    "period": (float, 1.0, "seconds between two publications", positive),
    "wait_s": (float, 60.0, "seconds to wait for subscribers (and ~go)", positive),
    "wait_for_go": (bool, False, "publish only once the private parameter ~go is true (a test "
                                 "sets it after connecting to the outputs)"),
    "go": (bool, False, "with wait_for_go: set to true (while the node runs) to start"),
    **_TOPICS,
}


def params(schema, given, source):
    """`given` private parameters checked against `schema`, defaults filled in."""
    return check_config(dict(given), schema, source=source)
