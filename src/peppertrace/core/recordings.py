"""The demonstration library on disk: `<data_dir>/<demo_name>/demo_<N>_<what>.bag`.

Pure filesystem logic (no rosbag): naming, the next free recording number, listing, deleting
(into `<data_dir>/.trash/`) and renaming. Every path built from user input is checked to stay
inside data_dir, because names arrive on the commands topic, which anyone on the ROS network
can publish to; for the same reason a delete is only a move into the trash, which
`purge_trash` empties after a configured number of days.
Reading a bag's index (duration, topics) is the ROS side's job; it comes in as `info_of`.
"""
import os
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

from peppertrace.core.interfaces import InterfaceError

# ASCII letters, digits, '_', '-' and '.', not starting with '.' or '-', so it can never be a
# path, a parent reference, a hidden file or an option, and never looks like another name
# (Unicode look-alikes). ASCII also makes 100 characters 100 bytes, under every file
# system's 255. Used with fullmatch: '$' would let a trailing newline through.
NAME_MAX = 100
_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,%d}" % (NAME_MAX - 1), re.ASCII)
TRASH = ".trash"
# A trash entry: `<seconds since the epoch>_<demo name>[_<n>]`, made by `delete_demo` only.
_TRASH_ENTRY = re.compile(r"(?P<stamp>[0-9]{1,12})_(?P<name>.+)", re.ASCII)
# demo_<N>_<what>.bag, also while rosbag still writes it (.bag.active) or after a crash.
BAG_FILE = re.compile(r"^demo_(?P<index>[1-9][0-9]{0,8})_(?P<what>.+?)\.bag(?P<active>\.active)?$")
_INDEXED = re.compile(r"^demo_(?P<index>[1-9][0-9]{0,8})_")
_RECORDING_REF = re.compile(r"^(?P<name>[^/]+)/demo_(?P<index>[1-9][0-9]{0,8})$")

NAME_RULE = (f"1 to {NAME_MAX} ASCII letters, digits, '_', '-' or '.', not starting with "
             "'.' or '-' and without '..'")


def check_name(name, what="demo name"):
    """Return `name` if it is a safe single directory name, else raise InterfaceError."""
    if not isinstance(name, str) or not _NAME.fullmatch(name) or ".." in name:
        shown = repr(name) if len(repr(name)) <= 60 else repr(name)[:57] + "..."
        raise InterfaceError(f"{what} {shown} is not allowed: use {NAME_RULE}")
    return name


def topic_to_what(topic):
    """The `<what>` part of a bag name for a topic, as in the spec's
    `demo_1_demonstration_recorder_unit_test.bag` for /demonstration_recorder/unit_test."""
    return topic.strip("/").replace("/", "_")


def _root(data_dir):
    return Path(data_dir).expanduser().resolve()


def inside(data_dir, path):
    """Resolve `path` (following links) and refuse anything not strictly inside data_dir."""
    root = _root(data_dir)
    target = Path(path).expanduser()
    if not target.is_absolute():
        target = root / target
    target = target.resolve()
    if target == root or not target.is_relative_to(root):
        raise InterfaceError(f"{str(path)[:200]!r} is outside the data directory {root}: "
                             "name a demo or a bag inside it")
    return target


def demo_dir(data_dir, name):
    return inside(data_dir, check_name(name))


def next_index(directory):
    """The recording number after every `demo_<N>_...` file in `directory` (1 when empty).

    Counting every file with that prefix (also .bag.active and reindex backups) means a new
    recording never overwrites an old one, whatever state the old one was left in.
    """
    used = [0]
    try:
        entries = os.listdir(directory)
    except FileNotFoundError:
        entries = []
    for entry in entries:
        m = _INDEXED.match(entry)
        if m:
            used.append(int(m.group("index")))
    return max(used) + 1


def bag_paths(directory, index, topics):
    """One bag per topic (spec 8.3: "Each recorded topic is saved to a different .bag file")."""
    paths = [Path(directory) / f"demo_{index}_{topic_to_what(t)}.bag" for t in topics]
    if len(set(paths)) != len(paths):
        raise InterfaceError(f"topics {list(topics)} give the same bag file name: "
                             "record topics whose names differ by more than '/' and '_'")
    return paths


