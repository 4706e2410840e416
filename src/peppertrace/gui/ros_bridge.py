"""The GUI's ROS side: subscribers that only fill buffers or emit Qt signals, one publisher.

rospy runs every subscriber callback in its own thread. Those callbacks never touch a widget:
low-rate text (logs, state, demo list) goes through queued Qt signals to the main thread
(held by Bridge.deliver until the window is attached: the latched ones arrive before that);
high-rate data (angles, camera frames) goes into locked buffers that the window's redraw
timer reads. The node itself (rospy.init_node) belongs to the caller, so the bridge can share
a test process's node.
"""
import threading
import time

import numpy as np
import rospy
from sensor_msgs.msg import Image, JointState
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory

from peppertrace.core.pepper import ARM_JOINTS
from peppertrace.core.topics import log_history_topic
from peppertrace.gui.bridge import PART_JOINTS, Bridge
from peppertrace.gui.buffers import NameMapper
from peppertrace.ros.images import image_view

_CHANNELS = {"bgr8": 3, "rgb8": 3, "bgra8": 4, "rgba8": 4, "mono8": 1, "8UC1": 1, "8UC3": 3}


def image_to_bgr(msg):
    """A sensor_msgs/Image as an (h, w, 3) uint8 BGR array; ValueError for other encodings."""
    channels = _CHANNELS.get(msg.encoding)
    if channels is None:
        raise ValueError(f"feed encoding '{msg.encoding}' is not shown: publish bgr8")
    img = image_view(msg, np.uint8, channels)
    if channels == 1:
        img = np.repeat(img[..., None], 3, axis=2)
    elif msg.encoding.startswith("rgb"):
        img = img[..., 2::-1]
    elif channels == 4:
        img = img[..., :3]
    return np.ascontiguousarray(img)


class RosBridge(Bridge):
    """Subscribes and publishes on the configured topics of an already initialised node."""

    def __init__(self, config, parent=None):
        super().__init__(config, parent)
        self._cmd_names = NameMapper(ARM_JOINTS)
        self._meas_names = NameMapper(ARM_JOINTS)
        self._part_names = NameMapper(PART_JOINTS)
        # The head and hands are commanded on three topics: each message updates its joints,
        # the others hold their last command (no gaps in their plots).
        self._part_last = np.full(len(PART_JOINTS), np.nan)
        self._feed_error = None
        self._lock = threading.Lock()
        self._closed = False
        self.publisher = rospy.Publisher(config["gui_commands_topic"], String, queue_size=20)
        self._subs = [
            rospy.Subscriber(config["gui_system_logs_topic"], String, self._on_log,
                             queue_size=200),
            rospy.Subscriber(log_history_topic(config["gui_system_logs_topic"]), String,
                             self._on_log_history, queue_size=1),
            rospy.Subscriber(config["state_topic"], String, self._on_state, queue_size=10),
            rospy.Subscriber(config["demos_topic"], String, self._on_demos, queue_size=10),
            rospy.Subscriber(config["skeletal_model_status_topic"], String,
                             self._on_skeletal_status, queue_size=5),
            rospy.Subscriber(config["joint_angles_topic"], JointState, self._on_commanded,
                             queue_size=50),
            rospy.Subscriber(config["joint_states_topic"], JointState, self._on_measured,
                             queue_size=50),
            rospy.Subscriber(config["skeletal_model_feed_topic"], Image, self._on_feed,
                             queue_size=1, buff_size=2 ** 24),
            rospy.Subscriber(config["skeletal_model_events_topic"], String,
                             self._on_skeletal_event, queue_size=20),
        ] + [rospy.Subscriber(config[key], JointTrajectory, self._on_part_command, queue_size=50)
             for key in ("head_command_topic", "left_hand_command_topic",
                         "right_hand_command_topic")]

    # ---- ROS threads: fill buffers or emit signals, nothing else ----
    def _on_log(self, msg):
        if not self._closed:
            self.deliver("log_received", msg.data)

    def _on_log_history(self, msg):
        if not self._closed:
            self.deliver("log_history_received", msg.data)

    def _on_state(self, msg):
        if not self._closed:
            self.deliver("state_received", msg.data)

    def _on_demos(self, msg):
        if not self._closed:
            self.deliver("demos_received", msg.data)

    def _on_skeletal_status(self, msg):
        if not self._closed:
            self.deliver("skeletal_status_received", msg.data)

    def _on_skeletal_event(self, msg):
        if not self._closed:
            self.deliver("skeletal_event_received", msg.data)

    def _on_part_command(self, msg):
        if not msg.points:
            return
        given = self._part_names.vector(msg.joint_names, msg.points[-1].positions)
        with self._lock:
            known = np.isfinite(given)
            self._part_last[known] = given[known]
            values = self._part_last.copy()
        self.parts_commanded.append(time.monotonic(), values)

    def _on_commanded(self, msg):
        self.commanded.append(time.monotonic(),
                              self._cmd_names.vector(msg.name, msg.position))

    def _on_measured(self, msg):
        now = time.monotonic()
        self.measured.append(now, self._meas_names.vector(msg.name, msg.position))
        self.parts_measured.append(now, self._part_names.vector(msg.name, msg.position))

    def _on_feed(self, msg):
        try:
            self.frame.put(image_to_bgr(msg))
            self._feed_error = None
        except ValueError as exc:
            # Say it once per kind of problem, not 30 times a second.
            if str(exc) != self._feed_error and not self._closed:
                self._feed_error = str(exc)
                self.problem.emit("WARN", f"[GUI] {exc}")

    # ---- Qt thread ----
    def publish(self, command):
        """Publish one command on the commands topic (logged as the spec's unit test shows)."""
        with self._lock:
            if self._closed:
                return False
            rospy.loginfo("Publishing on %s: %s", self.config["gui_commands_topic"], command)
            self.publisher.publish(String(data=command))
        return True

    def loginfo(self, text):
        rospy.loginfo(text)

    def logerr(self, text):
        rospy.logerr(text)

    def on_shutdown(self, callback):
        rospy.on_shutdown(callback)

    def listen_commands(self, callback):
        """Every command on the commands topic, from this window or another sender, in a ROS thread
        (callers re-emit it as a queued signal)."""
        sub = rospy.Subscriber(self.config["gui_commands_topic"], String,
                               lambda m: callback(m.data), queue_size=50)
        return sub.unregister

    def has_subscribers(self):
        """True once someone (the recorder) listens to our commands."""
        with self._lock:
            return not self._closed and self.publisher.get_num_connections() > 0

    def close(self):
        """Unregister everything; later callbacks and publishes are ignored."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
        for sub in self._subs:
            sub.unregister()
        self.publisher.unregister()
