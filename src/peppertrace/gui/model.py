"""What the window shows, computed from the messages (no Qt, no ROS): commands, state, logs.

The strings built here are the GUI's half of the /gui/commands grammar (docs/ARCHITECTURE.md).
"""
import fnmatch
import ipaddress
import json
import re
from dataclasses import dataclass, field

RECORD_KINDS = ("estimated_angles", "measured_angles", "camera", "skeleton_feed")

# Characters that would break the comma/bracket grammar of /gui/commands.
_BAD_NAME = re.compile(r"[,\[\]\s/\\]")


def filter_names():
    """The filter registry's names; the only place that knows about the fallback list."""
    try:
        from peppertrace.core.filters import filter_names as registry
    except ImportError:  # the registry is merged separately; keep the GUI usable until then
        return ("none", "mean", "butterworth", "biological", "one_euro")
    return tuple(registry())


# ------------------------------------------------------------------------------- commands
def connect_command(ip, port):
    """`CONNECT,<ip>,<port>`; raises ValueError with a message for the user."""
    ip = ip.strip()
    port = port.strip()
    if not ip or "," in ip or " " in ip:
        raise ValueError(f"robot IP '{ip}' is not valid: enter an address like 192.168.1.10")
    try:
        ipaddress.ip_address(ip)
    except ValueError:
        if not re.fullmatch(r"[A-Za-z0-9.-]+", ip):
            raise ValueError(f"robot IP '{ip}' is neither an IP address nor a host name: "
                             "enter an address like 192.168.1.10") from None
    if not port.isdigit() or not 1 <= int(port) <= 65535:
        raise ValueError(f"robot port '{port}' is not a number from 1 to 65535: "
                         "NAOqi listens on 9559 by default")
    return f"CONNECT,{ip},{int(port)}"


def record_command(kinds):
    """`RECORD[<kind>,<kind>...]` in RECORD_KINDS order, whatever order `kinds` has."""
    chosen = [k for k in RECORD_KINDS if k in set(kinds)]
    chosen += sorted(set(kinds) - set(RECORD_KINDS))
    return "RECORD[" + ",".join(chosen) + "]"


def check_demo_name(name):
    """A demo name usable in the grammar, or ValueError saying what to change."""
    if not name or _BAD_NAME.search(name):
        raise ValueError(f"demo name '{name}' must not be empty nor contain commas, brackets, "
                         "slashes or spaces: use letters, digits, '-' and '_'")
    return name


def start_record_command(name):
    name = name.strip()
    if not name:
        return "START_RECORD"
    return "START_RECORD," + check_demo_name(name)


def start_replay_command(what):
    what = what.strip()
    if not what:
        raise ValueError("nothing to replay: enter a .bag path or a demo name, "
                         "or press BROWSE")
    if "," in what:
        raise ValueError(f"replay path '{what}' contains a comma, which /gui/commands cannot "
                         "carry: rename the file or pick the demo in the library")
    return "START_REPLAY," + what


def rename_command(old, new):
    return f"RENAME_DEMO,{check_demo_name(old)},{check_demo_name(new.strip())}"


def delete_command(name):
    return "DELETE_DEMO," + check_demo_name(name)


