"""What the window reads from: the signals and buffers every bridge offers (ROS or offline).

The bridge is the GUI's one way to the outside: gui/ros_bridge.py is the only GUI module that
imports ROS (the layer rule, peppertrace.apps.layers); the rest of the GUI, the self test
included, talks to whatever bridge it is given.
"""
import logging

from PyQt5.QtCore import QObject, pyqtSignal

from peppertrace.core.pepper import ARM_JOINTS
from peppertrace.gui.buffers import JointBuffer, LatestSlot, buffer_capacity


class Bridge(QObject):
    """Low-rate text arrives as queued signals; angles and frames in locked buffers."""

    log_received = pyqtSignal(str)
    state_received = pyqtSignal(str)
    demos_received = pyqtSignal(str)
    skeletal_status_received = pyqtSignal(str)
    #: (level, text) for problems found in the bridge itself, shown in the log box.
    problem = pyqtSignal(str, str)

    def __init__(self, config, parent=None):
        super().__init__(parent)
        self.config = config
        cap = buffer_capacity(config["plot_window_s"], config["max_sample_rate_hz"])
        self.commanded = JointBuffer(cap, len(ARM_JOINTS))
        self.measured = JointBuffer(cap, len(ARM_JOINTS))
        self.frame = LatestSlot()
        self._listeners = []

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
