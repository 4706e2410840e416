"""Screenshots: the window with sample traffic over a real master, and the docs command.

Both write into tmp_path; docs/gui.png changes only through `make docs`
(python -m peppertrace.apps.screenshot docs/gui.png).
"""
import subprocess
import sys
import threading
import time
from pathlib import Path

import cv2
import numpy as np
import pytest
from PyQt5.QtGui import QColor, QImage
from sensor_msgs.msg import Image, JointState
from std_msgs.msg import String

from peppertrace.core.pepper import ARM_JOINTS, OTHER_JOINTS_AT_REST
from peppertrace.apps import gui_sample as sample
from peppertrace.apps.screenshot import WINDOW_SIZE
from peppertrace.gui.stick_figure import ARM_COLOURS

REPO = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.gui
COMMANDED = QColor("#36c5f0")  # the plots' commanded pen, the stick figure's left arm


def colour_count(image, w=400, h=245):
    small = image.scaled(w, h)
    return len({small.pixel(x, y) for x in range(small.width()) for y in range(small.height())})


def hits(image, colour, step=2):
    return sum(1 for x in range(0, image.width(), step) for y in range(0, image.height(), step)
               if QColor(image.pixel(x, y)) == colour)


@pytest.fixture(scope="module")
def feed():
    return sample.feed_image()


@pytest.mark.ros
@pytest.mark.parametrize("gui_overrides", [{"plot_window_s": 4.0}])
def test_screenshot_with_sample_data(window, publisher, qtbot, tmp_path, feed):
    w = window
    w.resize(*WINDOW_SIZE)
    state = publisher("state_topic", String, latch=True)
    demos = publisher("demos_topic", String, latch=True)
    status = publisher("skeletal_model_status_topic", String, latch=True)
    logs = publisher("gui_system_logs_topic", String)
    image = publisher("skeletal_model_feed_topic", Image)
    cmd = publisher("joint_angles_topic", JointState)
    meas = publisher("joint_states_topic", JointState)
    state_text, log_lines = sample.chart_session()
    state.publish(String(data=state_text))
    demos.publish(String(data=sample.write_demo_bags(tmp_path / "demos")))
    status.publish(String(data='{"filter": "one_euro"}'))
    for line in log_lines:
        logs.publish(String(data=line))
    h, wd = feed.shape[:2]
    image.publish(Image(height=h, width=wd, encoding="bgr8", step=3 * wd, data=feed.tobytes()))

    stop = threading.Event()

    def traffic():
        start = time.monotonic()
        k = 0
        others = list(OTHER_JOINTS_AT_REST)
        while not stop.is_set():
            t = time.monotonic() - start
            if k % 5 in (0, 2, 4):  # 30 Hz of 50
                cmd.publish(JointState(name=list(ARM_JOINTS),
                                       position=sample.commanded(t).tolist()))
            meas.publish(JointState(name=others + list(ARM_JOINTS),
                                    position=list(OTHER_JOINTS_AT_REST.values())
                                    + sample.measured(t).tolist()))
            k += 1
            time.sleep(0.02)
    thread = threading.Thread(target=traffic, daemon=True)
    thread.start()
    try:
        qtbot.waitUntil(lambda: len(w.bridge.measured) > 150 and w.feed.frames_shown >= 1
                        and w.library.table.rowCount() == 4
                        and len(w.log_view.lines()) == len(log_lines), timeout=15000)
        qtbot.wait(300)
    finally:
        stop.set()
        thread.join(2)
    assert w.stick.positions is not None
    assert w.filter_buttons["one_euro"].isChecked()
    assert w.lights["recording"].colour == "ok"
    shot = w.grab().toImage()
    out = tmp_path / "gui.png"
    assert shot.save(str(out))
    assert (shot.width(), shot.height()) == WINDOW_SIZE
    # Not blank: many colours, the commanded curves and the stick figure's arms on screen.
    assert colour_count(QImage(str(out))) > 500
    assert hits(w.plots.grab().toImage(), COMMANDED) > 200
    assert hits(w.stick.grab().toImage(), ARM_COLOURS["R"], step=1) > 50


def test_docs_screenshot_command(tmp_path):
    out = tmp_path / "shot.png"
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path), "QT_QPA_PLATFORM": "offscreen",
           "PYTHONPATH": str(REPO / "src")}
    run = subprocess.run([sys.executable, "-m", "peppertrace.apps.screenshot", str(out)],
                         env=env, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-3000:]
    assert f"wrote {out} (1600x980)" in run.stdout
    shot = QImage(str(out))
    assert not shot.isNull() and (shot.width(), shot.height()) == WINDOW_SIZE
    assert colour_count(shot) > 500
    # The camera feed's skeleton (green lines of draw_skeleton, scaled and smoothed, so
    # near that green) and the plots' commanded curves are drawn.
    bgr = cv2.imread(str(out)).astype(int)
    near = lambda rgb: np.all(np.abs(bgr - rgb[::-1]) <= 40, axis=2).sum()  # noqa: E731
    assert near((0, 220, 0)) > 300
    assert np.all(bgr == (0xf0, 0xc5, 0x36), axis=2).sum() > 800
    # A folder that does not exist: a message, not a traceback.
    bad = subprocess.run([sys.executable, "-m", "peppertrace.apps.screenshot",
                          str(tmp_path / "no" / "such" / "x.png")],
                         env=env, capture_output=True, text=True, timeout=120)
    assert bad.returncode == 1 and "cannot write" in bad.stderr
    assert "Traceback" not in bad.stderr
