"""Configuration schema of the skeletal model node (config/skeletal_model.yaml).

The first nine keys are the specification's table 1; the rest are this implementation's.
``image_width``/``image_height`` are integers here (the specification's table says
"String" for what is a pixel count) and say which resolution ``camera_intrinsics`` belong
to: frames of another size get the intrinsics scaled. CameraInfo, when published, wins.
"""
import os

from .config import (REQUIRED, ConfigError, check_config, fraction, load_config, non_negative,
                     one_of, positive, ros_name)
from .depth import intrinsics_from_matrix
from .imitation import check_imitate
from . import topics

MODELS = ("lite", "full", "heavy")


def _intrinsics_check(value):
    try:
        intrinsics_from_matrix(value)
    except ValueError as exc:
        return str(exc)
    return None


def _threads_check(value):
    if value is None:
        return None
    if value < 1:
        return "must be at least 1, or null for every core this process may use"
    return None


# A RealSense D435's colour camera at 1280x720 (typical factory calibration); run
# `peppertrace camera intrinsics` to write the connected camera's own values.
DEFAULT_INTRINSICS = [[910.0, 0.0, 640.0], [0.0, 910.0, 360.0], [0.0, 0.0, 1.0]]

SCHEMA = {
    # --- specification, table 1
    "camera_intrinsics": (list, DEFAULT_INTRINSICS,
                          "3x3 matrix [[fx,0,cx],[0,fy,cy],[0,0,1]] of the colour camera, pixels; "
                          "fallback when no CameraInfo is published", _intrinsics_check),
    "image_width": (int, 1280, "width of the colour and depth images camera_intrinsics are for",
                    positive),
    "image_height": (int, 720, "height of the colour and depth images camera_intrinsics are for",
                     positive),
    "color_image_topic": (str, topics.COLOR_IMAGE, "colour image topic", ros_name),
    "depth_image_topic": (str, topics.DEPTH_IMAGE,
                          "depth image aligned to colour (16UC1 mm or 32FC1 m)", ros_name),
    "left_arm_command_topic": (str, topics.LEFT_ARM_COMMAND,
                               "left arm trajectory_msgs/JointTrajectory", ros_name),
    "right_arm_command_topic": (str, topics.RIGHT_ARM_COMMAND,
                                "right arm trajectory_msgs/JointTrajectory", ros_name),
    "gui_commands_topic": (str, topics.GUI_COMMANDS, "user commands (FILTER,<name>)", ros_name),
    "skeletal_model_feed_topic": (str, topics.SKELETON_FEED,
                                  "camera image with the skeleton drawn (bgr8)", ros_name),
    # --- this implementation
    "camera_info_topic": (str, topics.CAMERA_INFO,
                          "colour CameraInfo; its K wins over camera_intrinsics", ros_name),
    "joint_states_topic": (str, topics.JOINT_STATES, "the robot's measured joints: the safety "
                           "stage starts from them when demonstrating starts", ros_name),
    "head_command_topic": (str, topics.HEAD_COMMAND,
                           "head (HeadYaw, HeadPitch) trajectory_msgs/JointTrajectory", ros_name),
    "left_hand_command_topic": (str, topics.LEFT_HAND_COMMAND,
                                "left hand (LHand, 0 closed .. 1 open) JointTrajectory", ros_name),
    "right_hand_command_topic": (str, topics.RIGHT_HAND_COMMAND,
                                 "right hand (RHand, 0 closed .. 1 open) JointTrajectory",
                                 ros_name),
    "imitate": (dict, {"arms": True, "head": True, "hands": True},
                "which parts are imitated (arms, head, hands: true/false); a part switched off "
                "is never commanded", check_imitate),
    "joint_angles_topic": (str, topics.JOINT_ANGLES,
                           "the imitated angles (arms, head, hands) as sensor_msgs/JointState",
                           ros_name),
    "events_topic": (str, topics.SKELETAL_EVENTS,
                     "person_found/person_lost (any arm / none), left_arm_found/left_arm_lost, "
                     "right_arm_found/right_arm_lost, camera_lost/camera_ok (std_msgs/String)",
                     ros_name),
    "system_logs_topic": (str, topics.SYSTEM_LOGS, "'[LEVEL] [Skeletal Model] text' for the GUI",
                          ros_name),
    "enable_service": (str, topics.SKELETAL_ENABLE, "std_srvs/SetBool that turns inference on/off",
                       ros_name),
    "status_topic": (str, topics.SKELETAL_STATUS,
                     "latched JSON counters (frames, processed, dropped, tracked...), 1 Hz", ros_name),
    "start_enabled": (bool, False, "run inference from start (no statechart to enable it)"),
    "sync_slop": (float, 0.05, "seconds a colour and a depth stamp may differ to pair", positive),
    "frame_queue": (int, 2, "frames that may wait for inference (oldest first): room for "
                            "two absorbs one slow frame; when inference falls behind, the "
                            "oldest is dropped (core/frame_queue.py)", positive),
    "model": (str, "full", "MediaPipe pose landmark model: lite, full or heavy", one_of(*MODELS)),
    "inference_threads": ((int, type(None)), None,
                          "XNNPACK inference threads; null = every usable core, or one thread "
                          "while one is measured faster (live node: README, Speed of the live "
                          "skeletal model; offline uses every usable core)",
                          _threads_check),
    "hand_crops": (bool, True,
                   "read each hand's openness from MediaPipe's hand landmark model on a crop "
                   "around the hand Pose found (a second model: about 0.3x Pose full's time "
                   "at hand_crop_every 4, `make bench`; the live node reads a hand only "
                   "if the read ends before the next camera frame is due); false: from "
                   "Pose's four hand points only (free, but they barely follow the fingers)"),
    "hand_crop_every": (int, 4, "each hand's crop is read once in this many frames, the two "
                        "hands taking turns (1: both every frame); the openness holds between",
                        positive),
    "hand_model": (str, "full", "MediaPipe hand landmark model of the crops: lite or full",
                   one_of("lite", "full")),
    "min_detection_confidence": (float, 0.5, "MediaPipe person detection threshold",
                                 lambda v: None if 0 <= v <= 1 else "must be in [0, 1]"),
    "min_tracking_confidence": (float, 0.5, "MediaPipe tracking threshold",
                                lambda v: None if 0 <= v <= 1 else "must be in [0, 1]"),
    "min_visibility": (float, 0.5, "landmarks less visible than this count as missing",
                       lambda v: None if 0 <= v <= 1 else "must be in [0, 1]"),
    "depth_window": (int, 5, "side in pixels of the window whose median depth a landmark takes",
                     positive),
    "min_depth_m": (float, 0.2, "nearer depths are invalid", non_negative),
    "max_depth_m": (float, 6.0, "farther depths are invalid", positive),
    "depth_wait_s": (float, 1.0, "without depth for this long, use MediaPipe world landmarks",
                     positive),
    "filter": (str, "mean", "filter on the ten angles (FILTER,<name> changes it at run time)"),
    "filter_params": (dict, {}, "parameters of the filters, passed to the filter registry"),
    "speed_fraction": (float, 0.5, "fraction of Pepper's joint speed limits commands may use, "
                       "in (0, 1]", fraction),
    "feed_rate_hz": (float, 10.0, "rate of the skeleton image feed (drawn and sent only with a "
                              "viewer; each image costs the node time beside inference)",
                     positive),
    "feed_width": (int, 640, "width in pixels the feed image is scaled down to before the "
                             "skeleton is drawn (0: the camera's width; never scaled up)",
                   lambda v: None if v >= 0 else "must be 0 or more"),
    "camera_timeout_s": (float, 1.0, "frames missing this long report camera_lost", positive),
    "command_time_s": (float, 0.0,
                       "time_from_start of each arm command; 0 = one frame period", non_negative),
}


def resolve_threads(value):
    """The XNNPACK thread count: the configured one, never above the usable cores."""
    usable = len(os.sched_getaffinity(0))
    if value is None:
        return usable
    return max(1, min(int(value), usable))


def load(path):
    cfg = load_config(path, SCHEMA)
    return _finish(cfg, path)


def from_dict(data, source="<skeletal model config>"):
    return _finish(check_config(data, SCHEMA, source), source)


def _finish(cfg, source):
    if cfg["min_depth_m"] >= cfg["max_depth_m"]:
        raise ConfigError(f"{source}: min_depth_m ({cfg['min_depth_m']}) must be below "
                          f"max_depth_m ({cfg['max_depth_m']})")
    return cfg


__all__ = ["SCHEMA", "MODELS", "DEFAULT_INTRINSICS", "load", "from_dict", "resolve_threads",
           "REQUIRED"]
