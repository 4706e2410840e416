"""The skeletal model's output messages, built in one place for the node and `peppertrace offline`.

Per tracked frame: one JointTrajectory per arm controller (its point, and a waypoint before
it where the move would cut the elbow collision zone, timed by core.command_timing: the one
command rule) and one JointState of the ten commanded angles stamped with the
camera image's stamp. The node publishes them; the offline command writes them into its
trajectory.bag. test/ros/test_output_twins.py feeds both the same frames.
"""
import rospy
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from peppertrace.core.command_timing import CommandTiming
from peppertrace.core.pepper import ARM_JOINTS, LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS
from peppertrace.ros.measured_pose import MeasuredPose

# The camera rate assumed until three frames have shown the real one.
DEFAULT_RATE_HZ = 15.0


def arm_trajectory(names, points):
    """`points`: [(angles of `names`, time_from_start s)]."""
    msg = JointTrajectory()
    msg.joint_names = list(names)
    msg.points = [JointTrajectoryPoint(positions=[float(v) for v in values],
                                       time_from_start=rospy.Duration.from_sec(t))
                  for values, t in points]
    return msg


def joint_state(command, stamp):
    js = JointState()
    js.header.stamp = stamp
    js.name = list(ARM_JOINTS)
    js.position = [float(v) for v in command]
    return js


class ArmCommandMessages:
    """(topic, message) pairs for each command, on the topics of a skeletal_model config."""

    def __init__(self, cfg, live=False):
        self.topics = (cfg["left_arm_command_topic"], cfg["right_arm_command_topic"],
                       cfg["joint_angles_topic"])
        self.timing = CommandTiming(cfg["speed_fraction"], cfg["command_time_s"])
        # Live (the node, next to a robot): a new stream starts from the measured pose.
        self.measured = MeasuredPose(cfg["joint_states_topic"]) if live else None

    def reset(self):
        """A new stream, from the robot's measured pose when live; returns that pose
        ({joint: angle}, or None when not known) for the safety stage to start from too."""
        pose = self.measured.pose() if self.measured is not None else None
        self.timing.reset(pose)
        return pose

    def messages(self, command, stamp, rate_hz=None):
        """The messages for `command` (10 angles) made from a frame stamped `stamp`
        (rospy.Time), at a camera rate of `rate_hz` (None: not known yet); [] when the
        command must not be sent."""
        points = self.timing.points(command, rate_hz or DEFAULT_RATE_HZ)
        if points is None:
            return []
        left, right, angles = self.topics
        return [(left, arm_trajectory(LEFT_ARM_JOINTS, [(q[:5], t) for q, t in points])),
                (right, arm_trajectory(RIGHT_ARM_JOINTS, [(q[5:], t) for q, t in points])),
                (angles, joint_state(points[-1][0], stamp))]
