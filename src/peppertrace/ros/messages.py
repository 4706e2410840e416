"""The skeletal model's output messages, built in one place for the node and `peppertrace offline`.

Per tracked frame: one JointTrajectory per arm controller (one point, time_from_start from
core.command_timing) and one JointState of the ten commanded angles stamped with the
camera image's stamp. The node publishes them; the offline command writes them into its
trajectory.bag. test/ros/test_output_twins.py feeds both the same frames.
"""
import rospy
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from peppertrace.core.command_timing import CommandTiming
from peppertrace.core.pepper import ARM_JOINTS, LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS

# The camera rate assumed until three frames have shown the real one.
DEFAULT_RATE_HZ = 15.0


def arm_trajectory(names, values, time_from_start_s):
    msg = JointTrajectory()
    msg.joint_names = list(names)
    msg.points = [JointTrajectoryPoint(positions=[float(v) for v in values],
                                       time_from_start=rospy.Duration.from_sec(time_from_start_s))]
    return msg


def joint_state(command, stamp):
    js = JointState()
    js.header.stamp = stamp
    js.name = list(ARM_JOINTS)
    js.position = [float(v) for v in command]
    return js


class ArmCommandMessages:
    """(topic, message) pairs for each command, on the topics of a skeletal_model config."""

    def __init__(self, cfg):
        self.topics = (cfg["left_arm_command_topic"], cfg["right_arm_command_topic"],
                       cfg["joint_angles_topic"])
        self.timing = CommandTiming(cfg["speed_fraction"], cfg["command_time_s"])

    def reset(self):
        self.timing.reset()

    def messages(self, command, stamp, rate_hz=None):
        """The messages for `command` (10 angles) made from a frame stamped `stamp`
        (rospy.Time), at a camera rate of `rate_hz` (None: not known yet); [] when the
        command must not be sent."""
        tfs = self.timing.time_from_start(command, rate_hz or DEFAULT_RATE_HZ)
        if tfs is None:
            return []
        left, right, angles = self.topics
        return [(left, arm_trajectory(LEFT_ARM_JOINTS, command[:5], tfs)),
                (right, arm_trajectory(RIGHT_ARM_JOINTS, command[5:], tfs)),
                (angles, joint_state(command, stamp))]
