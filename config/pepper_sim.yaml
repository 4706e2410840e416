# The simulated Pepper (pepper_sim node); defaults and meaning: peppertrace/core/robot_config.py.
left_command_topic: /pepper_dcm/LeftArm_controller/command
right_command_topic: /pepper_dcm/RightArm_controller/command
head_command_topic: /pepper_dcm/Head_controller/command
left_hand_command_topic: /pepper_dcm/LeftHand_controller/command
right_hand_command_topic: /pepper_dcm/RightHand_controller/command
joint_states_topic: /joint_states
rate_hz: 50.0
report_topic: /pepper_sim/report
stick_figure_topic: /pepper_sim/stick_figure
stick_figure_rate_hz: 4.0      # 0 turns the figure off
stick_figure_width: 480
stick_figure_height: 240
