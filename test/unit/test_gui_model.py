"""The GUI's Qt-free logic: buffers, command strings, state and log parsing, config."""
import json
import math
import os
import threading

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from peppertrace.core import commands, recordings
from peppertrace.core.demonstration import DemonstrationModel
from peppertrace.core.filters import filter_names
from peppertrace.core.memory import (MemoryDisplay, MemoryLibrary, MemoryLogger, MemoryPlayer,
                                     MemoryRobot, MemorySkeletalModel, Recording)
from peppertrace.core.pepper import ARM_JOINTS
from peppertrace.gui import config as gui_config
from peppertrace.gui import model
from peppertrace.gui.buffers import (JointBuffer, LatestSlot, NameMapper, at_limit,
                                     buffer_capacity)
from peppertrace.io.inputs.keyboard import DEFAULT_KEY_BINDINGS
from peppertrace.paths import demonstration_chart


def test_joint_buffer_is_bounded_and_ordered():
    buf = JointBuffer(5, 2)
    for k in range(12):
        buf.append(float(k), [k, -k])
    assert len(buf) == 5
    t, v = buf.snapshot()
    assert t.tolist() == [7, 8, 9, 10, 11]
    assert v[:, 1].tolist() == [-7, -8, -9, -10, -11]
    t, v = buf.snapshot(since=9.5)
    assert t.tolist() == [10, 11]
    assert buf.latest().tolist() == [11, -11]
    assert buf.version == 12
    with pytest.raises(ValueError, match="expected 2 values"):
        buf.append(0.0, [1, 2, 3])


def test_joint_buffer_survives_concurrent_writers():
    buf = JointBuffer(100, 10)

    def write(offset):
        for k in range(2000):
            buf.append(offset + k, np.full(10, k))
    threads = [threading.Thread(target=write, args=(i * 10000,)) for i in range(3)]
    for th in threads:
        th.start()
    for _ in range(200):
        t, v = buf.snapshot()
        assert len(t) == len(v) <= 100
    for th in threads:
        th.join()
    assert len(buf) == 100 and buf.version == 6000


def test_latest_slot_keeps_only_newest():
    slot = LatestSlot()
    assert slot.get() == (0, None)
    slot.put("a")
    slot.put("b")
    assert slot.get() == (2, "b")


def test_name_mapper_orders_by_name_and_leaves_gaps():
    mapper = NameMapper(ARM_JOINTS)
    names = ["HeadYaw"] + list(ARM_JOINTS[::-1])
    pos = [9.0] + list(range(10))[::-1]
    assert mapper.vector(names, pos).tolist() == list(range(10))
    partial = mapper.vector(["RWristYaw", "LShoulderPitch"], [1.0, 2.0])
    assert partial[0] == 2.0 and partial[9] == 1.0 and np.isnan(partial[1:9]).all()
    short = mapper.vector(["LShoulderPitch", "LShoulderRoll"], [0.5])  # bad message
    assert short[0] == 0.5 and np.isnan(short[1])


def test_at_limit_and_capacity():
    lows, highs = np.array([-1.0, 0.0]), np.array([1.0, 2.0])
    assert at_limit([0.99, 1.0], lows, highs, 0.02).tolist() == [True, False]
    assert at_limit([np.nan, 0.01], lows, highs, 0.02).tolist() == [False, True]
    assert buffer_capacity(10, 100) == 1500


