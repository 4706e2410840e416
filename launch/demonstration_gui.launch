<launch>
  <!-- The demonstration GUI. robot_ip, robot_port and data_dir override the config file
       (empty: keep the file's value; peppertrace.launch passes its own).
       unit_test:=true presses every button in the spec's order
       (CONNECT ... BROWSE, CLEAR), checks the commands on /gui/commands and exits. -->
  <arg name="robot_ip" default="" doc="robot address shown at start (sim: the simulated Pepper)"/>
  <arg name="robot_port" default="" doc="NAOqi port shown at start"/>
  <arg name="data_dir" default="" doc="where BROWSE opens: the recorder's data_dir"/>
  <arg name="unit_test" default="false"/>
  <arg name="step_s" default="1.0"/>
  <arg name="report" default="" doc="file the window keeps a JSON of what it shows in (tests)"/>
  <arg name="config" default="$(find peppertrace)/config/demonstration_gui.yaml"/>
  <node pkg="peppertrace" type="demonstration_gui" name="demonstration_gui" output="screen"
        required="true">
    <param name="config" value="$(arg config)"/>
    <param name="robot_ip" type="str" value="$(arg robot_ip)"/>
    <param name="robot_port" type="str" value="$(arg robot_port)"/>
    <param name="data_dir" type="str" value="$(arg data_dir)"/>
    <param name="unit_test" value="$(arg unit_test)"/>
    <param name="step_s" value="$(arg step_s)"/>
    <param name="report" type="str" value="$(arg report)"/>
  </node>
</launch>
