"""Scripted sequences for the demo_script node: a YAML list of steps, checked at load.

    defaults: {record_s: 8}        # values for {placeholders}; the node's ~<key> params win
    timeout_s: 30                  # default timeout of every wait
    steps:
      - send: CONNECT,sim,9559                 # a command string (checked by the grammar)
      - wait_state: Robot_Connected_Idle       # an active state, or its last part (Tracking)
        timeout_s: 40
      - wait_allowed: START_DEMONSTRATE        # until the recorder would take the command
      - wait_message: /skeletal_model/status   # until a message arrives on the topic
      - wait_s: "{record_s}"                   # sleep
      - find_recording: demo                   # LIST_DEMOS; the newest complete recording of
                                               # demo (made during this run) -> {recording}
      - send: START_REPLAY,{recording}
      - wait_replay_end: {}                    # Player_Replaying, then Player_Stopped
      - wait_silent: /camera/color/image_raw   # until the topic has been quiet for quiet_s

A step is one mapping with exactly one action key and optional `timeout_s` / `quiet_s`.
"""
import re
from dataclasses import dataclass, field

from peppertrace.core import commands
from peppertrace.core.config import ConfigError, read_yaml_file

ACTIONS = ("send", "wait_state", "wait_allowed", "wait_message", "wait_s", "find_recording",
           "wait_replay_end", "wait_silent")
OPTIONS = {"timeout_s", "quiet_s"}
PLACEHOLDER = re.compile(r"\{([A-Za-z_][A-Za-z0-9_]*)\}")
# Filled while the script runs, so they may be used before they have a value at load time.
RUNTIME = {"recording"}


class ScriptError(ValueError):
    """A script that cannot run; the message names the step and the fix."""


@dataclass(frozen=True)
class Step:
    action: str
    value: object
    timeout_s: float
    quiet_s: float = 1.0
    number: int = 0

    def describe(self, values=None):
        shown = fill(self.value, values or {}, strict=False) if isinstance(self.value, str) else self.value
        return f"step {self.number}: {self.action} {shown}".rstrip()


@dataclass
class Script:
    steps: list
    defaults: dict = field(default_factory=dict)


def fill(text, values, strict=True):
    """Replace {name} from values; unknown names raise ScriptError (or stay, not strict)."""
    def one(m):
        name = m.group(1)
        if name in values:
            return str(values[name])
        if strict:
            raise ScriptError(f"placeholder {{{name}}} has no value: define it under "
                              f"'defaults' or as the node's ~{name} parameter")
        return m.group(0)
    return PLACEHOLDER.sub(one, text)


def state_active(states, name):
    """True when `name` is an active state, or the last part of one ('Tracking')."""
    return any(s == name or s.endswith("_" + name) for s in states or ())


def _positive(value, what, where):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ScriptError(f"{where}: {what} {value!r} is not a number of seconds") from None
    if not v > 0 or v != v:
        raise ScriptError(f"{where}: {what} must be more than 0 s, not {value!r}")
    return v


def parse_script(data, source="the demo script", overrides=None):
    """A checked Script from parsed YAML; `overrides` replace `defaults` values."""
    if not isinstance(data, dict) or not isinstance(data.get("steps"), list) or not data["steps"]:
        raise ScriptError(f"{source}: expected a mapping with a non-empty 'steps' list "
                          "(see config/demo_script.yaml)")
    unknown = set(data) - {"steps", "defaults", "timeout_s"}
    if unknown:
        raise ScriptError(f"{source}: unknown top-level key(s) {sorted(unknown)}: use steps, "
                          "defaults, timeout_s")
    defaults = dict(data.get("defaults") or {})
    defaults.update(overrides or {})
    timeout = _positive(data.get("timeout_s", 30.0), "timeout_s", source)
    steps = []
    for n, raw in enumerate(data["steps"], 1):
        where = f"{source}, step {n}"
        if not isinstance(raw, dict):
            raise ScriptError(f"{where}: a step is a mapping like {{send: CONNECT,sim}}, not "
                              f"{raw!r}")
        actions = [k for k in raw if k in ACTIONS]
        extra = set(raw) - set(ACTIONS) - OPTIONS
        if len(actions) != 1 or extra:
            raise ScriptError(f"{where}: needs exactly one of {', '.join(ACTIONS)} (and "
                              f"optionally timeout_s, quiet_s); got {sorted(raw)}")
        action = actions[0]
        value = raw[action]
        known = {**defaults, **{k: "" for k in RUNTIME}}
        if isinstance(value, str):
            fill(value, known)  # every placeholder must have a value somewhere
        if action == "send":
            if not isinstance(value, str):
                raise ScriptError(f"{where}: send takes a command string")
            if not PLACEHOLDER.search(value):
                try:
                    commands.parse(value)
                except commands.CommandError as exc:
                    raise ScriptError(f"{where}: {exc}") from None
        elif action == "wait_state":
            names = value if isinstance(value, list) else [value]
            if not names or not all(isinstance(v, str) and v for v in names):
                raise ScriptError(f"{where}: wait_state takes a state name or a list of them")
            value = tuple(names)
        elif action == "wait_allowed":
            if value not in commands.FORMS:
                raise ScriptError(f"{where}: wait_allowed takes a command name "
                                  f"({', '.join(commands.FORMS)})")
        elif action == "wait_s":
            value = _positive(fill(value, defaults) if isinstance(value, str) else value,
                              "wait_s", where)
        elif action == "find_recording":
            if not isinstance(value, str):
                raise ScriptError(f"{where}: find_recording takes a demo name")
            if not PLACEHOLDER.search(value):
                try:
                    commands.valid_name(value, "demo name")
                except commands.CommandError as exc:
                    raise ScriptError(f"{where}: {exc}") from None
        elif action == "wait_replay_end":
            value = None
        elif action in ("wait_silent", "wait_message"):
            if not isinstance(value, str) or not value.startswith("/"):
                raise ScriptError(f"{where}: {action} takes a global topic name")
        steps.append(Step(action, value,
                          _positive(raw.get("timeout_s", timeout), "timeout_s", where),
                          _positive(raw.get("quiet_s", 1.0), "quiet_s", where), n))
    return Script(steps, defaults)


def load_script(path, overrides=None):
    try:
        data = read_yaml_file(path, "demo script (script:=<file>)")
    except ConfigError as exc:
        raise ScriptError(str(exc)) from None
    return parse_script(data, str(path), overrides)


def newest_recording(demos, name):
    """The newest complete recording of demo `name` in a /peppertrace/demos listing, or None.

    Recording numbers only count up, so the newest is the one just made.
    """
    for demo in demos or ():
        if demo.get("name") != name:
            continue
        recs = [r for r in demo.get("recordings", ()) if not r.get("active")]
        if recs:
            return max(recs, key=lambda r: r.get("index", 0))
    return None
