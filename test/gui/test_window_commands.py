"""The window on a real master, what it sends: buttons, keys and the demo library publish
commands, bad input is explained instead, and the state gates the buttons and their keys.
What it shows from its topics is in test_window_topics.py."""
import json

import pytest
from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QFileDialog, QInputDialog, QMessageBox
from std_msgs.msg import String

from conftest import allow_all
from peppertrace.apps import gui_sample as sample
from peppertrace.gui import model

pytestmark = [pytest.mark.gui, pytest.mark.ros]


@pytest.fixture(scope="module")
def demos_json(tmp_path_factory):
    """/peppertrace/demos as the recorder makes it, from real bags (sample.write_demo_bags):
    point_left/demo_1, wave_hello/demo_1 (12.4 s), wave_hello/demo_2 (75.2 s) and
    wave_hello/demo_3, still being written."""
    return sample.write_demo_bags(tmp_path_factory.mktemp("library"))


def enable_all(window, publisher, qtbot, **refused):
    pub = publisher("state_topic", String, latch=True)
    pub.publish(String(data=allow_all(**refused)))
    qtbot.waitUntil(lambda: window.state.received, timeout=5000)
    return pub


def expect(qtbot, commands, *wanted):
    """Wait until exactly `wanted` (in order) has been heard since the last clear."""
    qtbot.waitUntil(lambda: len(commands.snapshot()) >= len(wanted), timeout=5000)
    qtbot.wait(50)  # nothing more should follow
    assert commands.snapshot() == list(wanted)
    commands.clear()


def test_every_button_publishes_its_command(window, commands, publisher, qtbot, monkeypatch):
    w = window
    enable_all(w, publisher, qtbot)
    presses = [
        (w.connect_button, ["CONNECT,172.29.111.230,5995"]),
        (w.disconnect_button, ["DISCONNECT"]),
        (w.start_demonstrate_button, ["START_DEMONSTRATE"]),
        (w.stop_demonstrate_button, ["STOP_DEMONSTRATE"]),
        (w.kind_boxes["camera"],
         ["RECORD[estimated_angles,measured_angles,camera]"]),
        (w.start_record_button,
         ["RECORD[estimated_angles,measured_angles,camera]", "START_RECORD"]),
        (w.stop_record_button, ["STOP_RECORD"]),
        (w.stop_replay_button, ["STOP_REPLAY"]),
        (w.filter_buttons["butterworth"], ["FILTER,butterworth"]),
        (w.filter_buttons["biological"], ["FILTER,biological"]),
        (w.filter_buttons["one_euro"], ["FILTER,one_euro"]),
        (w.library.refresh_button, ["LIST_DEMOS"]),
    ]
    for button, wanted in presses:
        assert button.isEnabled(), button.objectName()
        button.click()
        expect(qtbot, commands, *wanted)

    w.name_edit.setText("wave_2")
    w.start_record_button.click()
    expect(qtbot, commands, "RECORD[estimated_angles,measured_angles,camera]",
           "START_RECORD,wave_2")

    # BROWSE: only the dialog's answer is patched; the path goes into START_REPLAY.
    opened = {}

    def fake_dialog(parent, caption, directory, filt, **kw):
        opened.update(directory=directory, filter=filt)
        return f"{directory}/demo_3/demo_3_estimated_angles.bag", filt
    monkeypatch.setattr(QFileDialog, "getOpenFileName", staticmethod(fake_dialog))
    w.browse_button.click()
    assert opened == {"directory": w.config["data_dir"], "filter": "Rosbag recordings (*.bag)"}
    w.start_replay_button.click()
    expect(qtbot, commands,
           f"START_REPLAY,{w.config['data_dir']}/demo_3/demo_3_estimated_angles.bag")

    w.append_log("[INFO] [Data Logger] Recording demo_3 ...")
    assert w.log_view.lines()
    w.clear_button.click()
    assert w.log_view.lines() == []


def test_bad_input_is_explained_not_sent(window, commands, publisher, qtbot):
    w = window
    enable_all(w, publisher, qtbot)
    w.port_edit.setText("95x9")
    w.connect_button.click()
    w.name_edit.setText("my demo, 2")
    w.start_record_button.click()
    w.path_edit.setText("")
    w.start_replay_button.click()
    qtbot.wait(300)
    assert commands.snapshot() == []
    lines = w.log_view.lines()
    assert any("port '95x9'" in line for line in lines)
    assert any("demo name" in line for line in lines)
    assert any("nothing to replay" in line for line in lines)
    assert all(line.startswith("[WARN]") for line in lines)


