"""DemonstrationModel: the behaviour behind statecharts/demonstration.yaml.

The chart decides *when* (which trigger is allowed in which state); this model decides
*what* happens on entry, exit and in guards, by calling the interfaces of
`peppertrace.core.interfaces`. It never blocks and never raises out of a callback: a failed
action is shown to the user and turned into the chart's failure event, queued on the machine
so it is taken right after the current transition.
"""
from pathlib import Path

from .interfaces import InterfaceError
from .statechart.engine import Statechart, describe_command
from .statechart.loader import load_chart

ROBOT, LOGGER, PLAYER, SKELETAL, RECORDER = (
    "Robot", "Data Logger", "Player", "Skeletal Model", "Demo Recorder")


class DemonstrationModel:
    """Holds the demonstration behaviour; transitions binds the chart's triggers to it."""

    def __init__(self, robot, logger, player, skeletal, display, library=None):
        self.robot = robot
        self.logger = logger
        self.player = player
        self.skeletal = skeletal
        self.display = display
        self.library = library
        self.chart = None          # the Statechart running this model, set by `start`
        self.refusal = None        # why the last guard said no, for the refusal message
        self.recording_name = None
        self.recordings = []       # bag lists of this session, newest last
        self.replaying = None      # the Recording being replayed
        self._pending_replay = None  # resolved by the replay guard, started on entry
        self.disconnect_reason = None

    # --- wiring ---------------------------------------------------------------------------
    @classmethod
    def start(cls, *components, path, **named):
        """Load the chart at `path`, build the machine and set up every component; returns
        the Statechart. The caller says where the chart is (peppertrace.paths.demonstration_chart
        in a checkout or an install), so the core never looks for files itself."""
        model = cls(*components, **named)
        chart = load_chart(path, cls)
        model.chart = Statechart(chart, model, refuse=model._show_refusal)
        for part in model._components():
            part.setup(model.chart.post)
        model.display.state_changed(model.chart.snapshot())
        return model.chart

    def _components(self):
        return [c for c in (self.robot, self.logger, self.player, self.skeletal, self.display,
                            self.library) if c is not None and hasattr(c, "setup")]

    def _show_refusal(self, text):
        self.display.show("WARN", RECORDER, text)

    def info(self, component, text):
        self.display.show("INFO", component, text)

    def warn(self, component, text):
        self.display.show("WARN", component, text)

    def error(self, component, text):
        self.display.show("ERROR", component, text)

    def _fail(self, component, exc, event, **kwargs):
        self.error(component, str(exc))
        self.trigger(event, **kwargs)   # queued: runs after the current transition

    def in_state(self, short_name):
        return self.chart.is_in(short_name)

    # --- session --------------------------------------------------------------------------
    def enter_session(self, **_):
        self.info(RECORDER, "System ready: CONNECT to a robot, or RECORD and START_RECORD any topic")

    def exit_session(self, **_):
        self.info(RECORDER, "Session ended")

    # --- Logger region --------------------------------------------------------------------

    def select_topics(self, selection=(), probe=False, **_):
        if probe:
            return
        try:
            topics = self.logger.set_topics(list(selection))
        except InterfaceError as exc:
            self.error(LOGGER, f"RECORD refused: {exc}")
            return
        self.info(LOGGER, f"Set data to record: {', '.join(topics)}")
        if self.in_state("Logger_Recording"):
            self.info(LOGGER, "The new selection applies to the next recording")

    def begin_recording(self, name=None, **_):
        if self.logger.records_arm_commands() and not self.in_state("Robot_Connected_Demonstrating"):
            self.warn(LOGGER, "Recording the estimated angles while not demonstrating: nothing "
                              "publishes them until START_DEMONSTRATE")
        try:
            bags = self.logger.start_recording(name)
        except InterfaceError as exc:
            self._fail(LOGGER, exc, "recording_failed")
            return
        self.recording_name = name
        self.info(LOGGER, "Recording into " + ", ".join(str(b) for b in bags))

    def end_recording(self, **_):
        try:
            bags = self.logger.stop_recording()
        except InterfaceError as exc:
            self.error(LOGGER, str(exc))
            return
        if bags:
            self.recordings.append(self.logger.last_recording() or bags[0])
            self.info(LOGGER, "Recording stopped; written: " + ", ".join(str(b) for b in bags))

    def robot_is_up(self, **_):
        return self.in_state("Robot_Connected") or self.in_state("Robot_Connecting")

    def show_demos(self, probe=False, **_):
        if probe or self.library is None:
            return
        listing = self.library.list()
        self.info(LOGGER, f"{len(listing)} demo(s) in the library: "
                          f"{', '.join(d['name'] for d in listing) or 'none yet'}")
        self.display.demos(listing)

    def remove_demo(self, name=None, probe=False, **_):
        if probe or self.library is None:
            return
        try:
            removed = self.library.delete(name)
        except (InterfaceError, ValueError) as exc:
            self.error(LOGGER, f"{describe_command('DELETE_DEMO', {'name': name})} refused: {exc}")
            return
        self.info(LOGGER, f"Deleted demo '{name}': {len(removed)} files moved into the "
                          "library's trash (data_dir/.trash/), where they can be taken back")
        self.display.demos(self.library.list())

    def rename_demo_files(self, old=None, new=None, probe=False, **_):
        if probe or self.library is None:
            return
        try:
            self.library.rename(old, new)
        except (InterfaceError, ValueError) as exc:
            self.error(LOGGER, f"{describe_command('RENAME_DEMO', {'old': old, 'new': new})} "
                               f"refused: {exc}")
            return
        self.info(LOGGER, f"Renamed demo '{old}' to '{new}'")
        self.display.demos(self.library.list())

    # --- Player region --------------------------------------------------------------------

    def _check_replay(self, recording):
        if recording.commands_arms:
            if not self.in_state("Robot_Connected"):
                self.refusal = (f"{Path(str(recording.path)).name} commands the arms: "
                                "connect to the robot first")
                return False
            if self.in_state("Robot_Connected_Demonstrating"):
                self.refusal = ("the arms follow the demonstrator now: STOP_DEMONSTRATE first, "
                                "two sources must never command the arms")
                return False
        self._pending_replay = recording
        return True

    def replay_allowed(self, what=None, probe=False, **_):
        if probe:
            return True
        try:
            recording = self.player.resolve(what)
        except InterfaceError as exc:
            self.refusal = str(exc)
            return False
        return self._check_replay(recording)

    def last_replay_allowed(self, probe=False, **_):
        if not self.recordings:
            self.refusal = "nothing was recorded in this session: START_REPLAY,<file or demo> instead"
            return False
        if probe:
            return True
        return self.replay_allowed(what=self.recordings[-1])

    def replaying_arms(self, **_):
        return bool(self.replaying is not None and self.replaying.commands_arms)

    def begin_replay(self, **_):
        recording, self._pending_replay = self._pending_replay, None
        try:
            self.player.start(recording)
        except InterfaceError as exc:
            self._fail(PLAYER, exc, "replay_failed")
            return
        self.replaying = recording
        self.info(PLAYER, f"Started replaying recording: {recording.path}")

    def end_replay(self, **_):
        if self.replaying is None:
            return
        try:
            self.player.stop()
        except InterfaceError as exc:
            self.error(PLAYER, str(exc))
        self.info(PLAYER, f"Replay of {self.replaying.path} ended")
        self.replaying = None

    # --- Robot region ---------------------------------------------------------------------

    def enter_disconnected(self, reason=None, **_):
        if reason:
            self.error(ROBOT, f"Disconnected: {reason}")
        elif self.chart is not None:
            self.info(ROBOT, "Disconnected")

    def start_connecting(self, ip=None, port=None, **_):
        self.info(ROBOT, f"Connecting to the robot at {ip}:{port} ...")
        try:
            self.robot.connect(ip, port)
        except InterfaceError as exc:
            self.trigger("connection_failed", reason=str(exc))

    def enter_connected(self, **_):
        self.info(ROBOT, "Connected: START_DEMONSTRATE to imitate, START_REPLAY to replay")

    def disconnect_robot(self, **_):
        try:
            self.robot.disconnect()
        except InterfaceError as exc:
            self.error(ROBOT, str(exc))

    def demonstration_allowed(self, **_):
        if self.replaying_arms():
            self.refusal = (f"the arms replay {self.replaying.path}: STOP_REPLAY first, two "
                            "sources must never command the arms")
            return False
        if not self.skeletal.frames_arriving():
            self.refusal = ("no camera frames arrive: start the camera or a video source "
                            "(roslaunch peppertrace skeletal_model.launch)")
            return False
        return True

    def enable_skeletal_model(self, **_):
        try:
            self.robot.start_demonstrating()
            self.skeletal.enable(True)
        except InterfaceError as exc:
            self._fail(SKELETAL, exc, "demonstration_failed")
            return
        self.info(SKELETAL, "Demonstrating: Pepper imitates the person in view")

    def disable_skeletal_model(self, **_):
        try:
            self.skeletal.enable(False)
            self.robot.stop_demonstrating()
        except InterfaceError as exc:
            self.error(SKELETAL, str(exc))
            return
        self.info(SKELETAL, "Stopped demonstrating; the arms hold their last pose")

    def enter_person_lost(self, **_):
        self.warn(SKELETAL, "No person in view: the arms hold their last pose")

    def enter_tracking(self, **_):
        self.info(SKELETAL, "Person found: tracking")

    def enter_camera_lost(self, **_):
        self.error(SKELETAL, "Camera frames stopped: the arms hold their pose until frames return")

    def exit_camera_lost(self, **_):
        self.info(SKELETAL, "Camera frames are back")
