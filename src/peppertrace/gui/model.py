"""What the window shows, computed from the messages (no Qt, no ROS): commands, state, logs.

Command strings are built with the grammar's own `format_command` and parsed back before
they are sent, so the GUI can only send what the recorder accepts (docs/ARCHITECTURE.md).
"""
import fnmatch
import ipaddress
import math
import re
from dataclasses import dataclass, field

from peppertrace.core import commands, topics
from peppertrace.core.addresses import SIM_ADDRESS, parse_port
from peppertrace.core.commands import Command, CommandError, format_command
from peppertrace.core.recordings import topic_to_what
from peppertrace.core.filters import filter_names as _registry
from peppertrace.core.record_topics import DEFAULT_TOPICS, KINDS, OPTIONAL_ROLES
from peppertrace.gui import messages

RECORD_KINDS = tuple(KINDS)


def filter_names():
    """The filter registry's names, in its order (the radio buttons)."""
    return tuple(_registry())


# ------------------------------------------------------------------------------- commands
def _checked(command):
    """The string of `command`, parsed back: a string the grammar refuses is a bug here."""
    text = format_command(command)
    commands.parse(text)
    return text


def connect_command(ip, port):
    """`CONNECT,<ip>,<port>`; raises ValueError with a message for the user."""
    ip = ip.strip()
    port = port.strip()
    if not ip or "," in ip or " " in ip:
        raise ValueError(f"robot IP '{ip}' is not valid: enter an address like 192.168.1.10 "
                         f"(or '{SIM_ADDRESS}' for the simulated Pepper)")
    try:
        ipaddress.ip_address(ip)
    except ValueError:
        if not re.fullmatch(r"[A-Za-z0-9.-]+", ip):
            raise ValueError(f"robot IP '{ip}' is neither an IP address nor a host name: "
                             "enter an address like 192.168.1.10") from None
    return _checked(Command("CONNECT", {"ip": ip, "port": parse_port(port)}))


def record_command(kinds):
    """`RECORD[<kind>,<kind>...]` in RECORD_KINDS order, whatever order `kinds` has."""
    chosen = [k for k in RECORD_KINDS if k in set(kinds)]
    chosen += sorted(set(kinds) - set(RECORD_KINDS))
    if not chosen:
        raise ValueError("nothing is ticked to record: tick at least one box in the Record "
                         "group (estimated angles records what the robot is told to do)")
    return _checked(Command("RECORD", {"selection": chosen}))


def check_demo_name(name):
    """A demo name the grammar accepts, or ValueError saying what to change."""
    try:
        return commands.valid_name(name, "demo name")
    except CommandError as exc:
        raise ValueError(str(exc)) from None


def start_record_command(name):
    name = name.strip()
    return _checked(Command("START_RECORD", {"name": check_demo_name(name) if name else None}))


def start_replay_command(what):
    """`START_REPLAY,<what>`: a .bag path, a demo name or a recording `<demo>/demo_<N>`."""
    what = what.strip()
    if not what:
        raise ValueError("nothing to replay: enter a .bag path or a demo name, "
                         "or press BROWSE")
    return _checked(Command("START_REPLAY", {"what": what}))


def rename_command(old, new):
    return _checked(Command("RENAME_DEMO", {"old": check_demo_name(old),
                                            "new": check_demo_name(new.strip())}))


def delete_command(name):
    return _checked(Command("DELETE_DEMO", {"name": check_demo_name(name)}))


def filter_command(name):
    return _checked(Command("FILTER", {"name": name}))


# ------------------------------------------------------------------------------- keys
# The recorder's key names (peppertrace.io.inputs.keyboard) as Qt key sequences, so one
# bindings table drives the terminal and the window.
_QT_KEYS = {"space": "Space", "esc": "Escape", "enter": "Return", "tab": "Tab",
            "backspace": "Backspace", "up": "Up", "down": "Down", "left": "Left",
            "right": "Right", **{f"f{i}": f"F{i}" for i in range(1, 13)}}


def qt_key_sequence(name):
    """The QKeySequence text for a recorder key name (`d` -> `D`, `D` -> `Shift+D`)."""
    if name in _QT_KEYS:
        return _QT_KEYS[name]
    if len(name) == 1 and name.isalpha():
        return f"Shift+{name}" if name.isupper() else name.upper()
    if len(name) == 1:
        return name
    raise ValueError(f"key {name!r} is not a key name of peppertrace.io.inputs.keyboard")


