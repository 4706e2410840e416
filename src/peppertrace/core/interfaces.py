"""The seams between the demonstration statechart and the world.

The statechart's model (`peppertrace.core.demonstration.DemonstrationModel`) holds the
behaviour and talks to the world only through these interfaces. The ROS layer implements
them for real (`peppertrace.ros.*`); the in-memory versions in
`peppertrace.core.memory` serve the pure tests. Every method returns quickly: long work runs
in the implementation's own process or thread, and its outcome comes back to the machine as a
trigger (for example ``robot_lost`` or ``replay_finished``) posted through the
``post`` callable that the model hands over in ``setup()``.
"""
from abc import ABC, abstractmethod


class InterfaceError(Exception):
    """An action that could not be done; its message is shown to the user as it is.

    Write it as: what went wrong, then what to do (``"robot_ip 'x' is not an IPv4 address:
    use CONNECT,<ip>,<port>"``).
    """


class Component(ABC):
    """py_trees-style seam: construction is cheap, `setup(post)` connects to the world."""

    def setup(self, post):
        """`post(trigger_name, **kwargs)` queues a trigger on the statechart (thread-safe)."""
        self.post = post

    def shutdown(self):
        """Release processes and resources; called once when the node stops."""


class RobotHandler(Component):
    """Spec: Robot Event Handler. Implementations: `sim`, `pepper` (peppertrace.ros.robot)."""

    @abstractmethod
    def connect(self, ip, port):
        """Start connecting; post ``connected`` or ``connection_failed(reason=...)`` later.

        Raise InterfaceError at once for what can be seen now (bad address, missing
        packages). While connected, a lost robot posts ``robot_lost(reason=...)``.
        """

    @abstractmethod
    def disconnect(self):
        """Stop the robot's bring-up cleanly; returns when it has stopped."""

    def is_alive(self):
        """Liveness check: True while the robot's processes answer."""
        return True

    def start_demonstrating(self):
        """Hook on entering Demonstrating (e.g. wake the arm controllers); may raise."""

    def stop_demonstrating(self):
        """Hook on leaving Demonstrating."""


class DataLogger(Component):
    """Spec: Data Logger. Records topics into bag files (peppertrace.ros.data_logger)."""

    @abstractmethod
    def set_topics(self, selection):
        """Choose what to record: kinds (``estimated_angles``...) or topic names.

        Returns the resolved list of topic names. Raise InterfaceError for an unknown kind.
        """

    @abstractmethod
    def start_recording(self, name=None):
        """Start recording; returns the list of bag paths being written."""

    @abstractmethod
    def stop_recording(self):
        """Stop and close the bags properly; returns the list of bag paths written."""

    def records_arm_commands(self):
        """True when the current selection includes the arm command topics."""
        return False

    def last_recording(self):
        """What Player.resolve accepts for the last recording stopped, or None."""
        return None


class Player(Component):
    """Replays a recording; posts ``replay_finished`` when it reaches the end."""

    @abstractmethod
    def resolve(self, what):
        """Turn a path or demo name into a recording; raise InterfaceError if there is none.

        Returns an object with at least ``.path`` and ``.commands_arms`` (bool).
        """

    @abstractmethod
    def start(self, recording):
        """Start replaying a resolved recording."""

    @abstractmethod
    def stop(self):
        """Stop replaying, holding the current pose."""


class SkeletalModelSwitch(Component):
    """Enables and disables the skeletal model service (std_srvs/SetBool in ROS)."""

    @abstractmethod
    def enable(self, on):
        """Turn inference on or off; raise InterfaceError when the service does not answer."""

    def frames_arriving(self):
        """True while the image source delivers frames (guard for demonstrating)."""
        return True


class InformationDisplay(Component):
    """Spec: Information Display. Messages for the user (GUI log and terminal)."""

    @abstractmethod
    def show(self, level, component, text):
        """`level` is INFO, WARN or ERROR; `component` e.g. 'Data Logger'."""

    def state_changed(self, snapshot):
        """`snapshot` is a dict: {"states": [...], "allowed": {COMMAND: None or reason}}."""

    def demos(self, listing):
        """The demo library changed or was asked for (LIST_DEMOS): a list of dicts."""


class RecordingsLibrary(ABC):
    """The recordings under data_dir: list, delete, rename (names checked, nothing outside)."""

    @abstractmethod
    def list(self):
        """A list of dicts: name, date, duration_s, kinds, bags."""

    @abstractmethod
    def delete(self, name):
        """Delete a demo's files; returns the paths removed."""

    @abstractmethod
    def rename(self, old, new):
        """Rename a demo; raise InterfaceError or ValueError for a bad or taken name."""
