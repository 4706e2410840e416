<launch>
  <!-- The skeletal model and its image source (spec sections 4.2, 5.2, 7).
       Live camera:     roslaunch peppertrace skeletal_model.launch
       Recorded video:  roslaunch peppertrace skeletal_model.launch video:=/path/to/video_input.bag
                        (a RealSense .bag, an .mp4/.avi/.mov or a folder of images)
       Unit test:       roslaunch peppertrace skeletal_model.launch unit_test:=true -->
  <arg name="unit_test" default="false"/>
  <arg name="video" default=""/>
  <arg name="config" default="$(find peppertrace)/config/skeletal_model.yaml"/>
  <!-- Start imitating at once instead of waiting for the statechart's enable call. -->
  <arg name="start_enabled" default="$(arg unit_test)"/>
  <!-- RealSense launch arguments of the specification. -->
  <arg name="align_depth" default="true"/>
  <arg name="color_fps" default="15"/>
  <arg name="color_width" default="1280"/>
  <arg name="color_height" default="720"/>
  <!-- Unit test stub camera. -->
  <arg name="stub_image" default="/usr/share/doc/opencv-doc/examples/data/messi5.jpg"/>
  <arg name="stub_depth_m" default="2.5"/>
  <arg name="stub_count" default="5"/>
  <arg name="stub_period" default="1.0"/>
  <arg name="stub_wait_for_go" default="false"/>   <!-- tests: publish once ~go is set -->
  <!-- Video driver. -->
  <arg name="video_fps" default="0"/>   <!-- 0: the recorded rate (image folders: 15) -->
  <!-- The camera the video stands for: frames beyond this rate are dropped by their times. -->
  <arg name="video_camera_fps" default="30"/>
  <arg name="video_loop" default="false"/>
  <arg name="video_max_frames" default="0"/>   <!-- 0: every frame -->
  <arg name="video_width" default="0"/>   <!-- 0: as recorded; else scaled to this width -->
  <!-- A plain ROS 1 bag (not a RealSense recording): its colour and aligned depth Image topics. -->
  <arg name="video_color_topic" default=""/>
  <arg name="video_depth_topic" default=""/>

  <node name="skeletal_model" pkg="peppertrace" type="skeletal_model" required="true"
        output="screen">
    <param name="config" value="$(arg config)"/>
    <param name="start_enabled" value="$(arg start_enabled)"/>
  </node>

  <node if="$(arg unit_test)" name="stub_camera" pkg="peppertrace" type="stub_camera"
        output="screen">
    <param name="image" value="$(arg stub_image)"/>
    <param name="depth_m" value="$(arg stub_depth_m)"/>
    <param name="count" value="$(arg stub_count)"/>
    <param name="period" value="$(arg stub_period)"/>
    <param name="wait_for_go" value="$(arg stub_wait_for_go)"/>
  </node>

  <group unless="$(arg unit_test)">
    <node if="$(eval video != '')" name="video_driver" pkg="peppertrace" type="video_driver"
          output="screen">
      <param name="path" value="$(arg video)"/>
      <param name="fps" value="$(arg video_fps)"/>
      <param name="camera_fps" value="$(arg video_camera_fps)"/>
      <param name="loop" value="$(arg video_loop)"/>
      <param name="max_frames" value="$(arg video_max_frames)"/>
      <param name="width" value="$(arg video_width)"/>
      <param name="bag_color_topic" value="$(arg video_color_topic)"/>
      <param name="bag_depth_topic" value="$(arg video_depth_topic)"/>
    </node>
    <!-- realsense2_camera where it is installed, else our pyrealsense2 node (same topics). -->
    <node if="$(eval video == '')" name="camera" pkg="peppertrace" type="realsense_camera"
          output="screen" required="true">
      <param name="align_depth" value="$(arg align_depth)"/>
      <param name="color_fps" value="$(arg color_fps)"/>
      <param name="color_width" value="$(arg color_width)"/>
      <param name="color_height" value="$(arg color_height)"/>
    </node>
  </group>
</launch>
