"""Spec: Information Display. Every message for the user goes to the GUI log and the terminal.

System logs are `[LEVEL] [Component] text` on the system-logs topic; the statechart's
snapshot is a latched JSON string, so the GUI enables buttons from state, never from log text.
The last HISTORY_LINES log lines are latched too (topics.log_history_topic), so a GUI that
starts late still shows what was said before it.
"""
import collections
import json
import threading

import rospy
from std_msgs.msg import String

from peppertrace.core import interfaces
from peppertrace.core.topics import log_history_topic

HISTORY_LINES = 100

_LOG = {"INFO": rospy.loginfo, "WARN": rospy.logwarn, "ERROR": rospy.logerr}


def format_log(level, component, text):
    return f"[{level}] [{component}] {text}"


class RosInformationDisplay(interfaces.InformationDisplay):
    def __init__(self, logs_topic, state_topic, demos_topic):
        self._logs = rospy.Publisher(logs_topic, String, queue_size=100)
        self._state = rospy.Publisher(state_topic, String, queue_size=1, latch=True)
        self._demos = rospy.Publisher(demos_topic, String, queue_size=1, latch=True)
        self._history = rospy.Publisher(log_history_topic(logs_topic), String, queue_size=1,
                                        latch=True)
        self._lines = collections.deque(maxlen=HISTORY_LINES)
        self._lines_lock = threading.Lock()   # show() is called from several threads
        self._last_state = None

    def show(self, level, component, text):
        # rospy's own prefix already says the level in the terminal.
        _LOG.get(level, rospy.loginfo)(f"[{component}] {text}")
        line = format_log(level, component, text)
        self._logs.publish(String(line))
        with self._lines_lock:
            self._lines.append(line)
            self._history.publish(String(json.dumps(list(self._lines))))

    def republish(self):
        """The state and the log history once more (a STATE request), from the thread that
        calls state_changed, so an older state never overtakes a newer one."""
        if self._last_state is not None:
            self._state.publish(String(self._last_state))
        with self._lines_lock:
            self._history.publish(String(json.dumps(list(self._lines))))

    def state_changed(self, snapshot):
        text = json.dumps(snapshot, sort_keys=True)
        if text != self._last_state:
            self._last_state = text
            self._state.publish(String(text))

    def demos(self, listing):
        self._demos.publish(String(json.dumps(listing, sort_keys=True, default=str)))
