# Robot handlers (CONNECT,<ip>,<port>); defaults and meaning: peppertrace/core/robot_config.py.
robot: pepper            # key of peppertrace.ros.robot.ROBOT_HANDLERS; CONNECT,sim always uses sim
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
