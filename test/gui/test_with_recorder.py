"""The window with the real demonstration_recorder node on a real master: its state gates
the buttons, its demo list fills the library, and the buttons record and delete a demo."""
import sys
from pathlib import Path

import pytest
from PyQt5.QtWidgets import QMessageBox

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "ros"))
from helpers import roslaunch, stop  # noqa: E402  (test/ros/helpers.py)
from peppertrace.apps import gui_sample as sample
from peppertrace.gui import model  # noqa: E402
from peppertrace.gui.config import SCHEMA  # noqa: E402

pytestmark = [pytest.mark.gui, pytest.mark.ros]


@pytest.fixture
def gui_overrides(tmp_path):
    """The recorder's own (default) topic names, and its data_dir."""
    topics = {k: v[1] for k, v in SCHEMA.items() if k.endswith("_topic")}
    return {**topics, "data_dir": str(tmp_path / "library")}


@pytest.fixture
def recorder(roscore, gui_overrides):
    data_dir = gui_overrides["data_dir"]
    sample.write_demo_bags(data_dir)
    proc = roslaunch(roscore, "demonstration_recorder.launch", f"data_dir:={data_dir}")
    yield proc
    out = stop(proc)
    assert "Traceback" not in out, out[-3000:]


def state_has(window, name):
    return window.state.received and name in window.state.states


@pytest.fixture
def app_window(recorder, rospy_node, gui_config, qtbot):
    """The window as the node makes it (app.run): it asks for the demos once it sees the
    recorder's first state."""
    from peppertrace.gui.app import ask_for_demos_once, create_window

    w = create_window(gui_config)
    ask_for_demos_once(w)  # before any event is processed: the first state is still queued
    qtbot.addWidget(w)
    w.show()
    yield w
    w.shutdown()


def test_gui_drives_the_real_recorder(app_window, qtbot, monkeypatch):
    w = app_window
    qtbot.waitUntil(lambda: state_has(w, "Robot_Disconnected"), timeout=30000)
    # A command sent before the recorder has subscribed would be lost.
    qtbot.waitUntil(lambda: w.bridge.publisher.get_num_connections() > 0, timeout=10000)
    assert w.lights["robot"].colour == model.OFF
    assert w.lights["recording"].colour == model.OFF
    assert w.connect_button.isEnabled()
    assert not w.disconnect_button.isEnabled()
    assert not w.stop_record_button.isEnabled()
    assert w.stop_record_button.toolTip().startswith("cannot stop recording")

    # Asked for at start: the recorder lists data_dir; the table shows its recordings.
    qtbot.waitUntil(lambda: w.library.table.rowCount() == 4, timeout=15000)
    assert [r.ref for r in w.library.recordings] == [
        "point_left/demo_1", "wave_hello/demo_1", "wave_hello/demo_2", "wave_hello/demo_3"]
    assert w.library.recordings[2].duration_s == pytest.approx(75.2, abs=0.01)

    # Record a demo with the buttons; the recorder's state drives the lights.
    w.kind_boxes["measured_angles"].setChecked(False)
    w.name_edit.setText("from_gui")
    w.start_record_button.click()
    qtbot.waitUntil(lambda: state_has(w, "Logger_Recording"), timeout=15000)
    assert w.lights["recording"].colour == model.OK
    assert w.stop_record_button.isEnabled() and not w.start_record_button.isEnabled()
    w.stop_record_button.click()
    qtbot.waitUntil(lambda: state_has(w, "Logger_NotRecording"), timeout=15000)
    w.library.refresh_button.click()
    qtbot.waitUntil(lambda: "from_gui" in {r.demo for r in w.library.recordings},
                    timeout=15000)
    recorded = [r for r in w.library.recordings if r.demo == "from_gui"]
    assert [r.ref for r in recorded] == ["from_gui/demo_1"]
    assert model.summarise_whats(recorded[0].whats) == ["estimated_angles"]

    # DELETE from the library, confirmed: the recorder removes it and sends the new list.
    monkeypatch.setattr(QMessageBox, "question", staticmethod(lambda *a: QMessageBox.Yes))
    assert w.library.select("from_gui/demo_1")
    qtbot.waitUntil(lambda: w.library.delete_button.isEnabled(), timeout=5000)
    w.library.delete_button.click()
    qtbot.waitUntil(lambda: "from_gui" not in {r.demo for r in w.library.recordings},
                    timeout=15000)
    assert not (Path(w.config["data_dir"]) / "from_gui").exists()
    assert any("[Data Logger]" in line for line in w.log_view.lines())


def test_browse_plays_an_old_realsense_recording_as_the_camera(app_window, rospy_node, qtbot,
                                                               monkeypatch):
    """BROWSE, START: the recorder's player publishes a RealSense .bag's frames (written here
    in librealsense's layout from the sample video, with a made depth plane) on the camera
    topics, with its intrinsics, as the live camera would."""
    import cv2
    import numpy as np
    from PyQt5.QtWidgets import QFileDialog
    from sensor_msgs.msg import CameraInfo, Image
    from peppertrace.ros.realsense_bag_writer import write_realsense_bag
    video = Path(__file__).resolve().parents[2] / ".cache/samples/pose2sim/videos/cam01.mp4"
    assert video.exists(), "run 'make setup' (scripts/fetch_sample.py) for the sample video"
    cap = cv2.VideoCapture(str(video))
    frames = [cv2.resize(cap.read()[1], (90, 160)) for _ in range(6)]
    cap.release()
    w = app_window
    bag = Path(w.config["data_dir"]) / "camera_take.bag"
    write_realsense_bag(bag, frames, [np.full((160, 90), 1800, np.uint16)] * 6, fps=10,
                        color_intrinsics=(120.0, 120.0, 44.5, 79.5))
    heard = {"color": [], "info": []}
    subs = [rospy_node.Subscriber("/camera/color/image_raw", Image, heard["color"].append),
            rospy_node.Subscriber("/camera/color/camera_info", CameraInfo, heard["info"].append)]
    try:
        qtbot.waitUntil(lambda: state_has(w, "Robot_Disconnected"), timeout=30000)
        qtbot.waitUntil(lambda: w.bridge.publisher.get_num_connections() > 0, timeout=10000)
        monkeypatch.setattr(QFileDialog, "getOpenFileName",
                            staticmethod(lambda *a, **k: (str(bag), a[3])))
        w.browse_button.click()
        assert w.path_edit.text() == str(bag)
        w.start_replay_button.click()
        qtbot.waitUntil(lambda: any("camera_take.bag: 6 frames played" in line
                                    for line in w.log_view.lines()), timeout=30000)
    finally:
        for s in subs:
            s.unregister()
    assert len(heard["color"]) == 6 and heard["color"][0].width == 90
    assert list(heard["info"][0].K)[:3] == [120.0, 0.0, 44.5]
    assert any("read with rosbag" in line for line in w.log_view.lines())
