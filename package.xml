<?xml version="1.0"?>
<package format="3">
  <name>peppertrace</name>
  <version>0.1.0</version>
  <description>
    PepperTrace: teach the Pepper humanoid robot arm gestures by demonstration.
    MediaPipe Pose finds a person's joints in RGB-D (or plain) video, the skeleton is
    retargeted to Pepper's ten arm joints, filtered, checked against the robot's limits and
    sent to Pepper's arm controllers, live or from rosbag recordings. A YAML statechart
    drives the behaviour; a PyQt5 GUI, the keyboard and a foot pedal control it.
  </description>
  <maintainer email="peppertrace@users.noreply.github.com">PepperTrace developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>rostest</build_depend>

  <exec_depend>rospy</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>message_filters</exec_depend>
  <exec_depend>cv_bridge</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-pyqt5</exec_depend>
  <exec_depend>python3-pyqtgraph</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-transitions</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
  </export>
</package>
