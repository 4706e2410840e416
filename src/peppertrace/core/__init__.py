"""The pure core: kinematics, retargeting, filters, safety, statecharts, command parsing.

Nothing under this package may import rospy, rosbag, cv_bridge or Qt (a test checks it),
so all of it tests in milliseconds without a ROS master or a display.
"""
