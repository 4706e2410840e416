"""Config of the robot side: the simulated Pepper node and the robot handlers.

Every key has its default here (the one place they are documented); files only override.
`check` refuses unknown keys and wrong types with a message naming the key and the fix.
"""
import math

from peppertrace.core.config import check_config
from peppertrace.core.pepper import ARM_COMMAND_TOPICS
from . import topics

# The head and hand controllers' topics (pepper_dcm's), beside the arms' in both robots.
PART_TOPIC_DEFAULTS = {
    "head_command_topic": topics.HEAD_COMMAND,
    "left_hand_command_topic": topics.LEFT_HAND_COMMAND,
    "right_hand_command_topic": topics.RIGHT_HAND_COMMAND,
}

# config/pepper_sim.yaml (loaded as the pepper_sim node's private parameters).
PEPPER_SIM_DEFAULTS = {
    "left_command_topic": ARM_COMMAND_TOPICS["left"],    # trajectory_msgs/JointTrajectory in
    "right_command_topic": ARM_COMMAND_TOPICS["right"],
    **PART_TOPIC_DEFAULTS,                                # head, hands: JointTrajectory in
    "joint_states_topic": topics.JOINT_STATES,                # sensor_msgs/JointState out
    "rate_hz": 50.0,                                      # control and /joint_states rate
    "report_topic": topics.SIM_REPORT,                 # latched std_msgs/String, JSON
    "stick_figure_topic": topics.SIM_STICK_FIGURE,     # sensor_msgs/Image bgr8
    "stick_figure_rate_hz": 4.0,                          # 0 turns the figure off
    "stick_figure_width": 480,
    "stick_figure_height": 240,
}

# config/robot.yaml's naoqi section: Pepper driven through NAOqi's ALMotion over qi
# (peppertrace.ros.naoqi_robot); the prepare keys are the steps of its prepare sequence, in
# order (docs/robot.md).
NAOQI_DEFAULTS = {
    "port": 9559,                     # CONNECT,<ip> without a port
    "connect_timeout_s": 5.0,         # connection_failed when qi does not connect in this time
    "call_timeout_s": 10.0,           # longest wait for one prepare or restore call
    "lost_timeout_s": 1.5,            # robot_lost when getAngles does not answer in this time
    "rate_hz": 50.0,                  # /joint_states from getAngles(names, True)
    "joint_states_topic": topics.JOINT_STATES,
    "left_command_topic": ARM_COMMAND_TOPICS["left"],
    "right_command_topic": ARM_COMMAND_TOPICS["right"],
    **PART_TOPIC_DEFAULTS,
    "speed_fraction": 1.0,            # the safety rule's speed cap before ALMotion
    "autonomous_life_state": "disabled",   # '' leaves Autonomous Life alone
    "pause_awareness": True,
    "breath_off": True,
    "idle_posture_off": True,
    "wake_up": True,
    "posture": "",                    # e.g. Stand: goToPosture after wakeUp ('' = none)
    "posture_speed": 0.3,
    "arm_stiffness": 1.0,
    "restore": True,                  # undo the prepare steps on DISCONNECT / lost / shutdown
}

# Placeholders a bring-up argument may hold; CONNECT's address fills them in.
PLACEHOLDERS = ("{ip}", "{port}", "{network_interface}")

