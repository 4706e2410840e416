"""The window on a real master, what it shows: the filter in use, the logs, the camera feed
and the joint plots follow their topics; closing stops its ROS side; the layout survives
resizing. What it sends is in test_window_commands.py."""
import json
import time

import numpy as np
import pytest
from sensor_msgs.msg import Image, JointState
from std_msgs.msg import String

from peppertrace.core.pepper import ARM_JOINTS, JOINT_LIMITS
from peppertrace.gui import model

pytestmark = [pytest.mark.gui, pytest.mark.ros]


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
