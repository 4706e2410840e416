# The behaviour of PepperTrace's demonstration recorder (spec D5.5.1.2, figures 4, 5 and 15),
# in the vocabulary of transitions' HierarchicalMachine. Loaded with yaml.safe_load and checked
# against DemonstrationModel by peppertrace.core.statechart.loader before the machine is built.
#
# Three parallel regions. Their order matters: an event handled by several regions is handled
# in this order, so DISCONNECT and a lost robot close the recording and stop an arm replay
# before the robot's own states are left.
#
# Every trigger that a user can send has a `command` (the /gui/commands word) and a `label`;
# `hints` say what to do when the trigger is refused in a state (longest state prefix wins).

name: demonstration
model: DemonstrationModel
initial: PepperTrace

triggers:
  # --- user commands (/gui/commands, keyboard, pedal) ---
  connect:
    command: CONNECT
    label: connect to the robot
    hints:
      Robot_Connecting: a connection is already being made; wait for it or DISCONNECT
      Robot_Connected: already connected; DISCONNECT first to connect elsewhere
  disconnect:
    command: DISCONNECT
    label: disconnect
    hints:
      Robot_Disconnected: not connected to a robot
  start_demonstrate:
    command: START_DEMONSTRATE
    label: start demonstrating
    hints:
      Robot_Disconnected: connect to the robot first (CONNECT,<ip>,<port>)
      Robot_Connecting: wait until the robot is connected
      Robot_Connected_Demonstrating: already demonstrating
  stop_demonstrate:
    command: STOP_DEMONSTRATE
    label: stop demonstrating
    hints:
      Robot: not demonstrating
  toggle_demonstrate:
    command: TOGGLE_DEMONSTRATE
    label: toggle demonstrating
    hints:
      Robot_Disconnected: connect to the robot first (CONNECT,<ip>,<port>)
      Robot_Connecting: wait until the robot is connected
  record:
    command: RECORD
    label: choose what to record
  start_record:
    command: START_RECORD
    label: start recording
    hints:
      Logger_Recording: already recording; STOP_RECORD first
  stop_record:
    command: STOP_RECORD
    label: stop recording
    hints:
      Logger_NotRecording: not recording
  toggle_record:
    command: TOGGLE_RECORD
    label: toggle recording
  start_replay:
    command: START_REPLAY
    label: start a replay
    hints:
      Player_Replaying: a replay is running; STOP_REPLAY first
  replay_last:
    command: REPLAY_LAST
    label: replay the last recording
    hints:
      Player_Replaying: a replay is running; STOP_REPLAY first
  stop_replay:
    command: STOP_REPLAY
    label: stop the replay
    hints:
      Player_Stopped: nothing is being replayed
  stop_all:
    command: STOP_ALL
    label: stop everything
    hints:
      PepperTrace: nothing is running
  list_demos:
    command: LIST_DEMOS
    label: list the recorded demonstrations
  delete_demo:
    command: DELETE_DEMO
    label: delete a demonstration
    hints:
      Logger_Recording: wait until the recording has stopped
  rename_demo:
    command: RENAME_DEMO
    label: rename a demonstration
    hints:
      Logger_Recording: wait until the recording has stopped
  # --- events from the system ---
  connected: {}
  connection_failed: {}
  robot_lost: {}
  demonstration_failed: {}
  person_found: {}
  person_lost: {}
  camera_lost: {}
  camera_ok: {}
  recording_failed: {}
  replay_finished: {}
  replay_failed: {}
  shutdown: {}

