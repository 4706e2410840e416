<launch>
  <!-- A real Pepper's bring-up (spec section 6.2): NAOqi driver plus pepper_dcm's
       arm, head and hand controllers (the hip's Pelvis controller is never commanded).
       Needs naoqi_driver, pepper_robot (pepper_description) and pepper_dcm_robot
       (pepper_dcm_bringup, pepper_control, naoqi_dcm_driver) in the sourced workspace. -->
  <arg name="robot_ip" default="$(optenv NAO_IP 127.0.0.1)"/>
  <arg name="robot_port" default="$(optenv NAO_PORT 9559)"/>
  <arg name="roscore_ip" default="127.0.0.1"/>
  <arg name="network_interface" default="eth0"/>

  <include file="$(find naoqi_driver)/launch/naoqi_driver.launch">
    <arg name="nao_ip" value="$(arg robot_ip)"/>
    <arg name="nao_port" value="$(arg robot_port)"/>
    <arg name="roscore_ip" value="$(arg roscore_ip)"/>
    <arg name="network_interface" value="$(arg network_interface)"/>
  </include>

  <include file="$(find pepper_dcm_bringup)/launch/pepper_bringup.launch">
    <arg name="robot_ip" value="$(arg robot_ip)"/>
    <arg name="robot_port" value="$(arg robot_port)"/>
    <arg name="roscore_ip" value="$(arg roscore_ip)"/>
    <arg name="network_interface" value="$(arg network_interface)"/>
  </include>
</launch>
