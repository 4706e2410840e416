"""The demonstration GUI's configuration: one schema (key -> (type, default, description)).

`load_gui_config` is a small local loader; when `peppertrace.core.config.load_config(path,
schema)` lands, `load_gui_config` becomes a call to it with SCHEMA.
"""
import os
from pathlib import Path

import yaml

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
# The recorder's keyboard and pedal bindings (most pedals send ordinary key presses), so they
# also work while the window has the keyboard focus.
DEFAULT_KEY_BINDINGS = {
    "TOGGLE_RECORD": ["Space", "PgDown"],
    "TOGGLE_DEMONSTRATE": ["D", "PgUp"],
    "REPLAY_LAST": ["R"],
    "STOP_ALL": ["Escape"],
}

SCHEMA = {
    "gui_system_logs_topic": (str, "/gui/system_logs", "messages shown in the log box"),
    "gui_commands_topic": (str, "/gui/commands", "where the buttons' commands are published"),
    "skeletal_model_feed_topic": (str, "/mediapipe/image_feed",
                                  "camera image with the skeleton drawn (bgr8)"),
    "joint_angles_topic": (str, "/peppertrace/joint_angles", "commanded ten arm angles"),
    "joint_states_topic": (str, "/joint_states", "measured joint angles of the robot"),
    "state_topic": (str, "/peppertrace/state", "latched statechart state and allowed commands"),
    "demos_topic": (str, "/peppertrace/demos", "latched list of recorded demos"),
    "data_dir": (str, "~/peppertrace_data", "where BROWSE opens (the recorder's data_dir)"),
    "robot_ip": (str, "127.0.0.1", "robot address shown at start"),
    "robot_port": (int, 9559, "robot NAOqi port shown at start"),
    "plot_window_s": (float, 10.0, "seconds of history in the live plots"),
    "redraw_hz": (float, 30.0, "upper bound of the plots' redraw rate"),
    "max_sample_rate_hz": (float, 100.0, "fastest expected joint topic; sizes the buffers"),
    "limit_margin_rad": (float, 0.02, "a joint this close to a limit is highlighted"),
    "log_max_lines": (int, 2000, "older log lines are dropped"),
    "record_kinds": (list, ["estimated_angles", "measured_angles", "camera", "skeleton_feed"],
                     "check boxes in the Record group (the recorder's data kinds)"),
    "record_default": (list, ["estimated_angles", "measured_angles"],
                       "kinds checked at start"),
    "default_filter": (str, "none", "filter selected until the state names one"),
    "button_shortcuts": (dict, DEFAULT_BUTTON_SHORTCUTS, "Qt key sequence per button"),
    "key_bindings": (dict, DEFAULT_KEY_BINDINGS,
                     "command -> list of keys (recorder's keyboard and pedal bindings)"),
    "window_size": (list, [1600, 980], "initial width and height in pixels"),
}


class ConfigError(ValueError):
    """A config file that cannot be used; the message names the key and the fix."""


def defaults():
    return {k: _copy(d) for k, (_, d, _) in SCHEMA.items()}


def _copy(value):
    if isinstance(value, dict):
        return {k: _copy(v) for k, v in value.items()}
    if isinstance(value, list):
        return list(value)
    return value


def check(values, source="config"):
    """Fill defaults and check types; ConfigError for unknown keys or wrong types."""
    values = dict(values or {})
    unknown = sorted(set(values) - set(SCHEMA))
    if unknown:
        raise ConfigError(f"{source}: unknown key(s) {unknown}; known keys: {sorted(SCHEMA)}")
    out = defaults()
    for key, value in values.items():
        kind, default, _ = SCHEMA[key]
        if kind is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
            raise ConfigError(f"{source}: '{key}' must be {kind.__name__}, got {value!r} "
                              f"(default {default!r})")
        if kind is dict:
            merged = _copy(default)
            merged.update(value)
            value = merged
        out[key] = value
    if out["redraw_hz"] <= 0 or out["plot_window_s"] <= 0:
        raise ConfigError(f"{source}: redraw_hz and plot_window_s must be positive")
    unknown_kinds = sorted(set(out["record_default"]) - set(out["record_kinds"]))
    if unknown_kinds:
        raise ConfigError(f"{source}: record_default names {unknown_kinds}, which are not in "
                          f"record_kinds {out['record_kinds']}")
    out["data_dir"] = os.path.expanduser(out["data_dir"])
    return out


def load_gui_config(path=None):
    """Checked config from a YAML file (None: the defaults)."""
    if path is None:
        return check({})
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except OSError as exc:
        raise ConfigError(f"cannot read GUI config {path}: {exc.strerror}; "
                          "pass an existing file as ~config") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"GUI config {path} is not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"GUI config {path} must be a mapping of keys to values")
    return check(data, str(path))


def describe():
    """Markdown table of the keys (for the README)."""
    rows = ["| key | type | default | description |", "|---|---|---|---|"]
    for key, (kind, default, text) in SCHEMA.items():
        shown = "see module" if isinstance(default, dict) else repr(default)
        rows.append(f"| {key} | {kind.__name__} | {shown} | {text} |")
    return "\n".join(rows)
