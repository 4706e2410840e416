<launch>
  <!-- The simulated Pepper's NAOqi face: ALMotion, ALRobotPosture, ALAutonomousLife and
       ALBasicAwareness over a real qi session on host:port, backed by the simulated arm.
       Then, with robot:=naoqi on the recorder: CONNECT,127.0.0.1,<port>. -->
  <arg name="host" default="127.0.0.1"/>
  <arg name="port" default="9559"/>
  <arg name="asleep" default="false" doc="start at rest without stiffness, as a robot just booted"/>
  <node unless="$(arg asleep)" pkg="peppertrace" type="pepper_naoqi_sim" name="pepper_naoqi_sim"
        output="screen" required="true" args="--host $(arg host) --port $(arg port)"/>
  <node if="$(arg asleep)" pkg="peppertrace" type="pepper_naoqi_sim" name="pepper_naoqi_sim"
        output="screen" required="true" args="--host $(arg host) --port $(arg port) --asleep"/>
</launch>