# config/robot.yaml: which handler CONNECT uses, and how each one brings its robot up.
ROBOT_DEFAULTS = {
    "robot": "pepper",            # a key of peppertrace.ros.robot.ROBOT_HANDLERS; ip 'sim' -> sim
    "ready_topic": topics.JOINT_STATES,   # connected once a message arrives here
    "ready_timeout_s": 30.0,      # connection_failed when nothing arrives in this time
    "stop_timeout_s": 10.0,       # after SIGINT, wait this long before terminating
    "silence_timeout_s": 3.0,     # robot_lost when ready_topic falls silent this long (0: never)
    "sim": {
        "package": "peppertrace",
        "launch": "pepper_sim.launch",
        "args": {},
        "requires": [],
    },
    "pepper": {
        "package": "peppertrace",
        # Brings up naoqi_driver and pepper_dcm (the spec's section 6.2 bring-up).
        "launch": "pepper_robot.launch",
        "args": {"robot_ip": "{ip}", "robot_port": "{port}",
                 "network_interface": "{network_interface}"},
        "requires": ["naoqi_driver", "pepper_dcm_bringup", "pepper_control",
                     "pepper_description", "naoqi_dcm_driver"],
        "network_interface": "eth0",  # the network interface of this computer facing Pepper
        "install_hint": (
            "install Pepper's ROS drivers into a catkin workspace and source it: "
            "naoqi_driver (https://github.com/ros-naoqi/naoqi_driver), pepper_robot "
            "(https://github.com/ros-naoqi/pepper_robot: pepper_description) and "
            "pepper_dcm_robot (https://github.com/ros-naoqi/pepper_dcm_robot: pepper_dcm_bringup, "
            "pepper_control, naoqi_dcm_driver); then `rospack find naoqi_driver` must print a path. "
            "Without a robot, use CONNECT,sim"),
    },
    "naoqi": dict(NAOQI_DEFAULTS),
}


def _finite_non_negative(value):
    if not math.isfinite(value) or value < 0:
        return "must be a finite number >= 0"
    return None


def _above_zero(value):
    if not math.isfinite(value) or value <= 0:
        return "must be a finite number above 0 (50 is Pepper's)"
    return None


def _at_least_40(value):
    return None if value >= 40 else "use at least 40x40 pixels for the stick figure"


DESCRIPTIONS = {
    "left_command_topic": "left arm trajectory_msgs/JointTrajectory in",
    "right_command_topic": "right arm trajectory_msgs/JointTrajectory in",
    "head_command_topic": "head (HeadYaw, HeadPitch) trajectory_msgs/JointTrajectory in",
    "left_hand_command_topic": "left hand (LHand) trajectory_msgs/JointTrajectory in",
    "right_hand_command_topic": "right hand (RHand) trajectory_msgs/JointTrajectory in",
    "joint_states_topic": "sensor_msgs/JointState out (position and velocity)",
    "rate_hz": "control and /joint_states rate",
    "report_topic": "latched JSON: received, refused, clamped, speed_limited, head_clamped...",
    "stick_figure_topic": "bgr8 image of Pepper's arms, head and hands, front and side",
    "stick_figure_rate_hz": "stick figure rate; 0 turns it off",
    "stick_figure_width": "stick figure width, pixels",
    "stick_figure_height": "stick figure height, pixels",
    "robot": "handler for CONNECT (a key of ROBOT_HANDLERS); CONNECT,sim always uses sim",
    "ready_topic": "connected once a message arrives here",
    "ready_timeout_s": "connection_failed when nothing arrives in this time",
    "stop_timeout_s": "after SIGINT, wait this long before terminating the bring-up",
    "silence_timeout_s": "robot_lost when ready_topic falls silent this long (0: never)",
    "package": "ROS package of the bring-up launch file",
    "launch": "bring-up launch file started on CONNECT",
    "args": "launch arguments; {ip}, {port}, {network_interface} are filled in",
    "requires": "ROS packages that must be installed, checked before starting",
    "network_interface": "this computer's network interface facing the robot",
    "install_hint": "what to tell the user when a required package is missing",
    "port": "NAOqi's port when CONNECT gives none",
    "connect_timeout_s": "connection_failed when qi does not connect in this time",
    "call_timeout_s": "longest wait for one prepare or restore call",
    "lost_timeout_s": "robot_lost when getAngles does not answer in this time (< 2)",
    "speed_fraction": "safety rule's speed cap (fraction of Pepper's maximum), in (0, 1]",
    "autonomous_life_state": "ALAutonomousLife.setState on connect ('' leaves it alone)",
    "pause_awareness": "ALBasicAwareness.pauseAwareness on connect",
    "breath_off": "ALMotion.setBreathEnabled('Arms', False) on connect",
    "idle_posture_off": "ALMotion.setIdlePostureEnabled('Arms', False) on connect",
    "wake_up": "ALMotion.wakeUp on connect",
    "posture": "ALRobotPosture.goToPosture after wakeUp ('' = none)",
    "posture_speed": "goToPosture's speed fraction",
    "arm_stiffness": "ALMotion.setStiffnesses of the arm joints on connect",
    "restore": "undo the prepare steps on DISCONNECT, shutdown or a lost robot",
}


