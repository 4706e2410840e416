<launch>
  <!-- `make demo`: the real system on a recorded video, with no robot, camera or display.
       Video driver -> skeletal model -> demonstration recorder (CONNECT,sim brings up the
       simulated Pepper) driven by the demo_script node (config/demo_script.yaml), or by the
       GUI with gui:=true. Run it through `make demo` / `python -m peppertrace.showcase.run`, which
       also starts a private roscore and writes the report; by hand:
         roslaunch peppertrace demo.launch data_dir:=/tmp/demo -->
  <arg name="video" default="$(find peppertrace)/.cache/samples/pose2sim/videos/cam01.mp4"/>
  <!-- The sample clip is 1.7 s at 60 fps: looped at its real pace, every other frame (a
       30 fps camera's frames, video_camera_fps), it stands for a camera. -->
  <arg name="video_loop" default="true"/>
  <arg name="video_camera_fps" default="30"/>
  <arg name="video_fps" default="0"/>
  <arg name="video_max_frames" default="0"/>
  <arg name="video_width" default="360"/>   <!-- 1080x1920 phone frames scaled to 360x640 -->
  <arg name="data_dir" default="$(optenv HOME /tmp)/.ros/peppertrace/demos"/>
  <arg name="gui" default="false"/>
  <arg name="script" default="$(find peppertrace)/config/demo_script.yaml"/>
  <arg name="result" default=""/>   <!-- demo_script writes its outcome (JSON) here -->
  <arg name="record_s" default=""/>   <!-- overrides the script's record_s -->
  <arg name="gui_report" default=""/>   <!-- with gui:=true: the GUI's JSON of what it shows -->
  <!-- robot:=naoqi robot_ip:=127.0.0.1 robot_port:=<port>: through a NAOqi face (or robot)
       instead of CONNECT,sim; make demo with the option robot naoqi (README) starts the face. -->
  <arg name="robot" default="sim"/>
  <arg name="robot_ip" default="sim"/>
  <arg name="robot_port" default="9559"/>

  <include file="$(find peppertrace)/launch/skeletal_model.launch">
    <arg name="video" value="$(arg video)"/>
    <arg name="video_fps" value="$(arg video_fps)"/>
    <arg name="video_camera_fps" value="$(arg video_camera_fps)"/>
    <arg name="video_loop" value="$(arg video_loop)"/>
    <arg name="video_max_frames" value="$(arg video_max_frames)"/>
    <arg name="video_width" value="$(arg video_width)"/>
  </include>

  <include file="$(find peppertrace)/launch/demonstration_recorder.launch">
    <arg name="data_dir" value="$(arg data_dir)"/>
    <arg name="robot" value="$(arg robot)"/>
  </include>

  <node unless="$(arg gui)" pkg="peppertrace" type="demo_script" name="demo_script"
        output="screen" required="true">
    <param name="script" value="$(arg script)"/>
    <param name="result" value="$(arg result)"/>
    <param name="record_s" value="$(arg record_s)"/>
    <param name="robot" type="str" value="$(arg robot_ip)"/>
    <param name="port" type="str" value="$(arg robot_port)"/>
  </node>

  <include if="$(arg gui)" file="$(find peppertrace)/launch/demonstration_gui.launch">
    <arg name="robot_ip" value="$(arg robot_ip)"/>
    <arg name="robot_port" value="$(arg robot_port)"/>
    <arg name="data_dir" value="$(arg data_dir)"/>
    <arg name="report" value="$(arg gui_report)"/>
  </include>
</launch>
