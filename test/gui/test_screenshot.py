"""Screenshot for the README: the window with sample traffic flowing over a real master."""
import json
import threading
import time
from pathlib import Path

import cv2
import numpy as np
import pytest
from PyQt5.QtGui import QColor
from sensor_msgs.msg import Image, JointState
from std_msgs.msg import String

from peppertrace.bench.gui_feed import gesture
from peppertrace.core.pepper import ARM_JOINTS, OTHER_JOINTS_AT_REST
from peppertrace.gui import stick_figure

REPO = Path(__file__).resolve().parents[2]
PHOTO = Path("/usr/share/doc/opencv-doc/examples/data/messi5.jpg")
pytestmark = [pytest.mark.gui, pytest.mark.ros]


def _rot(axis, a):
    c, s = np.cos(a), np.sin(a)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def test_fk(angles):
    """Hand-made arm positions from the URDF numbers (FACTS 1), used only until the core's
    forward_kinematics is merged."""
    out = {}
    for side, sign in (("L", 1), ("R", -1)):
        a = {j[1:]: angles[j] for j in ARM_JOINTS if j[0] == side}
        shoulder = np.array([-0.057, sign * 0.14974, 0.08682])
        r = _rot("y", a["ShoulderPitch"]) @ _rot("z", a["ShoulderRoll"])
        elbow = shoulder + r @ np.array([0.1812, sign * 0.015, 0.00013])
        r = r @ _rot("y", -0.157079) @ _rot("x", a["ElbowYaw"]) @ _rot("z", a["ElbowRoll"])
        wrist = elbow + r @ np.array([0.15, 0, 0])
        hand = wrist + r @ _rot("x", a["WristYaw"]) @ np.array([0.025, 0, 0])
        out.update({side + "Shoulder": shoulder, side + "Elbow": elbow, side + "Wrist": wrist,
                    side + "Hand": hand})
    return out


test_fk.__test__ = False  # a helper, not a test


def feed_image():
    """The photo with MediaPipe's skeleton drawn, as the skeletal model's feed looks."""
    img = cv2.imread(str(PHOTO))
    assert img is not None, f"{PHOTO} missing: install Debian's opencv-doc (scripts/setup.sh)"
    import mediapipe as mp

    with mp.solutions.pose.Pose(static_image_mode=True, model_complexity=1) as pose:
        result = pose.process(cv2.cvtColor(img, cv2.COLOR_BGR2RGB))
    assert result.pose_landmarks is not None
    mp.solutions.drawing_utils.draw_landmarks(img, result.pose_landmarks,
                                              mp.solutions.pose.POSE_CONNECTIONS)
    return img


@pytest.mark.parametrize("gui_overrides", [{"plot_window_s": 6.0}])
def test_screenshot_with_sample_data(window, publisher, qtbot, monkeypatch):
    w = window
    try:
        from peppertrace.core.pepper import forward_kinematics  # noqa: F401
    except ImportError:
        monkeypatch.setattr(stick_figure, "forward_kinematics", test_fk, raising=False)
        monkeypatch.setattr("peppertrace.gui.main_window.figure_positions", test_fk)
    w.resize(1600, 980)
    state = publisher("state_topic", String, latch=True)
    demos = publisher("demos_topic", String, latch=True)
    logs = publisher("gui_system_logs_topic", String)
    feed = publisher("skeletal_model_feed_topic", Image)
    cmd = publisher("joint_angles_topic", JointState)
    meas = publisher("joint_states_topic", JointState)
    state.publish(String(data=json.dumps({
        "states": ["Robot_Connected", "Camera_OK", "Demonstrating_PersonFound",
                   "Logger_Recording", "Player_Stopped"],
        "allowed": {"CONNECT": "already connected: press DISCONNECT first",
                    "DISCONNECT": None, "START_DEMONSTRATE": "already demonstrating",
                    "STOP_DEMONSTRATE": None, "RECORD": "cannot change what is recorded "
                    "while recording", "START_RECORD": "already recording",
                    "STOP_RECORD": None, "START_REPLAY": "cannot replay while recording",
                    "STOP_REPLAY": "no replay running", "FILTER": None, "LIST_DEMOS": None,
                    "DELETE_DEMO": None, "RENAME_DEMO": None},
        "filter": "one_euro"})))
    demos.publish(String(data=json.dumps([
        {"name": "wave_hello", "date": "2025-01-06 10:12", "duration_s": 12.4,
         "kinds": ["estimated_angles", "measured_angles"], "bags": ["wave_hello/a.bag"]},
        {"name": "point_left", "date": "2025-01-06 10:20", "duration_s": 8.1,
         "kinds": ["estimated_angles", "camera"], "bags": ["point_left/a.bag"]},
        {"name": "demo_3", "date": "2025-01-06 10:31", "duration_s": 75.0,
         "kinds": ["estimated_angles", "measured_angles", "skeleton_feed"],
         "bags": ["demo_3/a.bag"]}])))
    for line in ["[INFO] [Robot] Connected to 172.29.111.230:5995, arm controllers enabled",
                 "[INFO] [Skeletal Model] Demonstrating: person found",
                 "[INFO] [Skeletal Model] Filter set to one_euro",
                 "[WARN] [Safety] LElbowRoll clamped to its limit -0.009 rad",
                 "[INFO] [Data Logger] Recording demo_3 (estimated_angles, measured_angles, "
                 "skeleton_feed) ...",
                 "[ERROR] [Player] cannot replay while recording: press Record STOP first"]:
        logs.publish(String(data=line))
    img = feed_image()
    h, wd = img.shape[:2]
    feed.publish(Image(height=h, width=wd, encoding="bgr8", step=3 * wd, data=img.tobytes()))

    stop = threading.Event()

    def traffic():
        start = time.monotonic()
        k = 0
        others = list(OTHER_JOINTS_AT_REST)
        while not stop.is_set():
            t = time.monotonic() - start
            if k % 5 in (0, 2, 4):  # 30 Hz of 50
                cmd.publish(JointState(name=list(ARM_JOINTS), position=gesture(t).tolist()))
            q = gesture(max(0.0, t - 0.15))
            meas.publish(JointState(name=others + list(ARM_JOINTS),
                                    position=list(OTHER_JOINTS_AT_REST.values()) + q.tolist()))
            k += 1
            time.sleep(0.02)
    thread = threading.Thread(target=traffic, daemon=True)
    thread.start()
    try:
        qtbot.wait(6500)
    finally:
        stop.set()
        thread.join(2)
    assert len(w.log_view.lines()) == 6
    assert w.feed.frames_shown >= 1
    assert w.stick.positions is not None
    assert w.library.table.rowCount() == 3
    shot = w.grab().toImage()
    out = REPO / "docs" / "gui.png"
    out.parent.mkdir(exist_ok=True)
    assert shot.save(str(out))

    # Not blank: many colours, and the plots' commanded colour is really on screen.
    small = shot.scaled(400, 245)
    colours = {small.pixel(x, y) for x in range(small.width()) for y in range(small.height())}
    assert len(colours) > 500
    target = QColor("#36c5f0")
    plots = w.plots.grab().toImage()
    hits = sum(1 for x in range(0, plots.width(), 2) for y in range(0, plots.height(), 2)
               if QColor(plots.pixel(x, y)) == target)
    assert hits > 200