def _schema(defaults, checks=None):
    """A core.config schema from a defaults table: the type is the default's type."""
    checks = checks or {}
    schema = {}
    for key, default in defaults.items():
        kind = float if isinstance(default, float) else type(default)
        check = checks.get(key, _finite_non_negative if kind is float else None)
        schema[key] = (kind, default, DESCRIPTIONS[key], check)
    return schema


PEPPER_SIM_SCHEMA = _schema(PEPPER_SIM_DEFAULTS, {
    "rate_hz": _above_zero, "stick_figure_width": _at_least_40,
    "stick_figure_height": _at_least_40})

# The keys of one handler's section (another robot adds a section with these keys).
HANDLER_SECTION_DEFAULTS = {
    "package": "", "launch": "", "args": {}, "requires": [], "network_interface": "",
    "install_hint": "",
}
HANDLER_SCHEMA = _schema(HANDLER_SECTION_DEFAULTS)


def _fraction(value):
    if not math.isfinite(value) or not 0 < value <= 1:
        return "must be a fraction in (0, 1]"
    return None


def _lost_timeout(value):
    if not math.isfinite(value) or not 0 < value < 2:
        return "must be above 0 and below 2 s (a lost robot is reported within 2 s)"
    return None


def _port_number(value):
    return None if 1 <= value <= 65535 else "must be a port in 1..65535 (NAOqi's is 9559)"


def _joint_states_rate(value):
    if not math.isfinite(value) or not 20 <= value <= 200:
        return "must be 20..200 Hz (the GUI, recorder and replay need /joint_states at 20 Hz)"
    return None


NAOQI_SCHEMA = _schema(NAOQI_DEFAULTS, {
    "port": _port_number, "connect_timeout_s": _above_zero, "call_timeout_s": _above_zero,
    "lost_timeout_s": _lost_timeout, "rate_hz": _joint_states_rate, "speed_fraction": _fraction,
    "posture_speed": _fraction, "arm_stiffness": lambda v: None if 0 <= v <= 1 else
    "must be a stiffness in 0..1"})
SECTION_SCHEMAS = {"naoqi": NAOQI_SCHEMA}
ROBOT_SCHEMA = _schema({k: v for k, v in ROBOT_DEFAULTS.items() if not isinstance(v, dict)})


def pepper_sim_config(values=None, where="config/pepper_sim.yaml"):
    return check_config(dict(values or {}), PEPPER_SIM_SCHEMA, source=where)


def robot_config(values=None, where="config/robot.yaml"):
    """Checked robot config; a mapping under a new key is another robot's handler section."""
    values = dict(values or {})
    sections = {k: v for k, v in values.items() if isinstance(v, dict)}
    cfg = check_config({k: v for k, v in values.items() if k not in sections}, ROBOT_SCHEMA,
                       source=where)
    for name in ("sim", "pepper"):
        sections[name] = {**ROBOT_DEFAULTS[name], **sections.get(name, {})}
    sections.setdefault("naoqi", {})
    for name, section in sections.items():
        cfg[name] = check_config(section, SECTION_SCHEMAS.get(name, HANDLER_SCHEMA),
                                 source=f"{where}: {name}")
    return cfg


def fill_placeholders(args, ip, port, network_interface):
    """Bring-up arguments with CONNECT's address filled in, as `name:=value` strings."""
    values = {"{ip}": str(ip), "{port}": "" if port is None else str(port),
              "{network_interface}": str(network_interface)}
    out = []
    for name, template in dict(args).items():
        text = str(template)
        for placeholder, value in values.items():
            text = text.replace(placeholder, value)
        out.append(f"{name}:={text}")
    return out
