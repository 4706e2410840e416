"""The demonstration GUI's configuration: one schema for `peppertrace.core.config`.

`load_gui_config(path)` is `core.config.load_config(path, SCHEMA)` plus what a schema cannot
say: button shortcuts are merged over the defaults (a file names only the ones it changes),
the record check boxes must include the ones ticked at start, and data_dir is expanded.
"""
import os

from peppertrace.core.config import (ConfigError, check_config, describe as describe_schema,
                                     load_config, positive, ros_name)
from peppertrace.core.addresses import parse_port
from peppertrace.core.interfaces import InterfaceError
from peppertrace.core.record_topics import KINDS
from peppertrace.io.inputs.keyboard import DEFAULT_KEY_BINDINGS, KeyBindings
from peppertrace.core import topics

__all__ = ["ConfigError", "SCHEMA", "check", "load_gui_config", "describe"]

DEFAULT_BUTTON_SHORTCUTS = {
    "connect": "Ctrl+K", "disconnect": "Ctrl+Shift+K",
    "start_demonstrate": "F5", "stop_demonstrate": "Shift+F5",
    "start_record": "F6", "stop_record": "Shift+F6",
    "start_replay": "F7", "stop_replay": "Shift+F7",
    "browse": "Ctrl+O", "clear_log": "Ctrl+L",
    "list_demos": "F9", "replay_demo": "Ctrl+P", "rename_demo": "F2", "delete_demo": "Del",
    "filter_1": "Alt+1", "filter_2": "Alt+2", "filter_3": "Alt+3", "filter_4": "Alt+4",
    "filter_5": "Alt+5", "filter_6": "Alt+6",
}


def _shortcuts(value):
    unknown = sorted(set(value) - set(DEFAULT_BUTTON_SHORTCUTS))
    if unknown:
        return (f"unknown button(s) {unknown}: name one of "
                f"{', '.join(DEFAULT_BUTTON_SHORTCUTS)}")
    bad = [k for k, v in value.items() if not isinstance(v, str)]
    return f"shortcuts of {bad} must be key sequences like 'Ctrl+K'" if bad else None


def _key_bindings(value):
    try:
        KeyBindings(value)
    except InterfaceError as exc:  # names the key or the command at fault
        return str(exc)
    return None


def _kinds(value):
    bad = [k for k in value if k not in KINDS]
    return (f"{bad} are not the recorder's data kinds: use {', '.join(KINDS)}" if bad
            else None)


def _size(value):
    ok = len(value) == 2 and all(isinstance(v, int) and v > 0 for v in value)
    return None if ok else "must be [width, height] in pixels, e.g. [1600, 980]"


