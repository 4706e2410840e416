<launch>
  <!-- The demonstration GUI. The node runs under $PEPPERTRACE_PYTHON (default /usr/bin/python3),
       because the python3 first on PATH may lack rospy.
       unit_test:=true presses every button in the spec's order
       (CONNECT ... BROWSE, CLEAR), checks the commands on /gui/commands and exits. -->
  <arg name="unit_test" default="false"/>
  <arg name="step_s" default="1.0"/>
  <arg name="config" default="$(find peppertrace)/config/demonstration_gui.yaml"/>
  <node pkg="peppertrace" type="demonstration_gui" name="demonstration_gui" output="screen"
        required="true" launch-prefix="$(optenv PEPPERTRACE_PYTHON /usr/bin/python3)">
    <param name="config" value="$(arg config)"/>
    <param name="unit_test" value="$(arg unit_test)"/>
    <param name="step_s" value="$(arg step_s)"/>
  </node>
</launch>
