<launch>
  <!-- PepperTrace across machines: the camera PC runs the camera and the skeletal model, the
       GUI laptop runs the GUI, the recorder and the robot's bring-up run on the GUI laptop.
       Each machine needs this clone at the same path, `make setup` done there, and
       passwordless ssh from the machine that runs roslaunch. Set ROS_MASTER_URI and ROS_IP
       on every machine (README, "Running across machines"). -->
  <arg name="camera_host" doc="address of the camera PC"/>
  <arg name="gui_host" default="localhost" doc="address of the GUI laptop"/>
  <arg name="user" default="$(optenv USER root)" doc="ssh user on the other machines"/>
  <arg name="env_loader" default="$(find peppertrace)/scripts/env_loader.sh"/>
  <arg name="robot_ip" default="sim"/>
  <arg name="robot_port" default="9559"/>
  <arg name="robot" default="pepper" doc="a real robot: naoqi (ALMotion over qi) or pepper (DCM bring-up)"/>
  <arg name="network_interface" default="eth0"/>
  <arg name="video" default=""/>
  <arg name="color_fps" default="15"/>
  <arg name="color_width" default="1280"/>
  <arg name="color_height" default="720"/>
  <arg name="data_dir" default=""/>

  <machine name="camera_pc" address="$(arg camera_host)" user="$(arg user)"
           env-loader="$(arg env_loader)"/>
  <machine name="gui_laptop" address="$(arg gui_host)" user="$(arg user)"
           env-loader="$(arg env_loader)"/>

  <group>
    <machine name="camera_pc" address="$(arg camera_host)" user="$(arg user)"
             env-loader="$(arg env_loader)" default="true"/>
    <include file="$(find peppertrace)/launch/skeletal_model.launch">
      <arg name="video" value="$(arg video)"/>
      <arg name="color_fps" value="$(arg color_fps)"/>
      <arg name="color_width" value="$(arg color_width)"/>
      <arg name="color_height" value="$(arg color_height)"/>
    </include>
  </group>

  <group>
    <machine name="gui_laptop" address="$(arg gui_host)" user="$(arg user)"
             env-loader="$(arg env_loader)" default="true"/>
    <include file="$(find peppertrace)/launch/demonstration_recorder.launch">
      <arg name="data_dir" value="$(arg data_dir)"/>
      <arg name="robot" value="$(eval 'sim' if robot_ip == 'sim' else robot)"/>
      <arg name="network_interface" value="$(arg network_interface)"/>
    </include>
    <include file="$(find peppertrace)/launch/demonstration_gui.launch">
      <arg name="robot_ip" value="$(arg robot_ip)"/>
      <arg name="robot_port" value="$(arg robot_port)"/>
      <arg name="data_dir" value="$(arg data_dir)"/>
    </include>
  </group>
</launch>
