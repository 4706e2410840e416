"""Config of the robot side: the simulated Pepper node and the robot handlers.

Every key has its default here (the one place they are documented); files only override.
`check` refuses unknown keys and wrong types with a message naming the key and the fix.
"""
import math

from peppertrace.core.config import check_config
from peppertrace.core.pepper import ARM_COMMAND_TOPICS
from . import topics

# config/pepper_sim.yaml (loaded as the pepper_sim node's private parameters).
PEPPER_SIM_DEFAULTS = {
    "left_command_topic": ARM_COMMAND_TOPICS["left"],    # trajectory_msgs/JointTrajectory in
    "right_command_topic": ARM_COMMAND_TOPICS["right"],
    "joint_states_topic": topics.JOINT_STATES,                # sensor_msgs/JointState out
    "rate_hz": 50.0,                                      # control and /joint_states rate
    "report_topic": topics.SIM_REPORT,                 # latched std_msgs/String, JSON
    "stick_figure_topic": topics.SIM_STICK_FIGURE,     # sensor_msgs/Image bgr8
    "stick_figure_rate_hz": 4.0,                          # 0 turns the figure off
    "stick_figure_width": 480,
    "stick_figure_height": 240,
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
    "joint_states_topic": "sensor_msgs/JointState out (position and velocity)",
    "rate_hz": "control and /joint_states rate",
    "report_topic": "latched JSON: received, refused, clamped, speed_limited",
    "stick_figure_topic": "bgr8 image of Pepper's arms, front and side",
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
    for name, section in sections.items():
        cfg[name] = check_config(section, HANDLER_SCHEMA, source=f"{where}: {name}")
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