def test_command_strings_are_the_grammars():
    assert model.connect_command(" 172.29.111.230 ", "5995") == "CONNECT,172.29.111.230,5995"
    assert model.connect_command("pepper.local", "9559") == "CONNECT,pepper.local,9559"
    assert model.connect_command("sim", "9559") == "CONNECT,sim,9559"
    with pytest.raises(ValueError, match="port 0 is outside"):
        model.connect_command("1.2.3.4", "0")
    for loose in ("+9559", "9_559", "\u0669\u0665\u0665\u0669"):
        with pytest.raises(ValueError, match="not a whole number"):
            model.connect_command("1.2.3.4", loose)
    with pytest.raises(ValueError, match="robot IP"):
        model.connect_command("1.2.3.4,5", "9559")
    assert model.record_command(["camera", "estimated_angles"]) == \
        "RECORD[estimated_angles,camera]"
    with pytest.raises(ValueError, match="tick at least one"):
        model.record_command([])
    assert model.start_record_command("") == "START_RECORD"
    assert model.start_record_command("wave_1") == "START_RECORD,wave_1"
    for bad in ("a,b", "my demo", "../x", "a/b"):
        with pytest.raises(ValueError, match="demo name"):
            model.start_record_command(bad)
    assert model.start_replay_command("/d/x.bag") == "START_REPLAY,/d/x.bag"
    assert model.start_replay_command("wave/demo_2") == "START_REPLAY,wave/demo_2"
    with pytest.raises(ValueError, match="BROWSE"):
        model.start_replay_command("  ")
    assert model.rename_command("a", "b ") == "RENAME_DEMO,a,b"
    assert model.delete_command("a") == "DELETE_DEMO,a"
    with pytest.raises(ValueError, match="demo name"):
        model.delete_command("wave/demo_2")  # DELETE_DEMO takes a whole demo
    assert model.filter_command("one_euro") == "FILTER,one_euro"


def test_every_command_string_parses_back_to_what_was_meant():
    cases = {model.connect_command("10.0.0.2", "9600"): ("CONNECT", {"ip": "10.0.0.2",
                                                                     "port": 9600}),
             model.record_command(["measured_angles"]): ("RECORD",
                                                         {"selection": ["measured_angles"]}),
             model.start_record_command("w"): ("START_RECORD", {"name": "w"}),
             model.start_replay_command("w/demo_1"): ("START_REPLAY", {"what": "w/demo_1"}),
             model.rename_command("a", "b"): ("RENAME_DEMO", {"old": "a", "new": "b"}),
             model.delete_command("a"): ("DELETE_DEMO", {"name": "a"}),
             model.filter_command("mean"): ("FILTER", {"name": "mean"})}
    for text, (name, args) in cases.items():
        cmd = commands.parse(text)
        assert (cmd.name, cmd.args) == (name, args), text


def test_filter_names_are_the_registrys():
    assert model.filter_names() == filter_names()


def test_key_names_map_to_qt_key_sequences():
    from PyQt5.QtGui import QKeySequence

    from peppertrace.io.inputs.keyboard import DEFAULT_KEY_BINDINGS, KEY_NAMES

    assert [model.qt_key_sequence(k) for k in DEFAULT_KEY_BINDINGS] == \
        ["Space", "D", "R", "Escape"]
    assert model.qt_key_sequence("D") == "Shift+D"
    assert model.qt_key_sequence("f8") == "F8"
    for name in sorted(KEY_NAMES) + ["x", "1", "?"]:
        assert not QKeySequence(model.qt_key_sequence(name)).isEmpty(), name
    with pytest.raises(ValueError, match="key name"):
        model.qt_key_sequence("pageup")


def test_state_parsing_and_refusals():
    before = model.StateView()
    assert before.refusal("CONNECT") == model.NO_STATE_REASON
    assert set(before.lights().values()) == {model.UNKNOWN}
    s = model.parse_state(json.dumps({"states": ["Robot_Connected_Idle"],
                                      "allowed": {"CONNECT": "already connected",
                                                  "DISCONNECT": None},
                                      "camera": "ok", "filter": "mean"}))
    assert s.refusal("CONNECT") == "already connected"
    assert s.refusal("DISCONNECT") is None
    assert s.refusal("SOMETHING_NEW") is None  # the recorder refuses it itself if it must
    assert (s.camera, s.filter) == ("ok", "mean")
    for bad in ("[1]", "nope", '{"states": 3}'):
        with pytest.raises(ValueError, match="/peppertrace/state"):
            model.parse_state(bad)


# --------------------------------------------------------------- lights from the real chart
def chart():
    return DemonstrationModel.start(MemoryRobot(), MemoryLogger(), MemoryPlayer(),
                                    MemorySkeletalModel(), MemoryDisplay(),
                                    library=MemoryLibrary(), path=demonstration_chart())