# ------------------------------------------------------------------------------- state
# Status lights from /peppertrace/state. Each light takes the colour of the first rule whose
# pattern (fnmatch, case-sensitive) matches an active state name (the chart's short names,
# one per region: Robot_*, Logger_*, Player_*); "*" is the light's colour when no other
# rule matches. A test runs the real chart through every configuration against this table.
OK, BUSY, OFF, ERROR, UNKNOWN = "ok", "busy", "off", "error", "unknown"
DEMONSTRATING = "Robot_Connected_Demonstrating_"
STATUS_LIGHTS = {
    "robot": [("Robot_Disconnected", OFF), ("Robot_Connecting", BUSY),
              ("Robot_Connected*", OK)],
    "skeletal_model": [(DEMONSTRATING + "Tracking", OK), (DEMONSTRATING + "PersonLost", BUSY),
                       (DEMONSTRATING + "CameraLost", ERROR), ("*", OFF)],
    "recording": [("Logger_Recording", OK), ("Logger_NotRecording", OFF)],
    "replay": [("Player_Replaying", OK), ("Player_Stopped", OFF)],
    # Then the state's "camera" key (CAMERA_VALUES) when the recorder sends it.
    "camera": [(DEMONSTRATING + "CameraLost", ERROR)],
}
CAMERA_VALUES = {"ok": OK, "no frames": BUSY}
# Without the key: in Tracking or PersonLost the chart has not seen the camera go.
CAMERA_FALLBACK = [(DEMONSTRATING + "Tracking", OK), (DEMONSTRATING + "PersonLost", OK)]
LIGHT_LABELS = {"robot": "Robot", "camera": "Camera", "skeletal_model": "Skeletal model",
                "recording": "Recording", "replay": "Replay"}
LIGHT_MEANING = {
    "robot": {OK: "connected", BUSY: "connecting", OFF: "disconnected"},
    "camera": {OK: "frames arriving", BUSY: "no frames (is the camera or video driver "
               "running?)", ERROR: "camera lost while demonstrating"},
    "skeletal_model": {OK: "tracking a person", BUSY: "demonstrating, no person in view",
                       ERROR: "demonstrating, camera lost", OFF: "not demonstrating"},
    "recording": {OK: "recording", OFF: "not recording"},
    "replay": {OK: "replaying", OFF: "stopped"},
}


def _rule_colour(rules, states):
    for pattern, colour in rules:
        if any(fnmatch.fnmatchcase(s, pattern) for s in states):
            return colour
    return UNKNOWN


def light_colours(states, camera=None, table=STATUS_LIGHTS):
    """{light: OK/BUSY/OFF/ERROR/UNKNOWN} for the active state names and the camera key."""
    out = {light: _rule_colour(rules, states) for light, rules in table.items()}
    if out.get("camera") == UNKNOWN:
        if camera is not None:
            out["camera"] = CAMERA_VALUES.get(camera, UNKNOWN)
        else:
            out["camera"] = _rule_colour(CAMERA_FALLBACK, states)
    return out


def light_tooltip(light, colour):
    meaning = LIGHT_MEANING.get(light, {}).get(colour)
    if meaning is None:
        meaning = "no state from the recorder yet" if colour == UNKNOWN else colour
    return f"{LIGHT_LABELS.get(light, light)}: {meaning}"


NO_STATE_REASON = ("no state from demonstration_recorder yet (/peppertrace/state): "
                   "start it with roslaunch peppertrace demonstration_recorder.launch")


@dataclass
class StateView:
    """A parsed /peppertrace/state message."""
    states: list = field(default_factory=list)
    allowed: dict = field(default_factory=dict)
    filter: str = None
    received: bool = False
    camera: str = None

    def refusal(self, command):
        """None when `command` is allowed now, else the reason it is not (for a tooltip)."""
        if not self.received:
            return NO_STATE_REASON
        if command not in self.allowed:
            # The recorder did not say: let it through, the recorder refuses with a log line.
            return None
        reason = self.allowed[command]
        return None if reason is None else str(reason)

    def lights(self):
        if not self.received:
            return {light: UNKNOWN for light in STATUS_LIGHTS}
        return light_colours(self.states, self.camera)


