"""The GUI's Qt-free logic: buffers, command strings, state and log parsing, config."""
import json
import threading

import numpy as np
import pytest

from peppertrace.core.pepper import ARM_JOINTS
from peppertrace.gui import config as gui_config
from peppertrace.gui import model
from peppertrace.gui.buffers import (JointBuffer, LatestSlot, NameMapper, at_limit,
                                     buffer_capacity)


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


def test_command_strings():
    assert model.connect_command(" 172.29.111.230 ", "5995") == "CONNECT,172.29.111.230,5995"
    assert model.connect_command("pepper.local", "9559") == "CONNECT,pepper.local,9559"
    with pytest.raises(ValueError, match="port '0'"):
        model.connect_command("1.2.3.4", "0")
    with pytest.raises(ValueError, match="robot IP"):
        model.connect_command("1.2.3.4,5", "9559")
    assert model.record_command(["camera", "estimated_angles"]) == \
        "RECORD[estimated_angles,camera]"
    assert model.record_command([]) == "RECORD[]"
    assert model.start_record_command("") == "START_RECORD"
    assert model.start_record_command("wave_1") == "START_RECORD,wave_1"
    with pytest.raises(ValueError, match="commas"):
        model.start_record_command("a,b")
    assert model.start_replay_command("/d/x.bag") == "START_REPLAY,/d/x.bag"
    with pytest.raises(ValueError, match="BROWSE"):
        model.start_replay_command("  ")
    assert model.rename_command("a", "b ") == "RENAME_DEMO,a,b"
    assert model.delete_command("a") == "DELETE_DEMO,a"


def test_filter_names_come_from_one_place():
    names = model.filter_names()
    assert "none" in names and len(names) == len(set(names))


def test_state_parsing_and_refusals():
    before = model.StateView()
    assert before.refusal("CONNECT") == model.NO_STATE_REASON
    s = model.parse_state(json.dumps({"states": ["Robot_Connected_Idle"],
                                      "allowed": {"CONNECT": "already connected",
                                                  "DISCONNECT": None}}))
    assert s.refusal("CONNECT") == "already connected"
    assert s.refusal("DISCONNECT") is None
    assert s.refusal("SOMETHING_NEW") is None  # the recorder refuses it itself if it must
    for bad in ("[1]", "nope", '{"states": 3}'):
        with pytest.raises(ValueError, match="/peppertrace/state"):
            model.parse_state(bad)


@pytest.mark.parametrize("states, light, colour", [
    (["Robot_Connected_Idle"], "robot", model.OK),
    (["Robot_Disconnected"], "robot", model.OFF),
    (["Robot_Connecting"], "robot", model.BUSY),
    (["Robot_Lost"], "robot", model.ERROR),
    (["Logger_NotRecording"], "recording", model.OFF),
    (["Logger_Recording"], "recording", model.OK),
    (["Player_Stopped"], "replay", model.OFF),
    (["Player_Replaying"], "replay", model.OK),
    (["Camera_Lost"], "camera", model.ERROR),
    (["NotDemonstrating"], "skeletal_model", model.OFF),
    (["Demonstrating_PersonLost"], "skeletal_model", model.BUSY),
    (["Demonstrating_PersonFound"], "skeletal_model", model.OK),
    ([], "robot", model.UNKNOWN),
])
def test_status_lights_table(states, light, colour):
    assert model.light_colours(states)[light] == colour


def test_log_levels_and_demos():
    assert model.log_level("[WARN] [Skeletal Model] person lost") == "WARN"
    assert model.log_level("[ ERROR ] x") == "ERROR"
    assert model.log_level("no level") == "INFO"
    demos = model.parse_demos(json.dumps([{"name": "d1", "duration_s": 3.25,
                                           "kinds": ["camera"], "bags": ["/a.bag"]}]))
    assert demos[0].name == "d1" and demos[0].kinds == ("camera",)
    assert model.format_duration(3.4) == "3.4 s"
    assert model.format_duration(75) == "1 min 15.0 s"
    with pytest.raises(ValueError, match="name"):
        model.parse_demos('[{"date": "x"}]')


def test_config_defaults_and_errors(tmp_path):
    cfg = gui_config.load_gui_config(None)
    assert cfg["redraw_hz"] == 30.0 and cfg["plot_window_s"] == 10.0
    path = tmp_path / "gui.yaml"
    path.write_text("redraw_hz: 20\nbutton_shortcuts: {connect: F1}\n")
    cfg = gui_config.load_gui_config(path)
    assert cfg["redraw_hz"] == 20.0
    assert cfg["button_shortcuts"]["connect"] == "F1"
    assert cfg["button_shortcuts"]["disconnect"] == "Ctrl+Shift+K"  # merged, not replaced
    path.write_text("redraw_hz: fast\n")
    with pytest.raises(gui_config.ConfigError, match="'redraw_hz' must be float"):
        gui_config.load_gui_config(path)
    path.write_text("redraw_hx: 20\n")
    with pytest.raises(gui_config.ConfigError, match="unknown key"):
        gui_config.load_gui_config(path)
    with pytest.raises(gui_config.ConfigError, match="cannot read"):
        gui_config.load_gui_config(tmp_path / "missing.yaml")


def test_committed_config_matches_schema():
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "config" / "demonstration_gui.yaml"
    cfg = gui_config.load_gui_config(path)
    defaults = gui_config.check({})
    assert cfg == defaults  # the file documents the defaults, it does not drift from them
