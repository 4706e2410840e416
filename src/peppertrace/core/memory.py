"""In-memory implementations of the statechart's interfaces.

They behave like the ROS ones as far as the statechart can tell (same return values, same
errors, events posted the same way) so the behaviour tests in milliseconds; the ROS versions
are tested against a real master separately.
"""
from dataclasses import dataclass

from . import interfaces
from .interfaces import InterfaceError
from .record_topics import arm_command_topics, resolve_selection


class MemoryRobot(interfaces.RobotHandler):
    def __init__(self, auto_connect=True):
        self.auto_connect = auto_connect
        self.connected = False
        self.calls = []

    def connect(self, ip, port):
        self.calls.append(("connect", ip, port))
        if not ip:
            raise InterfaceError("no robot address: use CONNECT,<ip>,<port>")
        if self.auto_connect:
            self.connected = True
            self.post("connected")

    def disconnect(self):
        self.calls.append(("disconnect",))
        self.connected = False

    def lose(self, reason="the robot's bring-up exited"):
        self.connected = False
        self.post("robot_lost", reason=reason)


class MemoryLogger(interfaces.DataLogger):
    def __init__(self):
        self.topics = resolve_selection(["estimated_angles"])
        self.active = None
        self.recordings = []
        self.overlaps = 0          # a recording started before the last was closed
        self.fail_next = None

    def set_topics(self, selection):
        # The same kinds and topic checks as the ROS data logger.
        self.topics = resolve_selection(selection)
        return self.topics

    def records_arm_commands(self):
        return any(t in self.topics for t in arm_command_topics())

    def start_recording(self, name=None):
        if self.fail_next:
            reason, self.fail_next = self.fail_next, None
            raise InterfaceError(reason)
        if self.active is not None:
            self.overlaps += 1
        n = len(self.recordings) + 1
        self.active = [f"/data/{name or 'demo'}/demo_{n}_{t.strip('/').replace('/', '_')}.bag"
                       for t in self.topics]
        return list(self.active)

    def stop_recording(self):
        bags, self.active = self.active, None
        if bags:
            self.recordings.append(bags)
        return bags or []

    def last_recording(self):
        return self.recordings[-1][0] if self.recordings else None


@dataclass
class Recording:
    path: str
    commands_arms: bool = False


class MemoryPlayer(interfaces.Player):
    def __init__(self, recordings=None):
        self.known = dict(recordings or {})
        self.playing = None

    def resolve(self, what):
        if not what:
            raise InterfaceError("no recording named: use START_REPLAY,<path or demo name>")
        if what in self.known:
            return self.known[what]
        if what.endswith(".bag"):
            return Recording(what, commands_arms="controller" in what or "estimated" in what)
        raise InterfaceError(f"no recording '{what}': give a .bag path or a demo name (LIST_DEMOS)")

    def start(self, recording):
        self.playing = recording

    def stop(self):
        self.playing = None

    def finish(self):
        self.post("replay_finished")


class MemorySkeletalModel(interfaces.SkeletalModelSwitch):
    def __init__(self, frames=True):
        self.frames = frames
        self.enabled = False
        self.fail = None

    def enable(self, on):
        if self.fail:
            raise InterfaceError(self.fail)
        self.enabled = on

    def frames_arriving(self):
        return self.frames


class MemoryDisplay(interfaces.InformationDisplay):
    def __init__(self):
        self.messages = []
        self.snapshots = []
        self.listings = []

    def show(self, level, component, text):
        self.messages.append((level, component, text))

    def state_changed(self, snapshot):
        self.snapshots.append(snapshot)

    def demos(self, listing):
        self.listings.append(listing)

    def last(self):
        return self.messages[-1] if self.messages else None


class MemoryLibrary(interfaces.RecordingsLibrary):
    def __init__(self, demos=None):
        self.demos = dict(demos or {})

    def list(self):
        return [{"name": n, "bags": list(b)} for n, b in sorted(self.demos.items())]

    def delete(self, name):
        if name not in self.demos:
            raise InterfaceError(f"no demo '{name}': LIST_DEMOS shows the names")
        return self.demos.pop(name)

    def rename(self, old, new):
        if old not in self.demos:
            raise InterfaceError(f"no demo '{old}': LIST_DEMOS shows the names")
        if new in self.demos:
            raise InterfaceError(f"a demo '{new}' exists already: choose another name")
        self.demos[new] = self.demos.pop(old)
