# skeletal_model node configuration. Every key is checked at start (see
# src/peppertrace/core/skeletal_config.py for types and meanings); a missing key takes the
# default written there, an unknown or mistyped key stops the node with a message.

# --- specification, table 1
# Fallback intrinsics of the colour camera (pixels) for image_width x image_height; a
# published CameraInfo wins. `peppertrace camera intrinsics` writes the connected camera's.
camera_intrinsics: [[910.0, 0.0, 640.0], [0.0, 910.0, 360.0], [0.0, 0.0, 1.0]]
image_width: 1280
image_height: 720
color_image_topic: /camera/color/image_raw
depth_image_topic: /camera/aligned_depth_to_color/image_raw
left_arm_command_topic: /pepper_dcm/LeftArm_controller/command
right_arm_command_topic: /pepper_dcm/RightArm_controller/command
gui_commands_topic: /gui/commands
skeletal_model_feed_topic: /mediapipe/image_feed

# --- this implementation
camera_info_topic: /camera/color/camera_info
joint_states_topic: /joint_states   # the robot's measured pose: demonstrations start from it
head_command_topic: /pepper_dcm/Head_controller/command
left_hand_command_topic: /pepper_dcm/LeftHand_controller/command
right_hand_command_topic: /pepper_dcm/RightHand_controller/command
imitate: {arms: true, head: true, hands: true}   # each part can be switched off
joint_angles_topic: /peppertrace/joint_angles
events_topic: /peppertrace/skeletal_model/events
system_logs_topic: /gui/system_logs
enable_service: /skeletal_model/enable
status_topic: /skeletal_model/status
start_enabled: false          # the statechart's Demonstrating state enables it
sync_slop: 0.05               # s between a colour and a depth stamp of one pair
frame_queue: 2                # frames waiting for inference; the oldest dropped beyond
model: full                   # lite, full or heavy
inference_threads: null       # null: every usable core, or one when measured faster
hand_crops: true              # hands' openness from MediaPipe's hand model on wrist crops
hand_crop_every: 4            # each hand read once in this many frames (hands take turns)
hand_model: full              # lite or full
min_detection_confidence: 0.5
min_tracking_confidence: 0.5
min_visibility: 0.5
depth_window: 5               # px, median of the valid depths in this window
min_depth_m: 0.2
max_depth_m: 6.0
depth_wait_s: 1.0             # no depth for this long: use MediaPipe world landmarks
filter: mean
filter_params: {}
speed_fraction: 0.5
feed_rate_hz: 10.0           # Hz; a modest rate: each feed image costs the node time
feed_width: 640               # px; the feed is scaled down before drawing (0: full size)
camera_timeout_s: 1.0
command_time_s: 0.0           # 0: one frame period