@dataclass
class RecordingInfo:
    demo: str
    index: int
    paths: list
    whats: list
    date: float = 0.0              # seconds since the epoch (recording start when known)
    duration: float = None         # seconds, from the bag index when `info_of` was given
    topics: list = field(default_factory=list)
    messages: int = None
    active: bool = False           # still being written, or left by a recorder that died

    @property
    def ref(self):
        """How commands name this recording: `<demo>/demo_<N>`."""
        return f"{self.demo}/demo_{self.index}"

    def to_dict(self):
        return {"demo": self.demo, "index": self.index, "ref": self.ref,
                "paths": [str(p) for p in self.paths], "whats": list(self.whats),
                "date": time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(self.date)),
                "duration": self.duration, "topics": list(self.topics),
                "messages": self.messages, "active": self.active}


@dataclass
class DemoInfo:
    name: str
    path: Path
    recordings: list

    def to_dict(self):
        return {"name": self.name, "path": str(self.path),
                "recordings": [r.to_dict() for r in self.recordings]}


def recordings_in(directory, demo=None, info_of=None):
    """The recordings of one demo directory, oldest first."""
    directory = Path(directory)
    groups = {}
    try:
        entries = sorted(os.listdir(directory))
    except (FileNotFoundError, NotADirectoryError):
        return []
    for entry in entries:
        m = BAG_FILE.fullmatch(entry)
        path = directory / entry
        if not m or not path.is_file() or path.is_symlink():
            continue
        rec = groups.setdefault(int(m.group("index")), RecordingInfo(
            demo or directory.name, int(m.group("index")), [], []))
        rec.paths.append(path)
        rec.whats.append(m.group("what"))
        rec.active = rec.active or bool(m.group("active"))
    recordings = [groups[i] for i in sorted(groups)]
    for rec in recordings:
        rec.date = min(p.stat().st_mtime for p in rec.paths)
        if info_of is not None and not rec.active:
            _add_info(rec, info_of)
    return recordings


def _add_info(rec, info_of):
    starts, ends, topics, messages = [], [], [], 0
    for p in rec.paths:
        try:
            info = info_of(p)
        except Exception:  # noqa: BLE001 -- an unreadable bag must not hide the others
            continue
        if info.get("start") is not None:
            starts.append(info["start"])
            ends.append(info["end"])
        topics.extend(info.get("topics", []))
        messages += info.get("messages", 0)
    if starts:
        rec.date = min(starts)
        rec.duration = max(ends) - min(starts)
    rec.topics = sorted(set(topics))
    rec.messages = messages


def list_demos(data_dir, info_of=None):
    """Every demo directory under data_dir with its recordings, by name.

    `info_of(path)` (optional) returns {"start", "end", "topics", "messages"} for a bag.
    """
    root = _root(data_dir)
    demos = []
    try:
        entries = sorted(os.listdir(root))
    except FileNotFoundError:
        return []
    for entry in entries:
        path = root / entry
        if not path.is_dir() or path.is_symlink() or not _NAME.fullmatch(entry):
            continue
        recordings = recordings_in(path, entry, info_of)
        if recordings:
            demos.append(DemoInfo(entry, path, recordings))
    return demos


def parse_ref(ref):
    """`<demo>` or `<demo>/demo_<N>` -> (demo, N or None), names checked."""
    m = _RECORDING_REF.fullmatch(ref) if isinstance(ref, str) else None
    if m:
        return check_name(m.group("name")), int(m.group("index"))
    return check_name(ref), None


def latest_recording(data_dir, name, index=None):
    """The newest (or the `index`-th) complete recording of demo `name`, or None."""
    recordings = [r for r in recordings_in(demo_dir(data_dir, name), name) if not r.active]
    if index is not None:
        recordings = [r for r in recordings if r.index == index]
    return recordings[-1] if recordings else None


