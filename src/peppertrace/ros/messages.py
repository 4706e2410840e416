"""The skeletal model's output messages, built in one place for the node and `peppertrace offline`.

Per tracked frame: one JointTrajectory per tracked part's controller (core.pepper.JOINT_GROUPS:
the arms, the head, the hands; its point, and a waypoint before it where the move would cut
the elbow collision zone, timed by core.command_timing: the one command rule) and one
JointState of the imitated angles (IMITATED_JOINTS; parts not tracked at their held angles)
stamped with the camera image's stamp. A part that is not tracked gets no message: its
controller holds. The node publishes them; the offline command writes them into its
trajectory.bag. test/ros/test_output_twins.py feeds both the same frames.
"""
import rospy
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from peppertrace.core.command_timing import CommandTiming
from peppertrace.core.pepper import ARM_JOINTS, IMITATED_JOINTS, JOINT_GROUPS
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


def group_topic_key(group):
    """The skeletal config key of a JOINT_GROUPS part's command topic."""
    return f"{group}_command_topic"


def joint_state(command, stamp, names=ARM_JOINTS):
    js = JointState()
    js.header.stamp = stamp
    js.name = list(names)
    js.position = [float(v) for v in command]
    return js


class ArmCommandMessages:
    """(topic, message) pairs for each command, on the topics of a skeletal_model config."""

    def __init__(self, cfg, live=False):
        self.group_topics = {g: cfg[group_topic_key(g)] for g in JOINT_GROUPS}
        self.angles_topic = cfg["joint_angles_topic"]
        self.topics = (*self.group_topics.values(), self.angles_topic)
        self.timing = CommandTiming(cfg["speed_fraction"], cfg["command_time_s"])
        # Live (the node, next to a robot): a new stream starts from the measured pose.
        self.measured = MeasuredPose(cfg["joint_states_topic"]) if live else None

    def reset(self):
        """A new stream, from the robot's measured pose when live; returns that pose
        ({joint: angle}, or None when not known) for the safety stage to start from too."""
        pose = self.measured.pose() if self.measured is not None else None
        self.timing.reset(pose)
        return pose

    def messages(self, command, stamp, rate_hz=None, groups=None):
        """The messages for `command` made from a frame stamped `stamp` (rospy.Time), at a
        camera rate of `rate_hz` (None: not known yet); [] when the command must not be sent.

        `command`: the 14 IMITATED_JOINTS angles and `groups` the tracked parts to send; or
        (groups None) the ten arm angles, both arms sent."""
        command = [float(v) for v in command]
        names = ARM_JOINTS if len(command) == len(ARM_JOINTS) else IMITATED_JOINTS
        if groups is None:
            groups = ("left_arm", "right_arm")
        wanted = {j for g in groups for j in JOINT_GROUPS[g][0]}
        sent = [j for j in names if j in wanted]
        if not sent:
            return []
        value = dict(zip(names, command))
        points = self.timing.points([value[j] for j in sent], rate_hz or DEFAULT_RATE_HZ, sent)
        if points is None:
            return []
        out = []
        for g in JOINT_GROUPS:
            if g in groups:
                joints = JOINT_GROUPS[g][0]
                idx = [sent.index(j) for j in joints]
                out.append((self.group_topics[g], arm_trajectory(
                    joints, [([q[i] for i in idx], t) for q, t in points])))
        value.update(zip(sent, points[-1][0]))
        out.append((self.angles_topic, joint_state([value[j] for j in names], stamp, names)))
        return out
