"""The GUI's Qt-free logic for what it plots and sends, and its config: joint buffers,
command strings, key sequences, the config file and the launch overrides.
Its reading of the messages it hears is in test_gui_messages.py."""
import os
import threading

import numpy as np
import pytest

from peppertrace.core import commands
from peppertrace.core.filters import filter_names
from peppertrace.core.pepper import ARM_JOINTS
from peppertrace.gui import config as gui_config
from peppertrace.gui import model
from peppertrace.gui.buffers import (JointBuffer, LatestSlot, NameMapper, at_limit,
                                     buffer_capacity)
from peppertrace.io.inputs.keyboard import DEFAULT_KEY_BINDINGS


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