SCHEMA = {
    "gui_system_logs_topic": (str, topics.SYSTEM_LOGS, "messages shown in the log box", ros_name),
    "gui_commands_topic": (str, topics.GUI_COMMANDS, "where the buttons' commands are published",
                           ros_name),
    "skeletal_model_feed_topic": (str, topics.SKELETON_FEED,
                                  "camera image with the skeleton drawn (bgr8)", ros_name),
    "skeletal_model_status_topic": (str, topics.SKELETAL_STATUS,
                                    "latched JSON of the skeletal model (its current filter)",
                                    ros_name),
    "joint_angles_topic": (str, topics.JOINT_ANGLES, "commanded ten arm angles",
                           ros_name),
    "head_command_topic": (str, topics.HEAD_COMMAND, "commanded head (HeadYaw, HeadPitch)",
                           ros_name),
    "left_hand_command_topic": (str, topics.LEFT_HAND_COMMAND, "commanded left hand (LHand)",
                                ros_name),
    "right_hand_command_topic": (str, topics.RIGHT_HAND_COMMAND,
                                 "commanded right hand (RHand)", ros_name),
    "skeletal_model_events_topic": (str, topics.SKELETAL_EVENTS,
                                    "the skeletal model's events (which arm is found or lost)",
                                    ros_name),
    "joint_states_topic": (str, topics.JOINT_STATES, "measured joint angles of the robot",
                           ros_name),
    "state_topic": (str, topics.STATE, "latched statechart state and allowed commands",
                    ros_name),
    "demos_topic": (str, topics.RECORDINGS, "latched list of recorded demos", ros_name),
    "data_dir": (str, "~/peppertrace_demos",
                 "where BROWSE opens: the recorder's data_dir (launch arg data_dir overrides)"),
    "robot_ip": (str, "sim", "robot address shown at start; 'sim' is the simulated Pepper "
                 "(launch arg robot_ip overrides)"),
    "robot_port": (int, 9559, "robot NAOqi port shown at start (launch arg robot_port "
                   "overrides)", lambda v: None if 1 <= v <= 65535 else "must be 1-65535"),
    "plot_window_s": (float, 10.0, "seconds of history in the live plots", positive),
    "redraw_hz": (float, 30.0, "upper bound of the plots' redraw rate", positive),
    "max_sample_rate_hz": (float, 100.0, "fastest expected joint topic; sizes the buffers",
                           positive),
    "limit_margin_rad": (float, 0.02, "a joint this close to a limit is highlighted"),
    "log_max_lines": (int, 2000, "older log lines are dropped", positive),
    "record_kinds": (list, list(KINDS), "check boxes in the Record group (the recorder's data "
                     "kinds)", _kinds),
    "record_default": (list, ["estimated_angles", "measured_angles"], "kinds checked at start",
                       _kinds),
    "default_filter": (str, "none", "filter selected until the skeletal model names one"),
    "button_shortcuts": (dict, DEFAULT_BUTTON_SHORTCUTS,
                         "Qt key sequence per button; buttons not named keep their default",
                         _shortcuts),
    "key_bindings": (dict, dict(DEFAULT_KEY_BINDINGS),
                     "key name -> command, the same as the recorder's inputs.keyboard.bindings "
                     "(one character, space, esc, enter, tab, up, f1...)", _key_bindings),
    "window_size": (list, [1600, 980], "initial width and height in pixels", _size),
}


def check(values, source="<gui config>"):
    """A checked, completed config from a mapping; ConfigError naming the key and the fix."""
    out = check_config(values, SCHEMA, source)
    shortcuts = dict(DEFAULT_BUTTON_SHORTCUTS)
    shortcuts.update(out["button_shortcuts"])
    out["button_shortcuts"] = shortcuts
    out["key_bindings"] = dict(out["key_bindings"])
    out["record_kinds"] = list(out["record_kinds"])
    out["record_default"] = list(out["record_default"])
    out["window_size"] = list(out["window_size"])
    unknown = sorted(set(out["record_default"]) - set(out["record_kinds"]))
    if unknown:
        raise ConfigError(f"{source}: record_default names {unknown}, which are not in "
                          f"record_kinds {out['record_kinds']}: add them there or untick them")
    out["data_dir"] = os.path.expanduser(out["data_dir"])
    return out


def load_gui_config(path=None):
    """Checked config from a YAML file (None: the defaults)."""
    if path is None:
        return check({})
    return check(load_config(path, SCHEMA), os.fspath(path))


def describe():
    """Markdown table of the keys (for the README)."""
    return describe_schema(SCHEMA)


OVERRIDES = ("robot_ip", "robot_port", "data_dir")


def apply_overrides(config, source="launch argument", **values):
    """`config` with the launch arguments robot_ip, robot_port, data_dir that are not empty.

    They arrive as text (or an int, however roslaunch typed them); a bad port is a
    ConfigError naming the argument.
    """
    out = dict(config)
    for key, value in values.items():
        if key not in OVERRIDES:
            raise ConfigError(f"{source} {key!r} is not an override: use {', '.join(OVERRIDES)}")
        text = "" if value is None else str(value).strip()
        if not text:
            continue
        if key == "robot_port":
            try:
                out[key] = parse_port(value)
            except ValueError:
                raise ConfigError(f"{source} robot_port:={text[:20]} is not a port: use a "
                                  "number from 1 to 65535 (NAOqi listens on 9559)") from None
        elif key == "data_dir":
            out[key] = os.path.expanduser(text)
        else:
            out[key] = text
    return out