def test_demo_library_replay_rename_delete(window, commands, publisher, qtbot, monkeypatch,
                                          demos_json):
    w = window
    enable_all(w, publisher, qtbot)
    lib = w.library
    assert not lib.replay_button.isEnabled()
    assert "select a recording" in lib.replay_button.toolTip()
    pub = publisher("demos_topic", String, latch=True)
    pub.publish(String(data=demos_json))
    qtbot.waitUntil(lambda: lib.table.rowCount() == 4, timeout=5000)
    cells = [[lib.table.item(r, c).text() for c in range(5)] for r in range(4)]
    assert [row[:2] for row in cells] == [["point_left", "1"], ["wave_hello", "1"],
                                          ["wave_hello", "2"], ["wave_hello", "3"]]
    assert [row[3] for row in cells] == ["8.4 s", "12.4 s", "1 min 15.2 s", "recording..."]
    assert cells[2][4] == "estimated_angles, measured_angles"
    assert cells[0][2].startswith("2025-01-06 ") and len(cells[0][2]) == 16
    assert "demo_2_joint_states.bag" in lib.table.item(2, 0).toolTip()

    # The recording being written can be neither replayed nor its demo renamed.
    assert lib.select("wave_hello/demo_3")
    assert not lib.replay_button.isEnabled()
    assert "still being recorded" in lib.replay_button.toolTip()

    assert lib.select("wave_hello/demo_2")
    assert lib.replay_button.isEnabled()
    lib.replay_button.click()
    expect(qtbot, commands, "START_REPLAY,wave_hello/demo_2")

    monkeypatch.setattr(QInputDialog, "getText",
                        staticmethod(lambda *a, **k: ("wave_2", True)))
    lib.rename_button.click()
    expect(qtbot, commands, "RENAME_DEMO,wave_hello,wave_2")

    answers = iter([QMessageBox.No, QMessageBox.Yes])
    asked = []

    def question(parent, title, text, *a):
        asked.append(text)
        return next(answers)
    monkeypatch.setattr(QMessageBox, "question", staticmethod(question))
    lib.delete_button.click()  # answered No: nothing is sent
    lib.delete_button.click()
    expect(qtbot, commands, "DELETE_DEMO,wave_hello")
    assert len(asked) == 2 and "'wave_hello' and its 3 recording(s)" in asked[0]

    # A new listing keeps the selection; a bad one is reported and keeps the table.
    pub.publish(String(data=demos_json))
    qtbot.wait(200)
    assert lib.selected().ref == "wave_hello/demo_2"
    pub.publish(String(data='[{"name": "old_format", "bags": []}]'))
    qtbot.waitUntil(lambda: any("recordings" in x for x in w.log_view.lines()), timeout=5000)
    assert lib.table.rowCount() == 4


# Every shortcut: (key, modifiers) -> expected commands; buttons' keys come from the config.
SHORTCUTS = [
    ((Qt.Key_K, Qt.ControlModifier), ["CONNECT,172.29.111.230,5995"]),
    ((Qt.Key_K, Qt.ControlModifier | Qt.ShiftModifier), ["DISCONNECT"]),
    ((Qt.Key_F5, Qt.NoModifier), ["START_DEMONSTRATE"]),
    ((Qt.Key_F5, Qt.ShiftModifier), ["STOP_DEMONSTRATE"]),
    ((Qt.Key_F6, Qt.NoModifier), ["RECORD[estimated_angles,measured_angles]", "START_RECORD"]),
    ((Qt.Key_F6, Qt.ShiftModifier), ["STOP_RECORD"]),
    ((Qt.Key_F7, Qt.ShiftModifier), ["STOP_REPLAY"]),
    ((Qt.Key_F9, Qt.NoModifier), ["LIST_DEMOS"]),
    ((Qt.Key_2, Qt.AltModifier), ["FILTER,mean"]),
    # The recorder's keyboard bindings (peppertrace.io.inputs.keyboard defaults).
    ((Qt.Key_Space, Qt.NoModifier), ["TOGGLE_RECORD"]),
    ((Qt.Key_D, Qt.NoModifier), ["TOGGLE_DEMONSTRATE"]),
    ((Qt.Key_R, Qt.NoModifier), ["REPLAY_LAST"]),
    ((Qt.Key_Escape, Qt.NoModifier), ["STOP_ALL"]),
]


def test_every_shortcut_publishes_its_command(window, commands, publisher, qtbot,
                                               monkeypatch, demos_json):
    w = window
    enable_all(w, publisher, qtbot)
    w.setFocus()
    for (key, mods), wanted in SHORTCUTS:
        QTest.keyClick(w, key, mods)
        expect(qtbot, commands, *wanted)

    w.path_edit.setText("demo_1")
    QTest.keyClick(w, Qt.Key_F7)
    expect(qtbot, commands, "START_REPLAY,demo_1")

    monkeypatch.setattr(QFileDialog, "getOpenFileName",
                        staticmethod(lambda *a, **k: ("/x/y.bag", "")))
    QTest.keyClick(w, Qt.Key_O, Qt.ControlModifier)
    qtbot.waitUntil(lambda: w.path_edit.text() == "/x/y.bag", timeout=3000)

    w.append_log("[INFO] cleared by Ctrl+L")
    QTest.keyClick(w, Qt.Key_L, Qt.ControlModifier)
    qtbot.waitUntil(lambda: w.log_view.lines() == [], timeout=3000)

    pub = publisher("demos_topic", String, latch=True)
    pub.publish(String(data=demos_json))
    qtbot.waitUntil(lambda: w.library.table.rowCount() == 4, timeout=5000)
    w.library.select("point_left")
    QTest.keyClick(w, Qt.Key_P, Qt.ControlModifier)
    expect(qtbot, commands, "START_REPLAY,point_left/demo_1")
    monkeypatch.setattr(QInputDialog, "getText", staticmethod(lambda *a, **k: ("w2", True)))
    QTest.keyClick(w, Qt.Key_F2)
    expect(qtbot, commands, "RENAME_DEMO,point_left,w2")
    monkeypatch.setattr(QMessageBox, "question", staticmethod(lambda *a: QMessageBox.Yes))
    w.setFocus()
    QTest.keyClick(w, Qt.Key_Delete)
    expect(qtbot, commands, "DELETE_DEMO,point_left")

    # Typing in a text field types; it does not fire the single-key bindings.
    w.name_edit.setFocus()
    QTest.keyClicks(w.name_edit, "dr d")
    qtbot.wait(200)
    assert w.name_edit.text() == "dr d"
    assert commands.snapshot() == []


