"""The real launch files under Xvfb: a GUI started after the recorder shows the recorder's
state, enables CONNECT and shows the log lines said before it started (issue 15)."""
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "ros"))
from helpers import node_env, roslaunch, stop, wait_until  # noqa: E402  (test/ros/helpers.py)
from peppertrace.core import topics  # noqa: E402

pytestmark = [pytest.mark.gui, pytest.mark.ros]


def read_report(path):
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def roslaunch_on_xvfb(roscore_env, launch, *args):
    """`xvfb-run -a roslaunch ...`: a real X display, not Qt's offscreen platform."""
    env = node_env(roscore_env)
    env["QT_QPA_PLATFORM"] = "xcb"
    log = tempfile.NamedTemporaryFile("w+", prefix="roslaunch-xvfb-", suffix=".log",
                                      delete=False)
    proc = subprocess.Popen(["xvfb-run", "-a", "roslaunch", "--wait", "peppertrace", launch,
                             *args], env=env, stdout=log, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    proc.log_path = log.name
    return proc


def test_gui_started_late_shows_state_and_earlier_logs(roscore, rospy_node, tmp_path):
    from std_msgs.msg import String

    assert shutil.which("xvfb-run"), "xvfb-run is needed (apt-get install xvfb)"
    heard = []
    sub = rospy_node.Subscriber(topics.log_history_topic(topics.SYSTEM_LOGS), String,
                                lambda m: heard.append(m.data))
    cmds = rospy_node.Publisher(topics.GUI_COMMANDS, String, queue_size=5)
    recorder = roslaunch(roscore, "demonstration_recorder.launch",
                         f"data_dir:={tmp_path / 'demos'}")
    gui = None
    try:
        wait_until(lambda: cmds.get_num_connections() > 0, 60, "the recorder's subscription")
        # A line only the recorder says, before any GUI exists.
        cmds.publish(String("JUMP_AROUND"))
        wait_until(lambda: any("JUMP_AROUND" in h for h in heard), 30, "the recorder's answer")
        report = tmp_path / "gui.json"
        gui = roslaunch_on_xvfb(roscore, "demonstration_gui.launch", f"report:={report}",
                                f"data_dir:={tmp_path / 'demos'}")
        wait_until(lambda: (read_report(report) or {}).get("state_received")
                   and read_report(report)["buttons"].get("connect_button"), 60,
                   "the GUI's report of the recorder's state")
        shown = read_report(report)
        assert shown["status"].startswith("State: ")
        assert "Robot_Disconnected" in shown["status"]
        assert not shown["buttons"]["disconnect_button"]
        assert any("JUMP_AROUND" in line and "[ERROR]" in line for line in shown["log"])
    finally:
        sub.unregister()
        cmds.unregister()
        if gui is not None:
            gui_out = stop(gui)
            assert "Traceback" not in gui_out, gui_out[-3000:]
        out = stop(recorder)
        assert "Traceback" not in out, out[-3000:]


def test_make_demo_with_a_display_is_usable_at_once(roscore, tmp_path):
    """demo.launch gui:=true, as `make demo` runs it on a desktop: video driver, skeletal
    model, recorder and GUI start together; the GUI shows the state, CONNECT is enabled and
    the recorder's start-up lines are in the log box."""
    assert shutil.which("xvfb-run"), "xvfb-run is needed (apt-get install xvfb)"
    report = tmp_path / "gui.json"
    demo = roslaunch_on_xvfb(roscore, "demo.launch", "gui:=true", f"gui_report:={report}",
                             f"data_dir:={tmp_path / 'demos'}", "video_max_frames:=60")
    try:
        wait_until(lambda: (read_report(report) or {}).get("state_received")
                   and read_report(report)["buttons"].get("connect_button"), 120,
                   "the GUI's report of the recorder's state")
        shown = read_report(report)
        assert "Robot_Disconnected" in shown["status"]
        # Said by the recorder as it starts its inputs, while the GUI is still starting.
        wait_until(lambda: any(line.startswith("[INFO] [Keyboard] keys:")
                               for line in read_report(report)["log"]), 30,
                   "the recorder's start-up line in the log box")
    finally:
        out = stop(demo)
        assert "Traceback" not in out, out[-3000:]