ROBOT_STEPS = {
    "Disconnected": [],
    "Connecting": [("connect", {"ip": "sim", "port": 9559})],   # robot does not answer
    "Connected_Idle": [("connect", {"ip": "sim", "port": 9559})],
    "Connected_Demonstrating_PersonLost": [("connect", {"ip": "sim", "port": 9559}),
                                           ("start_demonstrate", {})],
    "Connected_Demonstrating_Tracking": [("connect", {"ip": "sim", "port": 9559}),
                                         ("start_demonstrate", {}), ("person_found", {})],
    "Connected_Demonstrating_CameraLost": [("connect", {"ip": "sim", "port": 9559}),
                                           ("start_demonstrate", {}), ("camera_lost", {})],
}
#            robot light, skeletal model light, camera light without the "camera" key
EXPECTED = {
    "Disconnected": (model.OFF, model.OFF, model.UNKNOWN),
    "Connecting": (model.BUSY, model.OFF, model.UNKNOWN),
    "Connected_Idle": (model.OK, model.OFF, model.UNKNOWN),
    "Connected_Demonstrating_PersonLost": (model.OK, model.BUSY, model.OK),
    "Connected_Demonstrating_Tracking": (model.OK, model.OK, model.OK),
    "Connected_Demonstrating_CameraLost": (model.OK, model.ERROR, model.ERROR),
}


def real_state(robot, recording=False, replaying=False):
    """The /peppertrace/state JSON the recorder publishes, from the real chart."""
    robot_handler = MemoryRobot(auto_connect=robot != "Connecting")
    player = MemoryPlayer({"plain": Recording("/d/unit_test/demo_1_x.bag", False)})
    sc = DemonstrationModel.start(robot_handler, MemoryLogger(), player,
                                  MemorySkeletalModel(), MemoryDisplay(),
                                  library=MemoryLibrary(), path=demonstration_chart())
    steps = list(ROBOT_STEPS[robot])
    if replaying:
        steps.append(("start_replay", {"what": "plain"}))
    if recording:
        steps.append(("start_record", {"name": "wave"}))
    for trigger, kwargs in steps:
        sc.fire(trigger, **kwargs)
        sc.drain()
    snapshot = sc.snapshot()
    assert f"Robot_{robot}" in snapshot["states"]
    return json.dumps(snapshot)


@pytest.mark.parametrize("robot", list(ROBOT_STEPS))
def test_status_lights_from_the_real_charts_states(robot):
    lights = model.parse_state(real_state(robot)).lights()
    assert (lights["robot"], lights["skeletal_model"], lights["camera"]) == EXPECTED[robot]
    assert (lights["recording"], lights["replay"]) == (model.OFF, model.OFF)


def test_recording_and_replay_lights_from_the_real_chart():
    lights = model.parse_state(real_state("Connected_Demonstrating_Tracking",
                                          recording=True)).lights()
    assert lights["recording"] == model.OK and lights["replay"] == model.OFF
    lights = model.parse_state(real_state("Connected_Idle", replaying=True)).lights()
    assert lights["replay"] == model.OK and lights["recording"] == model.OFF


@pytest.mark.parametrize("robot, camera, colour", [
    ("Connected_Idle", "ok", model.OK),
    ("Connected_Idle", "no frames", model.BUSY),
    ("Disconnected", "no frames", model.BUSY),
    ("Connected_Demonstrating_Tracking", "ok", model.OK),
    # The chart's CameraLost wins over a key that has not caught up yet.
    ("Connected_Demonstrating_CameraLost", "ok", model.ERROR),
    ("Connected_Idle", "something new", model.UNKNOWN),
])
def test_camera_light_uses_the_recorders_camera_key(robot, camera, colour):
    data = json.loads(real_state(robot))
    data["camera"] = camera
    assert model.parse_state(json.dumps(data)).lights()["camera"] == colour


def test_every_state_of_the_chart_lights_its_region():
    """A state the chart gains or renames fails here until STATUS_LIGHTS knows it."""
    sc = chart()
    root = sc.chart.initial + "_"
    names = [n[len(root):] for n in sc.chart.state_names if n.startswith(root)]
    leaves = [n for n in names if not any(o.startswith(n + "_") for o in names)]
    region_light = {"Robot": "robot", "Logger": "recording", "Player": "replay"}
    assert {leaf.split("_")[0] for leaf in leaves} == set(region_light)
    for leaf in leaves:
        light = region_light[leaf.split("_")[0]]
        rules = [(p, c) for p, c in model.STATUS_LIGHTS[light] if p != "*"]
        assert model._rule_colour(rules, [leaf]) != model.UNKNOWN, leaf
        if leaf.startswith(model.DEMONSTRATING):
            rules = [(p, c) for p, c in model.STATUS_LIGHTS["skeletal_model"] if p != "*"]
            assert model._rule_colour(rules, [leaf]) != model.UNKNOWN, leaf
    for light, meanings in model.LIGHT_MEANING.items():
        for pattern, colour in model.STATUS_LIGHTS[light]:
            assert colour in meanings, (light, colour)


