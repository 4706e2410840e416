"""The demonstration statechart's behaviour, with in-memory components.

Every (configuration, user trigger) pair is fired and compared with the expectations written
below from the spec (figures 4, 5, 15) and issue 2, independently of the YAML; a hypothesis
test fires random sequences and checks the safety invariants after every step.
"""
import itertools

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from peppertrace.core.demonstration import DemonstrationModel
from peppertrace.core.memory import (MemoryDisplay, MemoryLibrary, MemoryLogger, MemoryPlayer,
                                     MemoryRobot, MemorySkeletalModel, Recording)
from peppertrace.paths import demonstration_chart

ARM_BAG = "/data/demo/demo_1_pepper_dcm_LeftArm_controller_command.bag"
PLAIN_BAG = "/data/unit_test/demo_1_demonstration_recorder_unit_test.bag"


class Rig:
    def __init__(self, frames=True):
        self.robot = MemoryRobot()
        self.logger = MemoryLogger()
        self.player = MemoryPlayer({"arms": Recording(ARM_BAG, True),
                                    "plain": Recording(PLAIN_BAG, False)})
        self.skeletal = MemorySkeletalModel(frames=frames)
        self.display = MemoryDisplay()
        self.library = MemoryLibrary({"wave": ["/data/wave/demo_1_x.bag"]})
        self.sc = DemonstrationModel.start(self.robot, self.logger, self.player, self.skeletal,
                                           self.display, library=self.library,
                                           path=demonstration_chart())
        self.model = self.sc.model

    def fire(self, trigger, **kw):
        before = len(self.display.messages)
        moved = self.sc.fire(trigger, **kw)
        self.sc.drain()
        return moved, self.display.messages[before:]

    def states(self):
        return set(self.sc.snapshot()["states"])


ARGS = {"connect": {"ip": "10.0.0.2", "port": 9559}, "start_replay": {"what": "arms"},
        "record": {"selection": ["measured_angles"]}, "start_record": {"name": "wave"},
        "delete_demo": {"name": "wave"}, "rename_demo": {"old": "wave", "new": "hello"}}

# How to reach each configuration from the start.
ROBOT = {
    "Disconnected": [],
    "Connecting": "connecting",
    "Connected_Idle": [("connect",)],
    "Connected_Demonstrating_PersonLost": [("connect",), ("start_demonstrate",)],
    "Connected_Demonstrating_Tracking": [("connect",), ("start_demonstrate",), ("person_found",)],
    "Connected_Demonstrating_CameraLost": [("connect",), ("start_demonstrate",), ("camera_lost",)],
}
LOGGER = {"NotRecording": [], "Recording": [("start_record",)]}
PLAYER = {"Stopped": [], "Replaying": [("start_replay", {"what": "plain"})]}


def reach(robot, logger, player):
    rig = Rig()
    if ROBOT[robot] == "connecting":
        rig.robot.auto_connect = False
        steps = [("connect",)]
    else:
        steps = ROBOT[robot]
    for step in list(steps) + LOGGER[logger] + PLAYER[player]:
        trigger = step[0]
        kwargs = step[1] if len(step) > 1 else ARGS.get(trigger, {})
        rig.fire(trigger, **kwargs)
    assert rig.states() == {f"Robot_{robot}", f"Logger_{logger}", f"Player_{player}"}
    return rig


def expected(trigger, robot, logger, player):
    """The spec's answer: the set of states after `trigger`, or None when it is refused."""
    connected = robot.startswith("Connected")
    demonstrating = "Demonstrating" in robot
    r, l, p = robot, logger, player
    if trigger == "connect":
        if robot != "Disconnected":
            return None
        r = "Connected_Idle"
    elif trigger == "disconnect":
        if robot == "Disconnected":
            return None
        r, l = "Disconnected", "NotRecording"
    elif trigger == "start_demonstrate" and demonstrating:
        return None
    elif trigger in ("start_demonstrate", "toggle_demonstrate") and not demonstrating:
        if robot != "Connected_Idle":
            return None
        r = "Connected_Demonstrating_PersonLost"
    elif trigger in ("stop_demonstrate", "toggle_demonstrate"):
        if not demonstrating:
            return None
        r = "Connected_Idle"
    elif trigger == "record":
        pass
    elif trigger == "start_record":
        if logger == "Recording":
            return None
        l = "Recording"
    elif trigger == "toggle_record":
        l = "NotRecording" if logger == "Recording" else "Recording"
    elif trigger == "stop_record":
        if logger != "Recording":
            return None
        l = "NotRecording"
    elif trigger == "start_replay":   # an arm recording
        if player == "Replaying" or not connected or demonstrating:
            return None
        p = "Replaying"
    elif trigger == "replay_last":
        return None                   # nothing recorded and stopped yet in these set-ups
    elif trigger == "stop_replay":
        if player != "Replaying":
            return None
        p = "Stopped"
    elif trigger == "stop_all":
        if not (demonstrating or logger == "Recording" or player == "Replaying"):
            return None
        r = "Connected_Idle" if demonstrating else robot
        l, p = "NotRecording", "Stopped"
    elif trigger == "list_demos":
        pass
    elif trigger in ("delete_demo", "rename_demo"):
        if logger == "Recording":
            return None
    return {f"Robot_{r}", f"Logger_{l}", f"Player_{p}"}


