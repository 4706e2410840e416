"""Where a gesture comes from: a bag, `peppertrace offline`'s output, or a recording in the
library (`wave`, `wave/demo_3`), read with the rosbag API into core.gesture's samples.

Every trajectory_msgs/JointTrajectory topic counts as commands (the two arm controllers
today; head and hand controllers when they are recorded); each point is taken at the
message's bag time plus its time_from_start past the first point.
"""
import json
from pathlib import Path

from peppertrace.core import recordings as lib
from peppertrace.core.gesture import GestureError, motion_from_samples
from peppertrace.core.interfaces import InterfaceError

TRAJECTORY = "trajectory_msgs/JointTrajectory"


class SourceError(GestureError):
    """A source that cannot be read; the message names it and what to do."""


def resolve(source, data_dir):
    """(bag paths, a name for the source, {"frames", "tracked_frames"} or None)."""
    text = str(source).strip()
    if not text:
        raise SourceError("no source: name a bag, an offline output folder or a recording "
                          "like wave or wave/demo_3")
    path = Path(text).expanduser()
    if text.endswith(".bag") or path.exists() or "/" in text and not _is_ref(text):
        if path.is_dir():
            return _folder(path)
        if not path.is_file():
            raise SourceError(f"{path}: no such file: name an existing bag, an offline output "
                              "folder or a recording like wave or wave/demo_3")
        return [path], path.name, _offline_frames(path)
    try:
        name, index = lib.parse_ref(text)
        rec = lib.latest_recording(data_dir, name, index)
    except InterfaceError as exc:
        raise SourceError(str(exc)) from None
    if rec is None:
        raise SourceError(f"there is no recording {text!r} in {Path(data_dir).expanduser()}: "
                          "check the name (and --data-dir)")
    return rec.paths, rec.ref, None


def _is_ref(text):
    try:
        lib.parse_ref(text)
        return True
    except InterfaceError:
        return False


def _folder(path):
    if (path / "trajectory.bag").is_file():
        bag = path / "trajectory.bag"
        return [bag], f"{path.name}/trajectory.bag", _offline_frames(bag)
    recs = [r for r in lib.recordings_in(path) if not r.active]
    if not recs:
        raise SourceError(f"{path} holds neither a trajectory.bag nor a complete recording "
                          "(demo_<N>_<what>.bag)")
    return recs[-1].paths, f"{path.name}/demo_{recs[-1].index}", None


def _offline_frames(bag):
    """`peppertrace offline` writes summary.json beside trajectory.bag: its frame counts."""
    summary = Path(bag).with_name("summary.json")
    if Path(bag).name != "trajectory.bag" or not summary.is_file():
        return None
    try:
        doc = json.loads(summary.read_text())
        return {"frames": int(doc["frames"]), "tracked_frames": int(doc["tracked_frames"])}
    except (ValueError, KeyError, TypeError, OSError):
        return None


def read_samples(paths):
    """[(time, joint names, positions)] of every JointTrajectory point in the bags, the
    command topics, and the number of commands: distinct header stamps, or None where a
    message has none (then a command is told by time)."""
    import rosbag

    samples, topics, stamps = [], [], set()
    for p in paths:
        try:
            with rosbag.Bag(str(p)) as bag:
                info = bag.get_type_and_topic_info().topics
                wanted = [t for t, v in info.items() if v.msg_type == TRAJECTORY]
                topics += wanted
                if not wanted:     # rosbag reads every topic for an empty list
                    continue
                for _, msg, stamp in bag.read_messages(topics=wanted):
                    samples += _points(msg, stamp.to_sec())
                    if stamps is not None and msg.points:
                        sent = msg.header.stamp.to_nsec()
                        if sent:
                            stamps.add(sent)
                        else:
                            stamps = None
        except Exception as exc:  # noqa: BLE001 -- any rosbag failure means unreadable
            raise SourceError(f"cannot read {p} ({type(exc).__name__}: {exc}): is it a "
                              "complete bag? try `rosbag reindex` on it") from None
    if not samples:
        raise SourceError(f"{', '.join(str(p) for p in paths)}: no arm commands (no "
                          "trajectory_msgs/JointTrajectory message): export a recording made "
                          "with estimated_angles, or peppertrace offline's trajectory.bag")
    return samples, sorted(set(topics)), (len(stamps) if stamps is not None else None)


def _points(msg, t):
    names = list(msg.joint_names)
    if not msg.points:
        return []
    first = msg.points[0].time_from_start.to_sec()
    return [(t + p.time_from_start.to_sec() - first, names, list(p.positions))
            for p in msg.points if len(p.positions) == len(names)]


def motion_of_paths(paths):
    """(core.gesture.Motion, command topics) of the commands in these bags."""
    samples, topics, commands = read_samples(paths)
    motion = motion_from_samples(samples)
    motion.commands = commands
    return motion, topics


def load_motion(source, data_dir):
    """(core.gesture.Motion, source name, frame counts or None, command topics)."""
    paths, name, frames = resolve(source, data_dir)
    motion, topics = motion_of_paths(paths)
    return motion, name, frames, topics