def test_light_tooltips_say_what_the_colour_means():
    assert model.light_tooltip("skeletal_model", model.BUSY) == \
        "Skeletal model: demonstrating, no person in view"
    assert "no state" in model.light_tooltip("robot", model.UNKNOWN)


def test_skeletal_status_names_the_filter():
    assert model.skeletal_filter(json.dumps({"filter": "one_euro", "enabled": True})) == \
        "one_euro"
    assert model.skeletal_filter("{}") is None
    assert model.skeletal_filter('{"filter": "mean", "frame_rate": NaN, "fps": 1e400}') == "mean"
    for text in ("[]", "nope", '{"filter": 3}', '{"filter": ["x"]}', "[" * 100000):
        with pytest.raises(ValueError, match="/skeletal_model/status"):
            model.skeletal_filter(text)


def test_log_levels():
    assert model.log_level("[WARN] [Skeletal Model] person lost") == "WARN"
    assert model.log_level("[ ERROR ] x") == "ERROR"
    assert model.log_level("no level") == "INFO"


def test_demos_in_the_libraries_format(tmp_path):
    """/peppertrace/demos as core.recordings makes it (the recorder's RosRecordingsLibrary with
    rosbag's index replaced by `info_of`)."""
    for name in ("demo_1_joint_states.bag", "demo_1_peppertrace_joint_angles.bag",
                 "demo_1_pepper_dcm_LeftArm_controller_command.bag",
                 "demo_1_pepper_dcm_RightArm_controller_command.bag",
                 "demo_2_camera_color_image_raw.bag", "demo_3_joint_states.bag.active"):
        (tmp_path / "wave").mkdir(exist_ok=True)
        (tmp_path / "wave" / name).write_bytes(b"")
    spans = {"demo_1": (100.0, 112.5), "demo_2": (200.0, 275.0)}

    def info_of(path):
        start, end = spans[path.name[:6]]
        return {"start": start, "end": end, "topics": [], "messages": 3}
    listing = [d.to_dict() for d in recordings.list_demos(tmp_path, info_of=info_of)]
    rows = model.parse_demos(json.dumps(listing, default=str))
    assert [(r.demo, r.index, r.ref, r.active) for r in rows] == [
        ("wave", 1, "wave/demo_1", False), ("wave", 2, "wave/demo_2", False),
        ("wave", 3, "wave/demo_3", True)]
    assert [model.format_duration(r.duration_s) for r in rows] == ["12.5 s", "1 min 15.0 s",
                                                                    "?"]
    assert model.summarise_whats(rows[0].whats) == ["estimated_angles", "measured_angles"]
    assert model.summarise_whats(rows[1].whats) == ["camera_color_image_raw"]
    assert rows[0].date == listing[0]["recordings"][0]["date"]
    assert len(rows[0].paths) == 4
    for bad, match in (("nope", "not JSON"), ("{}", "list"), ('[{"date": "x"}]', "name"),
                       ('[{"name": "old", "bags": []}]', "recordings"),
                       ('[{"name": "w", "recordings": [{"demo": "w"}]}]', "index")):
        with pytest.raises(ValueError, match=match):
            model.parse_demos(bad)


