<launch>
  <!-- The whole PepperTrace system (spec section 6.1):
         roslaunch peppertrace peppertrace.launch robot:=naoqi robot_ip:=<ip> robot_port:=9559
         roslaunch peppertrace peppertrace.launch robot_ip:=<ip> network_interface:=<iface> (DCM)
       robot_ip:=sim uses the simulated Pepper; video:=<file> plays a recording (RealSense .bag,
       a video or an image folder) instead of the live camera; gui:=false runs without a window. -->
  <arg name="robot_ip" default="sim"/>
  <arg name="robot_port" default="9559"/>
  <arg name="robot" default="pepper" doc="a real robot: naoqi (ALMotion over qi) or pepper (DCM bring-up)"/>
  <arg name="network_interface" default="eth0"/>
  <arg name="align_depth" default="true"/>
  <arg name="color_fps" default="15"/>
  <arg name="color_width" default="1280"/>
  <arg name="color_height" default="720"/>
  <arg name="video" default=""/>
  <arg name="video_fps" default="0"/>
  <arg name="video_loop" default="false"/>
  <arg name="video_color_topic" default=""/>   <!-- plain ROS 1 bags: colour Image topic -->
  <arg name="video_depth_topic" default=""/>   <!-- and its aligned depth topic -->
  <arg name="gui" default="true"/>
  <arg name="data_dir" default=""/>
  <arg name="demo_name" default=""/>

  <include file="$(find peppertrace)/launch/skeletal_model.launch">
    <arg name="video" value="$(arg video)"/>
    <arg name="video_fps" value="$(arg video_fps)"/>
    <arg name="video_loop" value="$(arg video_loop)"/>
    <arg name="video_color_topic" value="$(arg video_color_topic)"/>
    <arg name="video_depth_topic" value="$(arg video_depth_topic)"/>
    <arg name="align_depth" value="$(arg align_depth)"/>
    <arg name="color_fps" value="$(arg color_fps)"/>
    <arg name="color_width" value="$(arg color_width)"/>
    <arg name="color_height" value="$(arg color_height)"/>
  </include>

  <include file="$(find peppertrace)/launch/demonstration_recorder.launch">
    <arg name="data_dir" value="$(arg data_dir)"/>
    <arg name="demo_name" value="$(arg demo_name)"/>
    <arg name="robot" value="$(eval 'sim' if robot_ip == 'sim' else robot)"/>
    <arg name="network_interface" value="$(arg network_interface)"/>
  </include>

  <include if="$(arg gui)" file="$(find peppertrace)/launch/demonstration_gui.launch">
    <arg name="robot_ip" value="$(arg robot_ip)"/>
    <arg name="robot_port" value="$(arg robot_port)"/>
    <arg name="data_dir" value="$(arg data_dir)"/>
  </include>
</launch>