def parse_state(text):
    """StateView from the JSON text; ValueError naming what is wrong."""
    topic = topics.STATE
    data = messages.load_json(text, topic)
    if not isinstance(data, dict):
        raise ValueError(f"{topic} must be a JSON object with 'states' and 'allowed'")
    states = messages.text_list(data, "states", topic)
    allowed = data.get("allowed", {})
    if not isinstance(allowed, dict) or not all(
            isinstance(v, str) or v is None for v in allowed.values()):
        raise ValueError(f"{topic}: 'allowed' must map each command to null or a reason text")
    return StateView(states, dict(allowed), messages.text_field(data, "filter", topic), True,
                     messages.text_field(data, "camera", topic))


def permissive_state(names):
    """Every command allowed: the unit-test sequence runs without a recorder."""
    return StateView(["UnitTest"], {c: None for c in names}, None, True)


def skeletal_filter(text):
    """The current filter's name from /skeletal_model/status JSON (None if it names none);
    ValueError naming what is wrong."""
    topic = topics.SKELETAL_STATUS
    data = messages.load_json(text, topic, non_finite_as_null=True)
    if not isinstance(data, dict):
        raise ValueError(f"{topic} must be a JSON object of counters and 'filter'")
    return messages.text_field(data, "filter", topic)


# ------------------------------------------------------------------------------- logs
LOG_COLOURS = {"INFO": "#d0d0d0", "WARN": "#f0b400", "ERROR": "#ff5050", "DEBUG": "#8a8a8a"}
_LOG_LEVEL = re.compile(r"^\s*\[\s*(INFO|WARN|WARNING|ERROR|FATAL|DEBUG)\s*\]", re.IGNORECASE)


def log_level(line):
    """INFO, WARN, ERROR or DEBUG from a `[LEVEL] [Component] text` line (INFO if none)."""
    m = _LOG_LEVEL.match(line)
    if not m:
        return "INFO"
    level = m.group(1).upper()
    return {"WARNING": "WARN", "FATAL": "ERROR"}.get(level, level)


# ------------------------------------------------------------------------------- demos
@dataclass
class RecordingEntry:
    """One recording of /peppertrace/demos (core/recordings.py's RecordingInfo.to_dict)."""
    demo: str
    index: int
    ref: str
    date: str
    duration_s: float   # None: unknown (bag index unread)
    whats: tuple
    paths: tuple
    active: bool = False


def parse_demos(text):
    """RecordingEntry list (demo by demo, oldest recording first) from /peppertrace/demos JSON.

    ValueError naming what is wrong; the format is core.recordings's DemoInfo.to_dict().
    """
    topic = topics.RECORDINGS
    data = messages.load_json(text, topic)
    if not isinstance(data, list):
        raise ValueError(f"{topic} must be a JSON list of demos")
    out = []
    for demo in data:
        if not isinstance(demo, dict) or not isinstance(demo.get("name"), str):
            raise ValueError(f"{topic} entry {str(demo)[:80]} has no 'name'")
        recordings = demo.get("recordings")
        if not isinstance(recordings, list):
            raise ValueError(f"{topic}: demo '{demo['name'][:60]}' has no 'recordings' "
                             "list (is the recorder older than the GUI?)")
        where = f"{topic}: a recording of '{demo['name'][:60]}'"
        for rec in recordings:
            if not isinstance(rec, dict):
                raise ValueError(f"{where} is not an object")
            index = messages.int_field(rec, "index", where)
            name = messages.text_field(rec, "demo", where) or demo["name"]
            out.append(RecordingEntry(
                name, index, messages.text_field(rec, "ref", where) or f"{name}/demo_{index}",
                messages.text_field(rec, "date", where) or "",
                messages.number_field(rec, "duration", where),
                tuple(messages.text_list(rec, "whats", where)),
                tuple(messages.text_list(rec, "paths", where)),
                messages.bool_field(rec, "active", where)))
    return out


def summarise_whats(whats):
    """The data kinds a recording holds in full (by their default topics), then other whats."""
    rest = list(dict.fromkeys(whats))
    kinds = []
    for kind, roles in KINDS.items():
        parts = [topic_to_what(DEFAULT_TOPICS[r]) for r in roles]
        needed = [topic_to_what(DEFAULT_TOPICS[r]) for r in roles if r not in OPTIONAL_ROLES]
        if all(p in rest for p in needed):
            kinds.append(kind)
            rest = [w for w in rest if w not in parts]
    return kinds + rest


def format_duration(seconds):
    if seconds is None or not math.isfinite(seconds):  # unknown, NaN or infinite
        return "?"
    if seconds < 60:
        return f"{seconds:.1f} s"
    return f"{int(seconds // 60)} min {seconds % 60:04.1f} s"
