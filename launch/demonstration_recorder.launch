<launch>
  <!-- The demonstration recorder: runs the demonstration statechart (no required arguments).
       unit_test:=true also runs the spec's stub sequence and ends the launch with it. -->
  <arg name="config" default="$(find peppertrace)/config/demonstration_recorder.yaml"/>
  <arg name="data_dir" default="" doc="overrides data_logger.data_dir"/>
  <arg name="demo_name" default="" doc="overrides data_logger.demo_name"/>
  <arg name="robot" default="" doc="pepper, naoqi or sim: overrides robot.yaml's robot"/>
  <arg name="network_interface" default="" doc="overrides robot.yaml's pepper.network_interface"/>
  <arg name="unit_test" default="false"/>

  <node pkg="peppertrace" type="demonstration_recorder" name="demonstration_recorder"
        output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="data_dir" value="$(arg data_dir)"/>
    <param name="demo_name" value="$(arg demo_name)"/>
    <param name="robot" value="$(arg robot)"/>
    <param name="network_interface" value="$(arg network_interface)"/>
  </node>

  <node if="$(arg unit_test)" pkg="peppertrace" type="demonstration_recorder_stub"
        name="demonstration_recorder_stub" output="screen" required="true">
    <param name="demo_name" value="unit_test"/>
  </node>
</launch>
