"""Configuration of the demonstration_recorder node (spec table 4, and what we added).

The nested sections (`data_logger`, `replay`, `inputs`) are checked with their own schemas,
so a wrong key names its section: `config/demonstration_recorder.yaml: data_logger: ...`.
"""
import os

from . import topics
from .config import (REQUIRED, ConfigError, check_config, fraction, load_config, one_of,
                     positive, ros_name)
from .interfaces import InterfaceError
from .record_topics import DEFAULT_TOPICS, KINDS, MAX_RECORD_TOPICS, resolve_selection


def _kinds_or_topics(value):
    bad = [v for v in value if not isinstance(v, str) or (v not in KINDS and not v.startswith("/"))]
    if bad:
        return (f"{bad} are neither kinds ({', '.join(KINDS)}) nor topic names starting with '/': "
                "correct them")
    return None


def _folders(value):
    bad = [v for v in value if not isinstance(v, str) or not v.strip()]
    return f"{bad} are not folder paths: give each folder as a non-empty string" if bad else None


def _topics(value):
    bad = [v for v in value if not isinstance(v, str) or ros_name(v)]
    return (f"{bad} are not topic names: give absolute ROS names such as "
            "/pepper_dcm/LeftArm_controller/command_raw") if bad else None


def _roles(value):
    bad = [k for k in value if k not in DEFAULT_TOPICS]
    return f"unknown topic roles {bad}: use {', '.join(DEFAULT_TOPICS)}" if bad else None


DATA_LOGGER = {
    "topics_list": (list, ["estimated_angles"], "what START_RECORD records until a RECORD[...] "
                    "command says otherwise: kinds or topic names", _kinds_or_topics),
    "data_dir": (str, "~/peppertrace_demos", "root folder of the recordings ('~' expands)"),
    "demo_name": (str, "demo", "folder inside data_dir for recordings without a name"),
    "topics": (dict, {}, "topic names per role, overriding the defaults "
               f"({', '.join(f'{k}={v}' for k, v in DEFAULT_TOPICS.items())})", _roles),
    "max_record_topics": (int, MAX_RECORD_TOPICS, "most topics one recording may hold (one "
                          "`rosbag record` process each); RECORD[...] naming more is refused",
                          lambda v: None if 1 <= v <= 1000 else "must be from 1 to 1000"),
    "purge_trash_days": ((float, type(None)), None, "DELETE_DEMO moves a demo into "
                         "data_dir/.trash/; trash older than this many days is emptied at start "
                         "and after each delete (null: never)",
                         lambda v: None if v is None else positive(v)),
}

REPLAY = {
    "lead_in_speed_fraction": (float, 0.2, "speed of the minimum-jerk move to a replay's first "
                               "pose, as a fraction of each joint's maximum, in (0, 1]",
                               fraction),
    "speed_fraction": (float, 1.0, "speed limit on replayed arm commands (fraction of max), "
                       "in (0, 1]", fraction),
    "extra_roots": (list, [], "folders besides data_dir that START_REPLAY may read (e.g. "
                    "`peppertrace offline` output folders; '~' expands); any other path is "
                    "refused", _folders),
    "command_topics": (list, [], "robot command topics (trajectory_msgs/JointTrajectory) "
                       "that a replay sends through the safety rule, besides data_logger's arm "
                       "command topics; any other JointTrajectory topic in a bag is skipped",
                       _topics),
}

INPUTS = {
    "keyboard": ((dict, type(None)), {}, "terminal keyboard: {bindings: {key: COMMAND}}; null "
                 "turns it off"),
    "pedal": ((dict, type(None)), None, "USB foot pedal: {device: <name or /dev/input/eventN>, "
              "bindings: {KEY_A: TOGGLE_RECORD, ...}}; null turns it off"),
}

SCHEMA = {
    "gui_system_logs_topic": (str, topics.SYSTEM_LOGS, "messages for the user", ros_name),
    "gui_commands_topic": (str, topics.GUI_COMMANDS, "commands from the GUI and stubs", ros_name),
    "skeletal_model_feed_topic": (str, topics.SKELETON_FEED, "skeleton overlay images", ros_name),
    "state_topic": (str, topics.STATE, "latched JSON: active states and what is allowed",
                    ros_name),
    "demos_topic": (str, topics.RECORDINGS, "latched JSON list of the recorded demos", ros_name),
    "color_image_topic": (str, topics.COLOR_IMAGE, "watched for the frames-arrive guard",
                          ros_name),
    "skeletal_model_enable_service": (str, topics.SKELETAL_ENABLE,
                                      "std_srvs/SetBool of the skeletal model", ros_name),
    "skeletal_model_events_topic": (str, topics.SKELETAL_EVENTS,
                                    "person_found / person_lost events", ros_name),
    "frame_timeout_s": (float, 1.0, "no frame for this long means the camera is lost", positive),
    "robot_config": (str, "robot.yaml", "robot handler configuration, relative to this file's "
                     "folder"),
    "robot": ((str, type(None)), None, "override robot.yaml's `robot` (naoqi, pepper or sim)",
              lambda v: None if v in (None, "naoqi", "pepper", "sim")
              else "must be naoqi, pepper or sim"),
    "data_logger": (dict, {}, "spec table 4's data_logger.* keys (below)"),
    "replay": (dict, {}, "replay safety (below)"),
    "inputs": (dict, {"keyboard": {}}, "input handlers (below)"),
}


def load(path):
    """Load and check config/demonstration_recorder.yaml; nested sections checked too."""
    return from_dict(load_config(path, SCHEMA), path)


def from_dict(cfg, source):
    """Check a whole config (the file's, with launch overrides put in) against the schemas."""
    cfg = check_config(cfg, SCHEMA, source=str(source))
    for key, schema in (("data_logger", DATA_LOGGER), ("replay", REPLAY), ("inputs", INPUTS)):
        cfg[key] = check_config(cfg[key], schema, source=f"{source}: {key}")
    dl = cfg["data_logger"]
    try:
        resolve_selection(dl["topics_list"], dl["topics"], dl["max_record_topics"])
    except InterfaceError as exc:
        raise ConfigError(f"{source}: data_logger: topics_list: {exc}") from None
    dl["data_dir"] = os.path.expanduser(dl["data_dir"])
    cfg["replay"]["extra_roots"] = [os.path.expanduser(r) for r in cfg["replay"]["extra_roots"]]
    return cfg


__all__ = ["SCHEMA", "DATA_LOGGER", "REPLAY", "INPUTS", "load", "from_dict", "ConfigError",
           "REQUIRED"]