def test_config_defaults_and_errors(tmp_path):
    cfg = gui_config.load_gui_config(None)
    assert cfg["redraw_hz"] == 30.0 and cfg["plot_window_s"] == 10.0
    assert cfg["data_dir"] == os.path.expanduser("~/peppertrace_demos")
    assert cfg["robot_ip"] == "sim"
    assert cfg["key_bindings"] == dict(DEFAULT_KEY_BINDINGS)  # the recorder's keyboard
    path = tmp_path / "gui.yaml"
    path.write_text("redraw_hz: 20\nbutton_shortcuts: {connect: F1}\n")
    cfg = gui_config.load_gui_config(path)
    assert cfg["redraw_hz"] == 20.0
    assert cfg["button_shortcuts"]["connect"] == "F1"
    assert cfg["button_shortcuts"]["disconnect"] == "Ctrl+Shift+K"  # merged, not replaced
    for text, match in (("redraw_hz: fast\n", "key 'redraw_hz' must be a number"),
                        ("redraw_hx: 20\n", "did you mean 'redraw_hz'"),
                        ("redraw_hz: 0\n", "greater than 0"),
                        ("key_bindings: {pageup: STOP_ALL}\n", "not a key name"),
                        ("key_bindings: {x: stop}\n", "is not a command"),
                        ("button_shortcuts: {conect: F1}\n", "unknown button"),
                        ("record_kinds: [video]\n", "not the recorder's data kinds"),
                        ("record_kinds: [camera]\n", "record_default names"),
                        ("window_size: [10]\n", "width, height"),
                        ("state_topic: state\n", "absolute ROS name")):
        path.write_text(text)
        with pytest.raises(gui_config.ConfigError, match=match):
            gui_config.load_gui_config(path)
    with pytest.raises(gui_config.ConfigError, match="not found"):
        gui_config.load_gui_config(tmp_path / "missing.yaml")


def test_launch_overrides():
    cfg = gui_config.load_gui_config(None)
    out = gui_config.apply_overrides(cfg, robot_ip=" 10.0.0.7 ", robot_port="9600",
                                     data_dir="~/elsewhere")
    assert (out["robot_ip"], out["robot_port"]) == ("10.0.0.7", 9600)
    assert out["data_dir"] == os.path.expanduser("~/elsewhere")
    assert gui_config.apply_overrides(cfg, robot_ip="", robot_port="", data_dir="") == cfg
    assert gui_config.apply_overrides(cfg, robot_port=5995)["robot_port"] == 5995
    with pytest.raises(gui_config.ConfigError, match="robot_port:=95x9 is not a port"):
        gui_config.apply_overrides(cfg, robot_port="95x9")
    for loose in ("+9559", "9_559", "\u0669\u0665\u0665\u0669"):
        with pytest.raises(gui_config.ConfigError, match="is not a port"):
            gui_config.apply_overrides(cfg, robot_port=loose)
    assert cfg["robot_ip"] == "sim"  # the original is left alone


def test_committed_config_matches_schema():
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "config" / "demonstration_gui.yaml"
    cfg = gui_config.load_gui_config(path)
    defaults = gui_config.check({})
    assert cfg == defaults  # the file documents the defaults, it does not drift from them


# --------------------------------------------------------------- messages from anyone
_json = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=10),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(
        st.sampled_from(["states", "allowed", "filter", "camera", "name", "recordings",
                         "index", "duration", "whats", "paths", "date", "active", "demo",
                         "ref", "x"]), inner, max_size=6),
    max_leaves=30)


@settings(max_examples=300, deadline=None)
@given(_json)
def test_parsers_raise_only_value_error_on_any_json(value):
    text = json.dumps(value)      # NaN and Infinity included, as json.dumps writes them
    for parse in (model.parse_state, model.parse_demos, model.skeletal_filter):
        try:
            out = parse(text)
        except ValueError:
            continue
        if parse is model.parse_demos:
            for r in out:
                assert isinstance(r.index, int) and isinstance(r.active, bool)
                assert r.duration_s is None or math.isfinite(r.duration_s)
                model.format_duration(r.duration_s)
        elif parse is model.parse_state:
            assert all(isinstance(s, str) for s in out.states)
            out.lights()


@pytest.mark.parametrize("text", ["[" * 100_000, '{"a":' * 3000 + "1" + "}" * 3000, "1e400",
                                  '{"states": [1e400]}', "NaN", "1" * 5000,
                                  '[{"name": "w", "recordings": [{"index": 1e400}]}]',
                                  '[{"name": "w", "recordings": [{"index": 1, '
                                  '"duration": 1e308}]}]', "[" * 25 + "]" * 25])
def test_crafted_messages_are_value_errors(text):
    for parse in (model.parse_state, model.parse_demos):
        with pytest.raises(ValueError):
            parse(text)
