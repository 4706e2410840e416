"""The command grammar (topics.GUI_COMMANDS): one small parser, never eval.

    CONNECT,<ip>,<port>        CONNECT,<ip> (port 9559)      CONNECT,sim
    DISCONNECT                 START_DEMONSTRATE             STOP_DEMONSTRATE
    RECORD[<kind or topic>, ...]                             (what to record)
    START_RECORD[,<name>]      STOP_RECORD
    START_REPLAY,<path to a recording, or a demo name>       STOP_REPLAY
    FILTER,<name>
    LIST_DEMOS                 DELETE_DEMO,<name>            RENAME_DEMO,<old>,<new>
    TOGGLE_RECORD              TOGGLE_DEMONSTRATE            REPLAY_LAST       STOP_ALL
    STATE                      (publish the state and the recent log lines again)

A command maps to a statechart trigger of the same name in lower case (FILTER goes to the
skeletal model and STATE to the recorder node, not the chart). Anything else is a
CommandError whose message names the accepted forms.
"""
import os
import re
from dataclasses import dataclass, field

from peppertrace.core.recordings import check_name

from .addresses import parse_port
from .interfaces import InterfaceError

MAX_LENGTH = 4096
# Linux's limits (PATH_MAX, NAME_MAX), in bytes: past them every file call fails.
PATH_MAX_BYTES = 4095
NAME_MAX_BYTES = 255
DEFAULT_PORT = 9559
TOPIC = re.compile(r"^/?[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*$")
KIND = re.compile(r"^[a-z][a-z0-9_]*$")

FORMS = {
    "CONNECT": "CONNECT,<ip>,<port>",
    "DISCONNECT": "DISCONNECT",
    "START_DEMONSTRATE": "START_DEMONSTRATE",
    "STOP_DEMONSTRATE": "STOP_DEMONSTRATE",
    "RECORD": "RECORD[<kind or topic>, ...]",
    "START_RECORD": "START_RECORD[,<name>]",
    "STOP_RECORD": "STOP_RECORD",
    "START_REPLAY": "START_REPLAY,<path or demo name>",
    "STOP_REPLAY": "STOP_REPLAY",
    "FILTER": "FILTER,<name>",
    "LIST_DEMOS": "LIST_DEMOS",
    "DELETE_DEMO": "DELETE_DEMO,<name>",
    "RENAME_DEMO": "RENAME_DEMO,<old>,<new>",
    "TOGGLE_RECORD": "TOGGLE_RECORD",
    "TOGGLE_DEMONSTRATE": "TOGGLE_DEMONSTRATE",
    "REPLAY_LAST": "REPLAY_LAST",
    "STOP_ALL": "STOP_ALL",
    "STATE": "STATE",
}
#: Commands a node answers itself; every other one is a statechart trigger.
NOT_CHART = {"FILTER", "STATE"}
NO_ARGUMENTS = {"DISCONNECT", "START_DEMONSTRATE", "STOP_DEMONSTRATE", "STOP_RECORD",
                "STOP_REPLAY", "LIST_DEMOS", "TOGGLE_RECORD", "TOGGLE_DEMONSTRATE",
                "REPLAY_LAST", "STOP_ALL", "STATE"}


class CommandError(ValueError):
    """A command that is not in the grammar; the message says which forms are accepted."""


@dataclass(frozen=True)
class Command:
    name: str                 # the command word, e.g. START_RECORD
    args: dict = field(default_factory=dict)

    @property
    def trigger(self):
        return self.name.lower()


def accepted_forms():
    return ", ".join(FORMS.values())


def _printable(text):
    return "".join(c if c.isprintable() else "?" for c in text)


def describe(text):
    """The first 60 characters of a command as it may be shown in a log line."""
    text = str(text)
    return _printable(text[:60]) + ("..." if len(text) > 60 else "")


def _fail(text, problem):
    raise CommandError(f"bad command '{describe(text)}': {problem}")


def valid_name(name, what="name"):
    """A demo name, by the demo library's own rule (never a path, never '..')."""
    try:
        return check_name(name, what)
    except InterfaceError as exc:
        raise CommandError(str(exc)) from None


def _port(text, raw):
    try:
        return parse_port(raw)
    except ValueError as exc:
        _fail(text, str(exc))


