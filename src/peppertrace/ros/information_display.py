"""Spec: Information Display. Every message for the user goes to the GUI log and the terminal.

System logs are `[LEVEL] [Component] text` on the system-logs topic; the statechart's
snapshot is a latched JSON string, so the GUI enables buttons from state, never from log text.
"""
import json

import rospy
from std_msgs.msg import String

from peppertrace.core import interfaces

_LOG = {"INFO": rospy.loginfo, "WARN": rospy.logwarn, "ERROR": rospy.logerr}


def format_log(level, component, text):
    return f"[{level}] [{component}] {text}"


class RosInformationDisplay(interfaces.InformationDisplay):
    def __init__(self, logs_topic, state_topic, demos_topic):
        self._logs = rospy.Publisher(logs_topic, String, queue_size=100)
        self._state = rospy.Publisher(state_topic, String, queue_size=1, latch=True)
        self._demos = rospy.Publisher(demos_topic, String, queue_size=1, latch=True)
        self._last_state = None

    def show(self, level, component, text):
        # rospy's own prefix already says the level in the terminal.
        _LOG.get(level, rospy.loginfo)(f"[{component}] {text}")
        self._logs.publish(String(format_log(level, component, text)))

    def state_changed(self, snapshot):
        text = json.dumps(snapshot, sort_keys=True)
        if text != self._last_state:
            self._last_state = text
            self._state.publish(String(text))

    def demos(self, listing):
        self._demos.publish(String(json.dumps(listing, sort_keys=True, default=str)))