USER_TRIGGERS = ["connect", "disconnect", "start_demonstrate", "stop_demonstrate",
                 "toggle_demonstrate", "record", "start_record", "stop_record", "toggle_record",
                 "start_replay", "replay_last", "stop_replay", "stop_all", "list_demos",
                 "delete_demo", "rename_demo"]
CONFIGS = list(itertools.product(ROBOT, LOGGER, PLAYER))


def test_every_user_trigger_of_the_chart_is_covered():
    rig = Rig()
    assert sorted(rig.sc.chart.user_triggers()) == sorted(USER_TRIGGERS)


@pytest.mark.parametrize("robot,logger,player", CONFIGS)
@pytest.mark.parametrize("trigger", USER_TRIGGERS)
def test_state_trigger_pair(robot, logger, player, trigger):
    rig = reach(robot, logger, player)
    before = rig.states()
    if robot == "Connecting" and trigger in ("connect",):
        rig.robot.auto_connect = False
    moved, messages = rig.fire(trigger, **ARGS.get(trigger, {}))
    want = expected(trigger, robot, logger, player)
    if want is None:
        assert not moved
        assert rig.states() == before
        refusals = [m for m in messages if m[0] == "WARN" and m[2].startswith("cannot ")]
        assert len(refusals) == 1, messages
        assert ":" in refusals[0][2]      # says what to do
    else:
        assert moved, messages
        if robot == "Connecting" and trigger == "connect":
            pytest.fail("connect while connecting must be refused")
        # A connect from Disconnected lands in Connected_Idle once the robot answers.
        assert rig.states() == want


def test_refusal_names_state_and_first_step():
    rig = Rig()
    moved, messages = rig.fire("start_demonstrate")
    assert not moved
    assert messages == [("WARN", "Demo Recorder",
                         "cannot start demonstrating while Disconnected: connect to the robot "
                         "first (CONNECT,<ip>,<port>)")]


def test_demonstrating_needs_frames():
    rig = Rig(frames=False)
    rig.fire("connect", **ARGS["connect"])
    moved, messages = rig.fire("start_demonstrate")
    assert not moved and "Robot_Connected_Idle" in rig.states()
    assert "no camera frames arrive: start the camera" in messages[-1][2]
    assert rig.sc.snapshot()["allowed"]["START_DEMONSTRATE"].startswith("cannot start demonstrating")


def test_demonstrating_starts_and_stops_the_skeletal_model():
    rig = Rig()
    rig.fire("connect", **ARGS["connect"])
    rig.fire("start_demonstrate")
    assert rig.skeletal.enabled
    rig.fire("disconnect")
    assert not rig.skeletal.enabled and rig.states() >= {"Robot_Disconnected"}


def test_failed_connection_returns_with_the_reason():
    rig = Rig()
    moved, messages = rig.fire("connect", ip="", port=9559)
    assert "Robot_Disconnected" in rig.states()
    assert any(m[0] == "ERROR" and "no robot address" in m[2] for m in messages)


def test_lost_robot_closes_the_recording_and_stops_arm_replay():
    rig = Rig()
    rig.fire("connect", **ARGS["connect"])
    rig.fire("start_record")
    rig.fire("start_replay", what="arms")
    rig.robot.lose("bring-up exited with code 1")
    rig.sc.drain()
    assert rig.states() == {"Robot_Disconnected", "Logger_NotRecording", "Player_Stopped"}
    assert rig.logger.recordings and rig.logger.active is None
    assert any("bring-up exited with code 1" in m[2] for m in rig.display.messages)


def test_plain_replay_survives_a_disconnect_and_finishes_by_itself():
    rig = Rig()
    rig.fire("connect", **ARGS["connect"])
    rig.fire("start_replay", what="plain")
    rig.fire("disconnect")
    assert "Player_Replaying" in rig.states()
    rig.player.finish()
    rig.sc.drain()
    assert "Player_Stopped" in rig.states()


