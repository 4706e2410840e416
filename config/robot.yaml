# Robot handlers (CONNECT,<ip>,<port>); defaults and meaning: peppertrace/core/robot_config.py.
robot: pepper            # naoqi (ALMotion over qi) or pepper (DCM bring-up); CONNECT,sim always uses sim
ready_topic: /joint_states
ready_timeout_s: 30.0
stop_timeout_s: 10.0
silence_timeout_s: 3.0
sim:
  package: peppertrace
  launch: pepper_sim.launch
pepper:
  package: peppertrace
  launch: pepper_robot.launch
  network_interface: eth0   # this computer's interface facing Pepper (ip link)
  args:
    robot_ip: "{ip}"
    robot_port: "{port}"
    network_interface: "{network_interface}"
  requires: [naoqi_driver, pepper_dcm_bringup, pepper_control, pepper_description, naoqi_dcm_driver]
naoqi:                   # robot: naoqi -- Pepper through NAOqi's ALMotion over qi (docs/robot.md)
  port: 9559
  connect_timeout_s: 5.0
  lost_timeout_s: 1.5    # robot_lost when getAngles does not answer in this time
  rate_hz: 50.0          # /joint_states from ALMotion.getAngles(names, True)
  speed_fraction: 1.0    # the safety rule's cap before ALMotion (senders use their own, lower)
  # The prepare sequence on CONNECT, in this order; restore undoes it on DISCONNECT,
  # shutdown and a lost robot.
  autonomous_life_state: disabled   # '' leaves Autonomous Life alone
  pause_awareness: true
  breath_off: true
  idle_posture_off: true
  wake_up: true
  posture: ""            # e.g. Stand
  arm_stiffness: 1.0
  restore: true
