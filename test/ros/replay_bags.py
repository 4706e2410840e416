"""Crafted replay bags' messages, for the replay tests (test_replay_safety,
test_head_hands_replay): the bags' time origin T0 and a JointTrajectory stamped T0 + t."""

T0 = 1_700_000_000.0


def trajectory(names, points, t):
    import rospy
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
    msg = JointTrajectory(joint_names=list(names))
    msg.header.stamp = rospy.Time.from_sec(T0 + t)
    msg.points = [JointTrajectoryPoint(positions=list(q), time_from_start=rospy.Duration.from_sec(s))
                  for q, s in points]
    return msg
