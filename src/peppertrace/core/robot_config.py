"""Config of the robot side: the simulated Pepper node and the robot handlers.

Every key has its default here (the one place they are documented); files only override.
`check` refuses unknown keys and wrong types with a message naming the key and the fix.
"""
import copy
import math

from peppertrace.core.pepper import ARM_COMMAND_TOPICS

# config/pepper_sim.yaml (loaded as the pepper_sim node's private parameters).
PEPPER_SIM_DEFAULTS = {
    "left_command_topic": ARM_COMMAND_TOPICS["left"],    # trajectory_msgs/JointTrajectory in
    "right_command_topic": ARM_COMMAND_TOPICS["right"],
    "joint_states_topic": "/joint_states",                # sensor_msgs/JointState out
    "rate_hz": 50.0,                                      # control and /joint_states rate
    "report_topic": "/pepper_sim/report",                 # latched std_msgs/String, JSON
    "stick_figure_topic": "/pepper_sim/stick_figure",     # sensor_msgs/Image bgr8
    "stick_figure_rate_hz": 4.0,                          # 0 turns the figure off
    "stick_figure_width": 480,
    "stick_figure_height": 240,
}

# Placeholders a bring-up argument may hold; CONNECT's address fills them in.
PLACEHOLDERS = ("{ip}", "{port}", "{network_interface}")

# config/robot.yaml: which handler CONNECT uses, and how each one brings its robot up.
ROBOT_DEFAULTS = {
    "robot": "pepper",            # a key of peppertrace.ros.robot.ROBOT_HANDLERS; ip 'sim' -> sim
    "ready_topic": "/joint_states",   # connected once a message arrives here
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


def _type_name(value):
    return {bool: "true/false", int: "a whole number", float: "a number", str: "text",
            list: "a list", dict: "a mapping"}.get(type(value), type(value).__name__)


def check(values, defaults, where):
    """Return `defaults` overridden by `values`; raise ValueError naming a bad key and the fix."""
    out = copy.deepcopy(defaults)
    for key, value in dict(values or {}).items():
        if key not in defaults:
            raise ValueError(f"unknown key '{key}' in {where}: known keys are "
                             f"{', '.join(sorted(defaults))}")
        default = defaults[key]
        if isinstance(default, dict) and default and isinstance(value, dict) \
                and key not in ("args",):
            out[key] = check(value, default, f"{where}: {key}")
            continue
        ok = isinstance(value, type(default)) and not (isinstance(value, bool)
                                                       and not isinstance(default, bool))
        if isinstance(default, float) and isinstance(value, int) and not isinstance(value, bool):
            value, ok = float(value), True
        if not ok:
            raise ValueError(f"'{key}' in {where} is {value!r}: it must be {_type_name(default)} "
                             f"(default {default!r})")
        if isinstance(value, float) and (not math.isfinite(value) or value < 0):
            raise ValueError(f"'{key}' in {where} is {value}: it must be a finite number >= 0")
        out[key] = value
    return out


def pepper_sim_config(values=None, where="config/pepper_sim.yaml"):
    cfg = check(values, PEPPER_SIM_DEFAULTS, where)
    if cfg["rate_hz"] <= 0:
        raise ValueError(f"'rate_hz' in {where} is {cfg['rate_hz']}: it must be above 0 (50 is "
                         "Pepper's)")
    if cfg["stick_figure_width"] < 40 or cfg["stick_figure_height"] < 40:
        raise ValueError(f"stick figure size in {where} is {cfg['stick_figure_width']}x"
                         f"{cfg['stick_figure_height']}: use at least 40x40")
    return cfg


# The keys of one handler's section (another robot adds a section with these keys).
HANDLER_SECTION_DEFAULTS = {
    "package": "", "launch": "", "args": {}, "requires": [], "network_interface": "",
    "install_hint": "",
}


def robot_config(values=None, where="config/robot.yaml"):
    """Checked robot config; a mapping under a new key is another robot's handler section."""
    values = dict(values or {})
    extra = {k: v for k, v in values.items() if k not in ROBOT_DEFAULTS and isinstance(v, dict)}
    cfg = check({k: v for k, v in values.items() if k not in extra}, ROBOT_DEFAULTS, where)
    for name, section in extra.items():
        cfg[name] = check(section, HANDLER_SECTION_DEFAULTS, f"{where}: {name}")
    for name in ("sim", "pepper"):
        cfg[name] = {**HANDLER_SECTION_DEFAULTS, **cfg[name]}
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
