# demonstration_recorder: every key, its default and meaning in
# src/peppertrace/core/recorder_config.py (and the README's configuration reference).
gui_system_logs_topic: /gui/system_logs
gui_commands_topic: /gui/commands
skeletal_model_feed_topic: /mediapipe/image_feed
state_topic: /peppertrace/state
demos_topic: /peppertrace/demos
robot_config: robot.yaml
data_logger:
  topics_list: [estimated_angles]
  data_dir: ~/peppertrace_demos
  demo_name: demo
replay:
  lead_in_speed_fraction: 0.2
  extra_roots: []      # folders besides data_dir that START_REPLAY may read (e.g. offline output)
  command_topics: []   # more JointTrajectory robot topics to replay through the safety rule
inputs:
  keyboard: {}
  pedal: null