states:
  - name: PepperTrace
    on_enter: enter_session
    on_exit: exit_session
    parallel:
      - name: Logger
        initial: NotRecording
        children:
          - name: NotRecording
          - name: Recording
            on_enter: begin_recording
            on_exit: end_recording
        transitions:
          - {trigger: record, source: [NotRecording, Recording], dest: null, after: select_topics}
          - {trigger: start_record, source: NotRecording, dest: Recording}
          - {trigger: toggle_record, source: NotRecording, dest: Recording}
          - {trigger: stop_record, source: Recording, dest: NotRecording}
          - {trigger: toggle_record, source: Recording, dest: NotRecording}
          - {trigger: stop_all, source: Recording, dest: NotRecording}
          - {trigger: recording_failed, source: Recording, dest: NotRecording}
          # Close the bag before the robot goes, so a recording is never left half-written.
          - {trigger: disconnect, source: Recording, dest: NotRecording, conditions: robot_is_up}
          - {trigger: robot_lost, source: Recording, dest: NotRecording}
          - {trigger: shutdown, source: Recording, dest: NotRecording}
          - {trigger: list_demos, source: [NotRecording, Recording], dest: null, after: show_demos}
          - {trigger: delete_demo, source: NotRecording, dest: null, after: remove_demo}
          - {trigger: rename_demo, source: NotRecording, dest: null, after: rename_demo_files}

      - name: Player
        initial: Stopped
        children:
          - name: Stopped
          - name: Replaying
            on_enter: begin_replay
            on_exit: end_replay
        transitions:
          - {trigger: start_replay, source: Stopped, dest: Replaying, conditions: replay_allowed}
          - {trigger: replay_last, source: Stopped, dest: Replaying, conditions: last_replay_allowed}
          - {trigger: stop_replay, source: Replaying, dest: Stopped}
          - {trigger: stop_all, source: Replaying, dest: Stopped}
          - {trigger: replay_finished, source: Replaying, dest: Stopped}
          - {trigger: replay_failed, source: Replaying, dest: Stopped}
          # Two sources must never command the arms: a replay that commands them ends with the robot.
          - {trigger: disconnect, source: Replaying, dest: Stopped, conditions: replaying_arms}
          - {trigger: robot_lost, source: Replaying, dest: Stopped, conditions: replaying_arms}
          - {trigger: shutdown, source: Replaying, dest: Stopped}

      - name: Robot
        initial: Disconnected
        children:
          - name: Disconnected
            on_enter: enter_disconnected
          - name: Connecting
            on_enter: start_connecting
          - name: Connected
            initial: Idle
            on_enter: enter_connected
            on_exit: disconnect_robot
            children:
              - name: Idle
              - name: Demonstrating
                initial: PersonLost
                on_enter: enable_skeletal_model
                on_exit: disable_skeletal_model
                children:
                  - name: PersonLost
                    on_enter: enter_person_lost
                  - name: Tracking
                    on_enter: enter_tracking
                  - name: CameraLost
                    on_enter: enter_camera_lost
                    on_exit: exit_camera_lost
                transitions:
                  - {trigger: person_found, source: PersonLost, dest: Tracking}
                  - {trigger: person_lost, source: Tracking, dest: PersonLost}
                  - {trigger: camera_lost, source: [PersonLost, Tracking], dest: CameraLost}
                  - {trigger: camera_ok, source: CameraLost, dest: PersonLost}
            transitions:
              - {trigger: start_demonstrate, source: Idle, dest: Demonstrating, conditions: demonstration_allowed}
              - {trigger: toggle_demonstrate, source: Idle, dest: Demonstrating, conditions: demonstration_allowed}
              - {trigger: stop_demonstrate, source: Demonstrating, dest: Idle}
              - {trigger: toggle_demonstrate, source: Demonstrating, dest: Idle}
              - {trigger: stop_all, source: Demonstrating, dest: Idle}
              - {trigger: demonstration_failed, source: Demonstrating, dest: Idle}
        transitions:
          - {trigger: connect, source: Disconnected, dest: Connecting}
          - {trigger: connected, source: Connecting, dest: Connected}
          - {trigger: connection_failed, source: Connecting, dest: Disconnected}
          - {trigger: disconnect, source: [Connecting, Connected], dest: Disconnected}
          - {trigger: robot_lost, source: [Connecting, Connected], dest: Disconnected}
          - {trigger: shutdown, source: [Connecting, Connected], dest: Disconnected}
