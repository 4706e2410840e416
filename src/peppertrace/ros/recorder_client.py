"""A program that drives the demonstration recorder the way a user at the GUI does.

It sends command strings (core.commands) and watches the recorder's latched /peppertrace/state and
/peppertrace/demos, and the system log for the last warning or error (which explains a wait
that never ends). The demo_script node and the spec's recorder unit-test stub are both one.
"""
import json
import threading
import time

import rosgraph
import rospy
from std_msgs.msg import String

from peppertrace.core.showcase_script import state_active
from peppertrace.core import topics


class StepFailed(RuntimeError):
    pass


class RecorderClient:
    def __init__(self, component, commands_topic=topics.GUI_COMMANDS,
                 state_topic=topics.STATE, demos_topic=topics.RECORDINGS,
                 logs_topic=topics.SYSTEM_LOGS):
        self.component = component
        self.pub = rospy.Publisher(commands_topic, String, queue_size=10)
        self.logs = rospy.Publisher(logs_topic, String, queue_size=20)
        self.state_topic = rospy.resolve_name(state_topic)
        self.state = None
        self.demos = None
        self.demos_seq = 0
        self.last_error = None
        self._cv = threading.Condition()
        self._subs = [rospy.Subscriber(state_topic, String, self._on_state),
                      rospy.Subscriber(demos_topic, String, self._on_demos),
                      rospy.Subscriber(logs_topic, String, self._on_log, queue_size=100)]

    # --- callbacks ---------------------------------------------------------------------
    def _on_state(self, msg):
        with self._cv:
            self.state = json.loads(msg.data)
            self._cv.notify_all()

    def _on_demos(self, msg):
        with self._cv:
            self.demos = json.loads(msg.data)
            self.demos_seq += 1
            self._cv.notify_all()

    def _on_log(self, msg):
        # Refusals come as WARN, failures as ERROR: either explains a wait that never ends.
        if msg.data.startswith(("[ERROR]", "[WARN]")) and f"[{self.component}]" not in msg.data:
            self.last_error = msg.data

    # --- helpers -----------------------------------------------------------------------
    def log(self, level, text):
        {"INFO": rospy.loginfo, "ERROR": rospy.logerr}[level](f"[{self.component}] {text}")
        self.logs.publish(String(data=f"[{level}] [{self.component}] {text}"))

    def send(self, text):
        self.pub.publish(String(data=text))

    def wait(self, predicate, what, timeout):
        deadline = time.monotonic() + timeout
        with self._cv:
            # Polled as well as notified: connection counts change without a message.
            while not predicate():
                if rospy.is_shutdown():
                    raise StepFailed(f"ROS shut down while waiting for {what}")
                if time.monotonic() > deadline:
                    states = ", ".join(self.state["states"]) if self.state else "no state yet"
                    hint = (f"; last warning or error on the system log: {self.last_error}"
                            if self.last_error else "")
                    raise StepFailed(f"timed out after {timeout:g} s waiting for {what} "
                                     f"(active states: {states}){hint}")
                self._cv.wait(0.05)

    def active(self, names):
        return bool(self.state) and any(state_active(self.state["states"], n) for n in names)

    def recorder_listens(self):
        """The node that publishes the state also takes our commands, connected to us.

        A connection count alone is not enough: the skeletal model subscribes to the command
        topic too (FILTER), and the recorder latches its state before it subscribes, so the
        first command could reach only the skeletal model and be lost.
        """
        try:
            pubs, subs, _ = rosgraph.Master(rospy.get_name()).getSystemState()
        except Exception:  # noqa: BLE001 -- the master is busy: ask again on the next poll
            return False
        owners = set(dict(pubs).get(self.state_topic, ()))
        listeners = set(dict(subs).get(self.pub.resolved_name, ()))
        return bool(owners & listeners) and self.pub.get_num_connections() >= len(listeners)
