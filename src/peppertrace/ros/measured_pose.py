"""The robot's measured joint angles from /joint_states, for paths that must start from them.

A demonstration starts its safety stage and command timing from where the arms really are
(core.arm_pipeline, core.command_timing): the first command after START_DEMONSTRATE is then
speed-limited against the robot's pose, not against nothing.
"""
import math
import time

import rospy
from sensor_msgs.msg import JointState

# A pose older than this is not where the arms are now (the robot may have moved since).
POSE_MAX_AGE_S = 1.0


class MeasuredPose:
    def __init__(self, topic, max_age_s=POSE_MAX_AGE_S):
        self.max_age_s = max_age_s
        self._latest = (None, {})
        self._sub = rospy.Subscriber(topic, JointState, self._on, queue_size=1)

    def _on(self, msg):
        pose = {str(n): float(v) for n, v in zip(msg.name, msg.position) if math.isfinite(v)}
        self._latest = (time.monotonic(), pose)

    def pose(self):
        """{joint: angle} heard within max_age_s, or None."""
        t, pose = self._latest
        return pose if t is not None and time.monotonic() - t <= self.max_age_s else None

    def close(self):
        self._sub.unregister()
