"""demonstration_recorder node: runs the demonstration statechart; every input is a trigger.

ROS callbacks and input devices only parse and post; the node's main loop is the one thread
that fires triggers, so the machine is never entered twice at once.
"""
import threading
from pathlib import Path

import rospy
from std_msgs.msg import String

from peppertrace.core import commands, recorder_config
from peppertrace.core.config import ConfigError, read_yaml_file
from peppertrace.core.demonstration import DemonstrationModel
from peppertrace.core.interfaces import InterfaceError
from peppertrace.paths import demonstration_chart

RECORDER = "Demo Recorder"
# How often the loop looks at the world when no trigger comes (a trigger wakes it at once):
# the guards behind the GUI's "allowed" map (frames arriving, a replay ending) change at
# human pace, and asking every guard costs more than the idle node should.
POLL_S = 0.2


class DemonstrationRecorder:
    """The node: builds the components from config, wires inputs to the chart, runs the loop."""

    def __init__(self, cfg, config_path, robot=None):
        from peppertrace.io.inputs import make_input_handlers
        from peppertrace.ros.data_logger import RosbagDataLogger
        from peppertrace.ros.recordings import RosRecordingsLibrary
        from peppertrace.ros.information_display import RosInformationDisplay
        from peppertrace.ros.player import BagPlayer
        from peppertrace.ros.robot import make_robot_handler
        from peppertrace.ros.skeletal_switch import RosSkeletalModelSwitch

        self.cfg = cfg
        self._state_asked = threading.Event()
        dl = cfg["data_logger"]
        self.display = RosInformationDisplay(cfg["gui_system_logs_topic"], cfg["state_topic"],
                                             cfg["demos_topic"])
        show = self.display.show
        self.logger = RosbagDataLogger(dl["data_dir"], dl["demo_name"], dl["topics_list"],
                                       dl["topics"], display=show,
                                       max_topics=dl["max_record_topics"])
        # Replaying these would act on the recorder itself (its commands, its own outputs).
        own = [cfg[k] for k in ("gui_commands_topic", "gui_system_logs_topic", "state_topic",
                                "demos_topic", "skeletal_model_events_topic")]
        self.player = BagPlayer(dl["data_dir"], dl["topics"], display=show,
                                speed_fraction=cfg["replay"]["lead_in_speed_fraction"],
                                replay_speed_fraction=cfg["replay"]["speed_fraction"],
                                extra_roots=cfg["replay"]["extra_roots"],
                                command_topics=cfg["replay"]["command_topics"],
                                never_replay=own)
        self.robot = robot or make_robot_handler(self._robot_config(config_path))
        self.skeletal = RosSkeletalModelSwitch(cfg["skeletal_model_enable_service"],
                                               cfg["color_image_topic"],
                                               cfg["skeletal_model_events_topic"],
                                               frame_timeout_s=cfg["frame_timeout_s"])
        self.library = RosRecordingsLibrary(dl["data_dir"], dl["purge_trash_days"], display=show)
        self.chart = DemonstrationModel.start(self.robot, self.logger, self.player,
                                              self.skeletal, self.display, library=self.library,
                                              path=demonstration_chart())
        self.inputs = make_input_handlers(
            {k: v for k, v in cfg["inputs"].items() if v is not None}, self.command, show)
        self._sub = rospy.Subscriber(cfg["gui_commands_topic"], String,
                                     lambda msg: self.command(msg.data), queue_size=100)

    def _robot_config(self, config_path):
        path = Path(config_path).parent / self.cfg["robot_config"]
        values = read_yaml_file(path, "robot configuration (robot_config)") or {}
        if not isinstance(values, dict):
            raise ConfigError(f"{path}: the robot configuration must be a mapping of key: "
                              "value pairs")
        if self.cfg["robot"]:
            values["robot"] = self.cfg["robot"]
        iface = rospy.get_param("~network_interface", "")
        if iface:
            values.setdefault("pepper", {})["network_interface"] = iface
        return values

    def command(self, text):
        """Parse a command string (any thread) and post its trigger; errors go to the user."""
        try:
            cmd = commands.parse(text)
        except commands.CommandError as exc:
            self.display.show("ERROR", RECORDER, str(exc))
            return
        except Exception as exc:  # noqa: BLE001 -- no command may end the node
            shown = commands.describe(text)
            self.display.show("ERROR", RECORDER, f"command '{shown}' was not understood and "
                              f"not done ({type(exc).__name__}: {str(exc)[:200]})")
            return
        if cmd.name == "FILTER":
            return   # the skeletal model takes FILTER itself and reports the result
        if cmd.name == "STATE":
            self._state_asked.set()   # answered by the loop, which owns the state
            return
        self.chart.post(cmd.trigger, **cmd.args)

    def spin(self):
        for handler in self.inputs:
            handler.start()
        told = None
        try:
            while not rospy.is_shutdown():
                try:
                    # Guards read the world (frames arriving, replay state): publish changes.
                    self.display.state_changed(self.snapshot())
                    if self._state_asked.is_set():
                        self._state_asked.clear()
                        self.display.republish()
                    # The chart refuses what fails in it; this only catches the loop's own parts.
                    self.chart.drain(timeout=POLL_S)
                    told = None
                except Exception as exc:  # noqa: BLE001 -- the node outlives every failure
                    if str(exc) != told:
                        told = str(exc)
                        rospy.logerr(f"[{RECORDER}] {type(exc).__name__}: {exc}")
                    rospy.sleep(POLL_S)
        finally:
            self.close()

    def snapshot(self):
        """The chart's snapshot plus what the GUI's lights need beyond the states."""
        snap = self.chart.snapshot()
        snap["camera"] = "ok" if self.skeletal.frames_arriving() else "no frames"
        return snap

    def close(self):
        for handler in self.inputs:
            handler.stop()
        self.chart.fire("shutdown")
        for part in (self.logger, self.player, self.robot, self.skeletal):
            try:
                part.shutdown()
            except InterfaceError as exc:
                rospy.logwarn(f"[{RECORDER}] while shutting down: {exc}")