# ------------------------------------------------------------------------------- state
# Status lights from /peppertrace/state. State names are the recorder's (opaque here): each
# light takes the colour of the first pattern (fnmatch, case-insensitive) that matches any
# state. Adjust this table, not the code, when the statechart's names change.
OK, BUSY, OFF, ERROR, UNKNOWN = "ok", "busy", "off", "error", "unknown"
STATUS_LIGHTS = {
    "robot": [("*robot*lost*", ERROR), ("*robot*fail*", ERROR), ("*robot*error*", ERROR),
              ("*robot*disconnecting*", BUSY), ("*robot*disconnected*", OFF),
              ("*robot*connecting*", BUSY), ("*robot*connected*", OK)],
    "camera": [("*camera*lost*", ERROR), ("*camera*error*", ERROR), ("*camera*off*", OFF),
               ("*camera*ok*", OK), ("*camera*streaming*", OK)],
    "skeletal_model": [("*skeleton*lost*", ERROR), ("*person*lost*", BUSY),
                       ("*notdemonstrating*", OFF), ("*demonstrat*stopped*", OFF),
                       ("*person*found*", OK), ("*demonstrating*", OK)],
    "recording": [("*logger*error*", ERROR), ("*notrecording*", OFF), ("*recording*", OK)],
    "replay": [("*player*error*", ERROR), ("*player*stopped*", OFF), ("*notreplaying*", OFF),
               ("*player*idle*", OFF), ("*replaying*", OK), ("*player*playing*", OK)],
}
LIGHT_LABELS = {"robot": "Robot", "camera": "Camera", "skeletal_model": "Skeletal model",
                "recording": "Recording", "replay": "Replay"}


def light_colours(states, table=STATUS_LIGHTS):
    """{light: OK/BUSY/OFF/ERROR/UNKNOWN} for the given state names."""
    lowered = [s.lower() for s in states]
    out = {}
    for light, rules in table.items():
        out[light] = UNKNOWN
        for pattern, colour in rules:
            if any(fnmatch.fnmatchcase(s, pattern) for s in lowered):
                out[light] = colour
                break
    return out


NO_STATE_REASON = ("no state from demonstration_recorder yet (/peppertrace/state): "
                   "start it with roslaunch peppertrace demonstration_recorder.launch")


@dataclass
class StateView:
    """A parsed /peppertrace/state message."""
    states: list = field(default_factory=list)
    allowed: dict = field(default_factory=dict)
    filter: str = None
    received: bool = False

    def refusal(self, command):
        """None when `command` is allowed now, else the reason it is not (for a tooltip)."""
        if not self.received:
            return NO_STATE_REASON
        if command not in self.allowed:
            # The recorder did not say: let it through, the recorder refuses with a log line.
            return None
        reason = self.allowed[command]
        return None if reason is None else str(reason)


def parse_state(text):
    """StateView from the JSON text; ValueError naming what is wrong."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"/peppertrace/state is not JSON ({exc}): the recorder should publish "
                         '{"states": [...], "allowed": {...}}') from None
    if not isinstance(data, dict):
        raise ValueError("/peppertrace/state must be a JSON object with 'states' and 'allowed'")
    states = data.get("states", [])
    allowed = data.get("allowed", {})
    if not isinstance(states, list) or not isinstance(allowed, dict):
        raise ValueError("/peppertrace/state: 'states' must be a list and 'allowed' an object")
    filt = data.get("filter")
    return StateView([str(s) for s in states], dict(allowed),
                     filt if isinstance(filt, str) else None, True)


def permissive_state(commands):
    """Every command allowed: the unit-test sequence runs without a recorder."""
    return StateView(["UnitTest"], {c: None for c in commands}, None, True)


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
class DemoEntry:
    name: str
    date: str
    duration_s: float
    kinds: tuple
    bags: tuple


def parse_demos(text):
    """DemoEntry list from /peppertrace/demos JSON; ValueError naming what is wrong."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"/peppertrace/demos is not JSON ({exc})") from None
    if not isinstance(data, list):
        raise ValueError("/peppertrace/demos must be a JSON list of demos")
    out = []
    for item in data:
        if not isinstance(item, dict) or "name" not in item:
            raise ValueError(f"/peppertrace/demos entry {item!r} has no 'name'")
        try:
            duration = float(item.get("duration_s") or 0.0)
        except (TypeError, ValueError):
            duration = float("nan")
        out.append(DemoEntry(str(item["name"]), str(item.get("date", "")), duration,
                             tuple(item.get("kinds") or ()), tuple(item.get("bags") or ())))
    return out


def format_duration(seconds):
    if seconds != seconds:  # NaN
        return "?"
    if seconds < 60:
        return f"{seconds:.1f} s"
    return f"{int(seconds // 60)} min {seconds % 60:04.1f} s"