def trash_dir(data_dir):
    return _root(data_dir) / TRASH


def _trash_entry(data_dir, name, now):
    """A new, empty folder in the trash for one delete of demo `name`."""
    trash = trash_dir(data_dir)
    try:
        trash.mkdir(exist_ok=True)
        if trash.is_symlink() or not trash.is_dir():
            raise InterfaceError(f"{trash} is not a folder: move it away so deleted demos "
                                 "can be kept there")
        base = f"{int(now)}_{name}"
        for n in range(1000):
            entry = trash / (base if n == 0 else f"{base}_{n}")
            try:
                entry.mkdir()
                return entry
            except FileExistsError:
                continue
    except OSError as exc:
        raise InterfaceError(f"cannot use the trash folder {trash} ({exc.strerror}): check "
                             "that data_dir is writable") from None
    raise InterfaceError(f"too many deletes of {name!r} this second: try again")


def delete_demo(data_dir, ref, now=None):
    """Move a demo (`name`) or one recording (`name/demo_<N>`) into `<data_dir>/.trash/`.

    Returns the paths moved (where they were). Only bag files of the library's own naming
    are moved, and the demo's directory is removed only once empty, so a mistyped data_dir
    cannot take someone's other files. Nothing is destroyed here: `purge_trash` does that.
    """
    name, index = parse_ref(ref)
    directory = demo_dir(data_dir, name)
    if directory.is_symlink() or not directory.is_dir():
        raise InterfaceError(f"there is no demo {name!r} in {_root(data_dir)}: "
                             "send LIST_DEMOS to see the names")
    recordings = [r for r in recordings_in(directory, name)
                  if index is None or r.index == index]
    if not recordings:
        raise InterfaceError(f"there is no recording {ref!r} in {_root(data_dir)}: "
                             "send LIST_DEMOS to see the names")
    if any(r.active for r in recordings):
        raise InterfaceError(f"{ref!r} is still being written (.bag.active): stop the "
                             "recording first, or restart the recorder to recover it")
    entry = _trash_entry(data_dir, name, time.time() if now is None else now)
    moved = []
    for rec in recordings:
        for p in rec.paths:
            os.rename(inside(data_dir, p), entry / p.name)
            moved.append(p)
    if index is None or not recordings_in(directory, name):
        try:
            directory.rmdir()
        except OSError:
            pass  # other files are in there: they are not ours to move
    return moved


def purge_trash(data_dir, days, now=None):
    """Destroy trash entries deleted more than `days` ago; returns the entries removed.

    Only entries `delete_demo` made are touched, and inside them only the library's bag
    files (the entry folder goes once empty).
    """
    trash = trash_dir(data_dir)
    if days is None or trash.is_symlink() or not trash.is_dir():
        return []
    limit = (time.time() if now is None else now) - days * 86400.0
    removed = []
    for entry in sorted(os.listdir(trash)):
        m = _TRASH_ENTRY.fullmatch(entry)
        path = trash / entry
        if not m or int(m.group("stamp")) > limit or path.is_symlink() or not path.is_dir():
            continue
        for child in os.listdir(path):
            target = path / child
            if BAG_FILE.match(child) and target.is_file() and not target.is_symlink():
                target.unlink()
        try:
            path.rmdir()
        except OSError:
            continue  # something else was put there: leave it for a person
        removed.append(path)
    return removed


def rename_demo(data_dir, old, new):
    """Rename demo directory `old` to `new`; returns the new path."""
    src = demo_dir(data_dir, old)
    dst = demo_dir(data_dir, new)
    if src.is_symlink() or not src.is_dir():
        raise InterfaceError(f"there is no demo {old!r} in {_root(data_dir)}: "
                             "send LIST_DEMOS to see the names")
    if os.path.lexists(dst):
        raise InterfaceError(f"a demo named {new!r} exists already: choose another name "
                             "or delete it first")
    if any(r.active for r in recordings_in(src, old)):
        raise InterfaceError(f"demo {old!r} is being recorded: stop the recording first")
    os.rename(src, dst)
    return dst
