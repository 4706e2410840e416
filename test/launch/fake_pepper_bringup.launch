<launch>
  <!-- Test stand-in for a robot's bring-up: publishes /joint_states, then dies after about 1.5 s
       (as a driver that loses its robot), taking roslaunch down with it (required). -->
  <arg name="robot_ip" default="127.0.0.1"/>
  <arg name="robot_port" default="9559"/>
  <arg name="network_interface" default="lo"/>
  <node pkg="rostopic" type="rostopic" name="fake_joint_states" required="true"
        launch-prefix="timeout 1.5"
        args="pub -r 20 /joint_states sensor_msgs/JointState '{name: [HeadYaw], position: [0.0]}'"/>
</launch>