def test_state_gates_buttons_and_shows_why(window, commands, publisher, qtbot):
    w = window
    # No state yet: nothing can be pressed, and the tooltip says why.
    assert not w.connect_button.isEnabled()
    assert model.NO_STATE_REASON in w.connect_button.toolTip()
    reason = "cannot start recording while not demonstrating: press Demonstrate START first"
    pub = enable_all(w, publisher, qtbot, START_RECORD=reason, STOP_RECORD="not recording")
    assert w.connect_button.isEnabled()
    assert not w.start_record_button.isEnabled()
    assert w.start_record_button.toolTip() == f"{reason}  [F6]"
    assert not w.stop_record_button.isEnabled()
    assert w.start_demonstrate_button.isEnabled()
    assert "[F5]" in w.start_demonstrate_button.toolTip()
    assert w.lights["robot"].colour == model.OK
    assert w.lights["recording"].colour == model.OFF

    # A disabled button's shortcut does nothing.
    QTest.keyClick(w, Qt.Key_F6)
    qtbot.wait(300)
    assert commands.snapshot() == []

    # The real statechart's state, with the recorder's "camera" key and a "filter" key.
    state, _ = sample.chart_session()
    data = json.loads(state)
    data["filter"] = "biological"
    pub.publish(String(data=json.dumps(data)))
    qtbot.waitUntil(lambda: w.stop_record_button.isEnabled(), timeout=5000)
    assert not w.connect_button.isEnabled()
    assert w.connect_button.toolTip().startswith("cannot connect to the robot while")
    assert not w.start_record_button.isEnabled()
    assert not w.start_demonstrate_button.isEnabled()
    assert w.stop_demonstrate_button.isEnabled()
    assert not w.library.delete_button.isEnabled()  # refused while recording
    assert "while Recording" in w.library.delete_button.toolTip()
    assert {k: light.colour for k, light in w.lights.items()} == {
        "robot": model.OK, "camera": model.OK, "skeletal_model": model.OK,
        "recording": model.OK, "replay": model.OFF}
    assert w.lights["skeletal_model"].toolTip() == "Skeletal model: tracking a person"
    assert w.filter_buttons["biological"].isChecked()

    # The chart after the camera is lost: both lights say so.
    state, _ = sample.chart_session(sample.SESSION + [("camera_lost", {})], camera="no frames")
    pub.publish(String(data=state))
    qtbot.waitUntil(lambda: w.lights["camera"].colour == model.ERROR, timeout=5000)
    assert w.lights["skeletal_model"].colour == model.ERROR
    assert "Robot_Connected_Demonstrating_CameraLost" in w.statusBar().currentMessage()

    pub.publish(String(data="{not json"))
    qtbot.waitUntil(lambda: any("not JSON" in x for x in w.log_view.lines()), timeout=5000)
    assert w.stop_record_button.isEnabled()  # a bad message keeps the last good state


@pytest.mark.parametrize("gui_overrides", [
    {"key_bindings": {"x": "STOP_ALL", "f8": "TOGGLE_RECORD", "D": "TOGGLE_DEMONSTRATE"}}])
def test_key_bindings_come_from_the_recorders_format(window, commands, publisher, qtbot):
    w = window
    enable_all(w, publisher, qtbot)
    assert "x: stop all" in w.keys_label.text()
    for (key, mods), wanted in [((Qt.Key_X, Qt.NoModifier), ["STOP_ALL"]),
                                ((Qt.Key_F8, Qt.NoModifier), ["TOGGLE_RECORD"]),
                                ((Qt.Key_D, Qt.ShiftModifier), ["TOGGLE_DEMONSTRATE"])]:
        QTest.keyClick(w, key, mods)
        expect(qtbot, commands, *wanted)
    # The defaults are replaced, as in the recorder: Space and a plain d do nothing now.
    QTest.keyClick(w, Qt.Key_Space)
    QTest.keyClick(w, Qt.Key_D)
    qtbot.wait(300)
    assert commands.snapshot() == []
