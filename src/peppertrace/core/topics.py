"""The topic contract: every default topic and service name, defined once.

Config schemas (core/*_config.py, gui/config.py), nodes, the GUI, the showcase report and
the tests take their defaults from here; a deployment renames a topic in config/*.yaml, not
in code. docs/ARCHITECTURE.md's topic table is generated from CONTRACT (make docs).
"""
COLOR_IMAGE = "/camera/color/image_raw"
CAMERA_INFO = "/camera/color/camera_info"
DEPTH_IMAGE = "/camera/aligned_depth_to_color/image_raw"
LEFT_ARM_COMMAND = "/pepper_dcm/LeftArm_controller/command"
RIGHT_ARM_COMMAND = "/pepper_dcm/RightArm_controller/command"
HEAD_COMMAND = "/pepper_dcm/Head_controller/command"
LEFT_HAND_COMMAND = "/pepper_dcm/LeftHand_controller/command"
RIGHT_HAND_COMMAND = "/pepper_dcm/RightHand_controller/command"
JOINT_ANGLES = "/peppertrace/joint_angles"
JOINT_STATES = "/joint_states"
SKELETON_FEED = "/mediapipe/image_feed"
GUI_COMMANDS = "/gui/commands"
SYSTEM_LOGS = "/gui/system_logs"
STATE = "/peppertrace/state"
RECORDINGS = "/peppertrace/demos"
SKELETAL_EVENTS = "/peppertrace/skeletal_model/events"
SKELETAL_STATUS = "/skeletal_model/status"
SKELETAL_ENABLE = "/skeletal_model/enable"
SIM_REPORT = "/pepper_sim/report"
SIM_STICK_FIGURE = "/pepper_sim/stick_figure"


def log_history_topic(logs_topic):
    """Where the recorder latches its recent log lines: beside whatever the logs topic is
    called, so renaming the logs topic in config renames this one too."""
    return logs_topic.rstrip("/") + "/history"


SYSTEM_LOG_HISTORY = "/gui/system_logs/history"   # = log_history_topic(SYSTEM_LOGS)

# (name, type, who publishes) for the documentation.
CONTRACT = (
    (COLOR_IMAGE, "sensor_msgs/Image", "camera / video driver / replay of a RealSense .bag"),
    (CAMERA_INFO, "sensor_msgs/CameraInfo", "camera / video driver / replay of a RealSense .bag"),
    (DEPTH_IMAGE, "sensor_msgs/Image (16UC1 mm or 32FC1 m)",
     "camera / video driver / replay of a RealSense .bag"),
    (LEFT_ARM_COMMAND, "trajectory_msgs/JointTrajectory", "skeletal_model, replay"),
    (RIGHT_ARM_COMMAND, "trajectory_msgs/JointTrajectory", "skeletal_model, replay"),
    (HEAD_COMMAND, "trajectory_msgs/JointTrajectory (HeadYaw, HeadPitch)", "skeletal_model, replay"),
    (LEFT_HAND_COMMAND, "trajectory_msgs/JointTrajectory (LHand, 0 closed .. 1 open; the rule "
                        "keeps it in the robot's 0.02 .. 0.98)", "skeletal_model, replay"),
    (RIGHT_HAND_COMMAND, "trajectory_msgs/JointTrajectory (RHand, 0 closed .. 1 open; the rule "
                         "keeps it in the robot's 0.02 .. 0.98)", "skeletal_model, replay"),
    (JOINT_ANGLES, "sensor_msgs/JointState (the imitated angles: arms, head, hands; parts not "
                   "tracked at their held angles)", "skeletal_model"),
    (JOINT_STATES, "sensor_msgs/JointState",
     "robot (pepper_sim, or the naoqi handler from ALMotion.getAngles)"),
    (SKELETON_FEED, "sensor_msgs/Image (bgr8, skeleton drawn; header = the camera image's, as "
                    "the command made from it)", "skeletal_model"),
    (GUI_COMMANDS, "std_msgs/String (grammar in core/commands.py)",
     "GUI, stubs, input handlers, demo_script"),
    (SYSTEM_LOGS, "std_msgs/String `[LEVEL] [Component] text`",
     "demonstration_recorder, skeletal_model"),
    (SYSTEM_LOG_HISTORY, "std_msgs/String, latched, JSON list of the recorder's recent "
                         "system-log lines (oldest first)", "demonstration_recorder"),
    (STATE, 'std_msgs/String, latched, JSON `{"states": [...], "allowed": {"CONNECT": null or '
            '"why not"}}`', "demonstration_recorder"),
    (RECORDINGS, "std_msgs/String, latched, JSON list of the recorded demos and their "
                 "recordings", "demonstration_recorder"),
    (SKELETAL_EVENTS, "std_msgs/String `person_found` / `person_lost` (any arm / none), "
                      "`left_arm_found` / `left_arm_lost`, `right_arm_found` / "
                      "`right_arm_lost`, `camera_lost` / `camera_ok`", "skeletal_model"),
    (SKELETAL_STATUS, 'std_msgs/String, latched JSON: counts, rates, timings, `"tracked": '
                      '{"left_arm", "right_arm", "head", "left_hand", "right_hand": bool}`',
     "skeletal_model"),
    (SKELETAL_ENABLE, "std_srvs/SetBool service", "skeletal_model"),
    (SIM_REPORT, 'std_msgs/String, latched JSON {"refused": n, "clamped": n, '
                 '"speed_limited": n, "head_clamped": n, ...}', "pepper_sim"),
    (SIM_STICK_FIGURE, "sensor_msgs/Image (bgr8)", "pepper_sim"),
)


def table():
    """The topic contract as a Markdown table."""
    rows = ["| topic | type | who publishes |", "|---|---|---|"]
    rows += [f"| {name} | {kind} | {who} |" for name, kind, who in CONTRACT]
    return "\n".join(rows) + "\n"
