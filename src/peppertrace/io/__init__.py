"""Outside the ROS graph: devices and services PepperTrace talks to (no rospy)."""
