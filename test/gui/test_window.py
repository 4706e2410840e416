"""The window on a real master: buttons and keys publish commands, state gates the buttons,
logs, the camera feed and the joint plots follow their topics."""
import json
import time

import numpy as np
import pytest
from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QFileDialog, QInputDialog, QMessageBox
from sensor_msgs.msg import Image, JointState
from std_msgs.msg import String

from conftest import allow_all
from peppertrace.core.pepper import ARM_JOINTS, JOINT_LIMITS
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


def test_filter_follows_the_skeletal_models_status(window, commands, publisher, qtbot):
    w = window
    assert w.filter_buttons["none"].isChecked()  # default_filter until someone says
    status = publisher("skeletal_model_status_topic", String, latch=True)
    # The keys of ros/skeletal_model.py's status(); only "filter" matters here.
    status.publish(String(data=json.dumps({"enabled": True, "mode": "tracking",
                                           "filter": "butterworth", "person": True,
                                           "camera_ok": True, "published": 12})))
    qtbot.waitUntil(lambda: w.filter_buttons["butterworth"].isChecked(), timeout=5000)
    assert w.current_filter == "butterworth"
    status.publish(String(data=json.dumps({"filter": "no_such_filter"})))
    status.publish(String(data="not json"))
    status.publish(String(data=json.dumps({"filter": "one_euro"})))
    qtbot.waitUntil(lambda: w.filter_buttons["one_euro"].isChecked(), timeout=5000)
    qtbot.wait(100)
    assert commands.snapshot() == []  # showing the filter in use sends nothing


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


def test_system_logs_appear_coloured(window, publisher, qtbot):
    w = window
    pub = publisher("gui_system_logs_topic", String)
    lines = ["[INFO] [Data Logger] Recording demo_3 ...",
             "[WARN] [Skeletal Model] person lost",
             "[ERROR] [Robot] connection to 172.29.111.230:5995 refused"]
    for line in lines:
        pub.publish(String(data=line))
    qtbot.waitUntil(lambda: len(w.log_view.lines()) == 3, timeout=5000)
    assert w.log_view.lines() == lines
    assert [w.log_view.line_colour(i) for i in range(3)] == [
        model.LOG_COLOURS["INFO"], model.LOG_COLOURS["WARN"], model.LOG_COLOURS["ERROR"]]
    bar = w.log_view.verticalScrollBar()
    for i in range(200):
        pub.publish(String(data=f"[INFO] line {i}"))
    qtbot.waitUntil(lambda: len(w.log_view.lines()) == 203, timeout=5000)
    qtbot.wait(50)
    assert bar.maximum() > 0 and bar.value() == bar.maximum()  # follows the newest line


def test_feed_image_appears(window, publisher, qtbot):
    w = window
    pub = publisher("skeletal_model_feed_topic", Image)
    h, width = 48, 64
    img = np.zeros((h, width, 3), np.uint8)
    img[:, :, 0] = 255  # pure blue in BGR
    img[10:20, 10:20] = (0, 0, 255)  # a red square
    pub.publish(Image(height=h, width=width, encoding="bgr8", step=3 * width,
                      data=img.tobytes()))
    qtbot.waitUntil(lambda: w.feed.frames_shown >= 1, timeout=5000)
    shown = w.feed.image
    assert (shown.width(), shown.height()) == (width, h)
    assert shown.pixelColor(0, 0).name() == "#0000ff"
    assert shown.pixelColor(15, 15).name() == "#ff0000"
    grab = w.feed.grab().toImage()
    centre = grab.pixelColor(grab.width() // 2, grab.height() // 2)
    assert centre.blue() > 200 and centre.red() < 50  # drawn on screen, not only stored

    pub.publish(Image(height=2, width=2, encoding="32FC1", step=8, data=bytes(16)))
    qtbot.waitUntil(lambda: any("32FC1" in x for x in w.log_view.lines()), timeout=5000)


@pytest.mark.parametrize("gui_overrides", [{"plot_window_s": 2.0, "max_sample_rate_hz": 20.0}])
def test_plot_buffers_fill_and_stay_bounded(window, publisher, qtbot):
    w = window
    cap = w.bridge.commanded.capacity
    assert cap == 60  # 2 s at 20 Hz, with headroom
    cmd = publisher("joint_angles_topic", JointState)
    meas = publisher("joint_states_topic", JointState)
    lows = np.array([JOINT_LIMITS[j][0] for j in ARM_JOINTS])
    highs = np.array([JOINT_LIMITS[j][1] for j in ARM_JOINTS])
    mid = (lows + highs) / 2
    n = cap + 40
    for k in range(n):
        q = mid + 0.001 * k
        cmd.publish(JointState(name=list(ARM_JOINTS), position=q.tolist()))
        # /joint_states: other joints first, arm joints reversed: mapped by name.
        meas.publish(JointState(name=["HeadYaw"] + list(ARM_JOINTS[::-1]),
                                position=[0.3] + q[::-1].tolist()))
        time.sleep(0.001)
    last = mid + 0.001 * (n - 1)
    qtbot.waitUntil(lambda: np.allclose(w.bridge.commanded.latest(), last), timeout=10000)
    qtbot.waitUntil(lambda: np.allclose(w.bridge.measured.latest(), last), timeout=10000)
    assert len(w.bridge.commanded) == cap
    assert len(w.bridge.measured) == cap
    t, v = w.bridge.commanded.snapshot()
    assert v.shape == (cap, len(ARM_JOINTS)) and np.all(np.diff(t) >= 0)
    qtbot.waitUntil(lambda: len(w.plots.commanded_curves[3].getData()[1])
                    and np.isclose(w.plots.commanded_curves[3].getData()[1][-1], last[3]),
                    timeout=3000)
    xs, ys = w.plots.commanded_curves[3].getData()
    assert 0 < len(ys) <= cap and np.isclose(ys[-1], last[3])
    assert not w.plots.highlighted.any()

    # The left elbow straight at its limit: that joint's plot is highlighted, no other.
    at = last.copy()
    at[3] = JOINT_LIMITS["LElbowRoll"][1]
    cmd.publish(JointState(name=list(ARM_JOINTS), position=at.tolist()))
    qtbot.waitUntil(lambda: w.plots.highlighted[3], timeout=5000)
    assert w.plots.highlighted.sum() == 1
    assert "AT LIMIT" in w.plots.plots[3].titleLabel.text


def test_close_stops_ros_side(window, commands, qtbot):
    w = window
    redraws = w.redraw_count
    qtbot.waitUntil(lambda: w.redraw_count > redraws, timeout=3000)
    w.close()
    assert not w.timer.isActive()
    assert w.bridge.publisher.impl is None  # unregistered from the master
    assert w.bridge.publish("CONNECT,1.2.3.4,9559") is False
    count = w.redraw_count
    qtbot.wait(200)
    assert w.redraw_count == count


def test_layout_survives_resizing(window, qtbot):
    w = window
    parts = [w.connect_button, w.start_record_button, w.browse_button, w.feed, w.stick,
             w.log_view, w.plots, w.library.table, w.clear_button]
    for size in ((1000, 650), (2400, 1400), (1600, 980)):
        w.resize(*size)
        qtbot.wait(100)
        assert w.width() >= min(size[0], w.minimumSizeHint().width())
        for part in parts:
            assert part.isVisible() and part.width() > 20 and part.height() > 10, \
                (size, part.objectName() or type(part).__name__)
        # The controls are never cut off on the right: the scroll area is wide enough.
        controls = w.connect_button.parentWidget().parentWidget()
        assert controls.width() >= controls.minimumSizeHint().width()
