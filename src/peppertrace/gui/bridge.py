"""What the window reads from: the signals and buffers every bridge offers (ROS or offline).

The bridge is the GUI's one way to the outside: gui/ros_bridge.py is the only GUI module that
imports ROS (the layer rule, peppertrace.apps.layers); the rest of the GUI, the self test
included, talks to whatever bridge it is given.
"""
import collections
import logging
import threading

from PyQt5.QtCore import QObject, pyqtSignal

from peppertrace.core.pepper import ARM_JOINTS, HAND_JOINTS, HEAD_JOINTS
from peppertrace.gui.buffers import JointBuffer, LatestSlot, buffer_capacity


HOLD_MAX = 500   # messages kept for a window that is not there yet (a log box's worth)
# The head's and the hands' joints, plotted beside the arms (their own buffers).
PART_JOINTS = HEAD_JOINTS + HAND_JOINTS


class Bridge(QObject):
    """Low-rate text arrives as queued signals; angles and frames in locked buffers."""

    log_received = pyqtSignal(str)
    state_received = pyqtSignal(str)
    demos_received = pyqtSignal(str)
    skeletal_status_received = pyqtSignal(str)
    #: one line of the skeletal model's events (left_arm_found, person_lost, ...).
    skeletal_event_received = pyqtSignal(str)
    #: the recorder's latched recent log lines (JSON list), for a window that started late.
    log_history_received = pyqtSignal(str)
    #: (level, text) for problems found in the bridge itself, shown in the log box.
    problem = pyqtSignal(str, str)

    def __init__(self, config, parent=None):
        super().__init__(parent)
        self.config = config
        cap = buffer_capacity(config["plot_window_s"], config["max_sample_rate_hz"])
        self.commanded = JointBuffer(cap, len(ARM_JOINTS))
        self.measured = JointBuffer(cap, len(ARM_JOINTS))
        # Head and hands (PART_JOINTS): commanded from their controller topics, measured
        # from /joint_states.
        self.parts_commanded = JointBuffer(cap, len(PART_JOINTS))
        self.parts_measured = JointBuffer(cap, len(PART_JOINTS))
        self.frame = LatestSlot()
        self._listeners = []
        # A signal emitted before the window has connected to it is lost, and the latched
        # messages come exactly then (while the widgets are built): hold them until attach().
        self._hold_lock = threading.Lock()
        self._held_logs = collections.deque(maxlen=HOLD_MAX)
        self._held_latest = {}   # signal name -> newest text (state, demos, ...: latched)
        self._attached = False

    def deliver(self, name, text):
        """From any thread: emit signal `name` with `text`, or hold it until attach()."""
        with self._hold_lock:
            if not self._attached:
                if name == "log_received":
                    self._held_logs.append(text)
                else:
                    self._held_latest[name] = text
                return
        getattr(self, name).emit(text)

    def held(self):
        """What waits for attach(): [(signal name, text)], log lines first (tests look)."""
        with self._hold_lock:
            return ([("log_received", t) for t in self._held_logs]
                    + list(self._held_latest.items()))

    def attach(self):
        """The window has connected its slots (Qt thread): hand over what came before, in
        order; later messages are emitted as they come and queue behind these."""
        with self._hold_lock:
            held = ([("log_received", t) for t in self._held_logs]
                    + list(self._held_latest.items()))
            self._held_logs.clear()
            self._held_latest.clear()
            self._attached = True
        for name, text in held:
            getattr(self, name).emit(text)

    # The terminal log and the life of the process, which the ROS bridge hands to rospy.
    def loginfo(self, text):
        logging.getLogger("peppertrace.gui").info(text)

    def logerr(self, text):
        logging.getLogger("peppertrace.gui").error(text)

    def on_shutdown(self, callback):
        """Call `callback` when the process is told to stop (ROS shutdown); nothing here."""

    def listen_commands(self, callback):
        """Call `callback(text)` for each command seen on the commands topic (any sender);
        returns a function that stops listening. Without ROS the bridge hears only itself."""
        self._listeners.append(callback)
        return lambda: self._listeners.remove(callback)

    def _notify_listeners(self, command):
        for callback in list(self._listeners):
            callback(command)
