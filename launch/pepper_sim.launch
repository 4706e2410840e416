<launch>
  <!-- The simulated Pepper: arm controller topics in, /joint_states out (config/pepper_sim.yaml). -->
  <arg name="config" default="$(find peppertrace)/config/pepper_sim.yaml"/>
  <arg name="stick_figure_rate_hz" default="4.0"/>
  <node pkg="peppertrace" type="pepper_sim" name="pepper_sim" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="stick_figure_rate_hz" value="$(arg stick_figure_rate_hz)"/>
  </node>
</launch>