def check_path(text, path):
    """Refuse a START_REPLAY path the file system could not take, before anything opens it:
    too long in bytes (whole or one part), or `~user` for a user this host does not know."""
    try:
        raw = path.encode("utf-8")
    except UnicodeEncodeError:
        _fail(text, "the path is not valid UTF-8 text")
    if len(raw) > PATH_MAX_BYTES:
        _fail(text, f"the path is {len(raw)} bytes long, over the {PATH_MAX_BYTES} a path may "
                    "have: name a demo, or a .bag inside data_dir")
    for part in path.split("/"):
        size = len(part.encode("utf-8"))
        if size > NAME_MAX_BYTES:
            _fail(text, f"'{_printable(part)[:40]}...' in the path is {size} bytes long, over "
                        f"the {NAME_MAX_BYTES} a file name may have: name a demo, or a .bag "
                        "inside data_dir")
    if path.startswith("~"):
        user = path[1:].split("/", 1)[0]
        try:
            expanded = os.path.expanduser(path)
        except (KeyError, OSError, RuntimeError):
            expanded = path
        if expanded.startswith("~"):
            who = f"user '{_printable(user)[:40]}'" if user else "this user"
            _fail(text, f"'~{_printable(user)[:40]}' cannot be expanded: {who} has no home "
                        "folder here; give the full path, or a demo name")
    return path


def parse(text):
    """Parse one command string into a Command, or raise CommandError."""
    if not isinstance(text, str):
        raise CommandError("a command is a text string")
    if len(text) > MAX_LENGTH:
        raise CommandError(f"command of {len(text)} characters is longer than {MAX_LENGTH}: "
                           f"accepted forms are {accepted_forms()}")
    stripped = text.strip()
    if not stripped:
        raise CommandError(f"empty command: accepted forms are {accepted_forms()}")
    if any(not c.isprintable() for c in stripped):
        _fail(text, "contains control characters")

    if stripped.startswith("RECORD[") or stripped == "RECORD":
        return _parse_record(text, stripped)
    word, _, rest = stripped.partition(",")
    word = word.strip()
    if word not in FORMS:
        _fail(text, f"unknown command '{_printable(word)[:30]}'; accepted forms are "
                    f"{accepted_forms()}")
    if word in NO_ARGUMENTS:
        if _:
            _fail(text, f"{word} takes no arguments")
        return Command(word)
    parts = [p.strip() for p in rest.split(",")] if _ else []
    if word == "CONNECT":
        if not parts or not parts[0]:
            _fail(text, f"missing robot address; use {FORMS['CONNECT']} (or CONNECT,sim)")
        if len(parts) > 2:
            _fail(text, f"too many fields; use {FORMS['CONNECT']}")
        port = _port(text, parts[1]) if len(parts) == 2 else DEFAULT_PORT
        return Command(word, {"ip": parts[0], "port": port})
    if word == "START_RECORD":
        if not parts:
            return Command(word, {"name": None})
        if len(parts) != 1:
            _fail(text, f"use {FORMS['START_RECORD']}")
        return Command(word, {"name": valid_name(parts[0], "demo name")})
    if word == "START_REPLAY":
        what = rest.strip()   # a path may hold commas; everything after the first one
        if not what:
            _fail(text, f"missing recording; use {FORMS['START_REPLAY']}")
        return Command(word, {"what": check_path(text, what)})
    if word == "FILTER":
        if len(parts) != 1 or not KIND.match(parts[0] or ""):
            _fail(text, f"use {FORMS['FILTER']} with a filter name such as one_euro")
        return Command(word, {"name": parts[0]})
    if word == "DELETE_DEMO":
        if len(parts) != 1:
            _fail(text, f"use {FORMS['DELETE_DEMO']}")
        return Command(word, {"name": valid_name(parts[0], "demo name")})
    # RENAME_DEMO
    if len(parts) != 2:
        _fail(text, f"use {FORMS['RENAME_DEMO']}")
    return Command(word, {"old": valid_name(parts[0], "demo name"),
                          "new": valid_name(parts[1], "demo name")})


def _parse_record(text, stripped):
    if not (stripped.startswith("RECORD[") and stripped.endswith("]")):
        _fail(text, f"use {FORMS['RECORD']}, e.g. RECORD[estimated_angles, /joint_states]")
    items = []
    for raw in stripped[len("RECORD["):-1].split(","):
        item = raw.strip().strip("'\"").strip()
        if not item:
            continue
        if not (TOPIC.match(item) and "/" in item) and not KIND.match(item):
            _fail(text, f"'{_printable(item)[:40]}' is neither a data kind nor a topic name")
        items.append(item if not ("/" in item and not item.startswith("/")) else "/" + item)
    if not items:
        _fail(text, f"nothing to record; use {FORMS['RECORD']}")
    return Command("RECORD", {"selection": items})


def format_command(command):
    """The string form of a Command, for GUIs and input devices that send them."""
    args = command.args
    if command.name == "RECORD":
        return "RECORD[" + ",".join(args["selection"]) + "]"
    if command.name == "CONNECT":
        return f"CONNECT,{args['ip']},{args['port']}"
    return ",".join([command.name] + [str(v) for v in args.values() if v is not None])
