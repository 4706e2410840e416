"""What the window reads from: the signals and buffers every bridge offers (ROS or offline)."""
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
