# The scripted sequence `make demo` runs (demo_script node; format in
# src/peppertrace/core/showcase_script.py): connect to the simulated Pepper, demonstrate from the
# video, record, stop, replay the recording just made, disconnect.
defaults:
  robot: sim
  port: 9559
  demo_name: demo
  record_s: 8          # seconds of demonstration recorded (the node's ~record_s overrides)
timeout_s: 30
steps:
  - send: CONNECT,{robot},{port}
  - wait_state: Robot_Connected_Idle
    timeout_s: 60
  # A NAOqi robot connects at once: wait for the camera frames and the skeletal model (its
  # latched status comes once its enable service is up) before demonstrating.
  - wait_allowed: START_DEMONSTRATE
    timeout_s: 60
  - wait_message: /skeletal_model/status
    timeout_s: 60
  - send: START_DEMONSTRATE
  - wait_state: Tracking           # a person found in the video
    timeout_s: 60
  - send: RECORD[estimated_angles, measured_angles, skeleton_feed]
  - send: START_RECORD,{demo_name}
  - wait_state: Logger_Recording
  - wait_s: "{record_s}"
  - send: STOP_RECORD
  - wait_state: Logger_NotRecording
  - send: STOP_DEMONSTRATE
  - wait_state: Robot_Connected_Idle
  - find_recording: "{demo_name}"
  - send: START_REPLAY,{recording}
  - wait_replay_end: {}
    timeout_s: 120
  - send: DISCONNECT
  - wait_state: Robot_Disconnected