def test_record_with_no_robot_and_several_recordings_in_a_row():
    rig = Rig()
    rig.fire("record", selection=["/demonstration_recorder/unit_test"])
    for _ in range(3):
        rig.fire("start_record")
        rig.fire("stop_record")
    assert len(rig.logger.recordings) == 3 and rig.logger.overlaps == 0
    assert rig.logger.recordings[0] == ["/data/demo/demo_1_demonstration_recorder_unit_test.bag"]


def test_recording_estimated_angles_when_not_demonstrating_warns():
    rig = Rig()
    moved, messages = rig.fire("start_record")
    assert moved
    assert any(m[0] == "WARN" and "nothing publishes them" in m[2] for m in messages)


def test_recording_failure_returns_to_not_recording():
    rig = Rig()
    rig.logger.fail_next = "rosbag record exited: check data_dir is writable"
    rig.fire("start_record")
    assert "Logger_NotRecording" in rig.states()
    assert any(m[0] == "ERROR" and "data_dir" in m[2] for m in rig.display.messages)


def test_replay_last_replays_the_newest_recording():
    rig = Rig()
    rig.fire("record", selection=["/demonstration_recorder/unit_test"])
    rig.fire("start_record")
    rig.fire("stop_record")
    assert rig.sc.snapshot()["allowed"]["REPLAY_LAST"] is None
    moved, _ = rig.fire("replay_last")
    assert moved and rig.player.playing.path.endswith("demo_1_demonstration_recorder_unit_test.bag")


def test_unknown_recording_is_refused_with_the_fix():
    rig = Rig()
    moved, messages = rig.fire("start_replay", what="nothing_here")
    assert not moved
    assert "give a .bag path or a demo name" in messages[-1][2]


def test_system_events_out_of_place_are_ignored_quietly():
    rig = Rig()
    for event in ("person_found", "camera_ok", "replay_finished", "connected", "robot_lost"):
        moved, messages = rig.fire(event)
        assert not moved and messages == []


def test_demo_library_commands():
    rig = Rig()
    rig.fire("rename_demo", old="wave", new="hello")
    assert [d["name"] for d in rig.display.listings[-1]] == ["hello"]
    moved, messages = rig.fire("delete_demo", name="nope")
    assert any("no demo 'nope'" in m[2] for m in messages)
    rig.fire("delete_demo", name="hello")
    assert rig.display.listings[-1] == []


def test_snapshot_lists_states_and_reasons():
    rig = Rig()
    snap = rig.sc.snapshot()
    assert set(snap["states"]) == {"Robot_Disconnected", "Logger_NotRecording", "Player_Stopped"}
    assert snap["allowed"]["CONNECT"] is None
    assert snap["allowed"]["STOP_RECORD"] == "cannot stop recording while NotRecording: not recording"


# --- random sequences -------------------------------------------------------------------
EVENTS = USER_TRIGGERS + ["connected", "connection_failed", "robot_lost", "person_found",
                          "person_lost", "camera_lost", "camera_ok", "replay_finished",
                          "demonstration_failed", "recording_failed", "replay_failed", "shutdown"]
step = st.tuples(st.sampled_from(EVENTS), st.sampled_from(["arms", "plain", "missing"]),
                 st.booleans())


def check_invariants(rig):
    states = rig.states()
    connected = any(s.startswith("Robot_Connected") for s in states)
    demonstrating = any(s.startswith("Robot_Connected_Demonstrating") for s in states)
    arms = rig.model.replaying_arms()
    if demonstrating:
        assert connected
    if "Player_Replaying" in states and arms:
        assert connected and not demonstrating
    assert not (demonstrating and arms)
    assert rig.logger.overlaps == 0
    assert rig.skeletal.enabled == demonstrating
    assert (rig.logger.active is not None) == ("Logger_Recording" in states)
    # Within one parent, a state's exit always comes before its sibling's entry.
    inside = {}
    for kind, name in rig.sc.trace:
        parent = name.rsplit("_", 1)[0]
        if kind == "enter":
            assert inside.get(parent) in (None, name), (parent, inside.get(parent), name)
            inside[parent] = name
        elif inside.get(parent) == name:
            inside[parent] = None


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(step, min_size=1, max_size=40))
def test_random_sequences_keep_the_invariants(steps):
    rig = Rig()
    rig.robot.auto_connect = False
    for trigger, what, flag in steps:
        kwargs = dict(ARGS.get(trigger, {}))
        if trigger == "start_replay":
            kwargs["what"] = what
        if trigger == "connect":
            rig.robot.auto_connect = flag
        if trigger == "connection_failed":
            kwargs["reason"] = "robot did not answer"
        rig.skeletal.frames = flag or trigger != "start_demonstrate"
        rig.sc.fire(trigger, **kwargs)
        rig.sc.drain()
        check_invariants(rig)
