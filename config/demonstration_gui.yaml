# demonstration_gui node (peppertrace.gui.config.SCHEMA lists every key, its type and default).
gui_system_logs_topic: /gui/system_logs
gui_commands_topic: /gui/commands
skeletal_model_feed_topic: /mediapipe/image_feed
skeletal_model_status_topic: /skeletal_model/status
joint_angles_topic: /peppertrace/joint_angles
head_command_topic: /pepper_dcm/Head_controller/command
left_hand_command_topic: /pepper_dcm/LeftHand_controller/command
right_hand_command_topic: /pepper_dcm/RightHand_controller/command
skeletal_model_events_topic: /peppertrace/skeletal_model/events
joint_states_topic: /joint_states
state_topic: /peppertrace/state
demos_topic: /peppertrace/demos
# Where BROWSE opens: keep it equal to demonstration_recorder's data_dir
# (launch arg data_dir:=... overrides both).
data_dir: ~/peppertrace_demos
# Shown at start (launch args robot_ip:=..., robot_port:=...); sim is the simulated Pepper.
robot_ip: sim
robot_port: 9559
plot_window_s: 10.0
redraw_hz: 30.0
max_sample_rate_hz: 100.0
limit_margin_rad: 0.02
log_max_lines: 2000
record_kinds: [estimated_angles, measured_angles, camera, skeleton_feed]
record_default: [estimated_angles, measured_angles]
default_filter: none
# Qt key sequences for the buttons (shown in their text); buttons not named keep the default.
button_shortcuts:
  connect: Ctrl+K
  disconnect: Ctrl+Shift+K
  start_demonstrate: F5
  stop_demonstrate: Shift+F5
  start_record: F6
  stop_record: Shift+F6
  start_replay: F7
  stop_replay: Shift+F7
  browse: Ctrl+O
  clear_log: Ctrl+L
  list_demos: F9
  replay_demo: Ctrl+P
  rename_demo: F2
  delete_demo: Del
  filter_1: Alt+1
  filter_2: Alt+2
  filter_3: Alt+3
  filter_4: Alt+4
  filter_5: Alt+5
  filter_6: Alt+6
# The recorder's keyboard bindings (its inputs.keyboard.bindings: same key names, same
# commands), also active while the window has the focus. The pedal is read by the recorder.
key_bindings:
  space: TOGGLE_RECORD
  d: TOGGLE_DEMONSTRATE
  r: REPLAY_LAST
  esc: STOP_ALL
window_size: [1600, 980]
