"""What arrives before the window exists is not lost: the latched state, the log lines and
the recorder's log history reach the widgets once they are built (issue 15)."""
import json

import pytest

from peppertrace.core.topics import log_history_topic
from peppertrace.gui.bridge import Bridge
from peppertrace.gui.main_window import MainWindow

from conftest import allow_all

pytestmark = pytest.mark.gui


class QuietBridge(Bridge):
    """The base bridge (no ROS), closable like the real one."""

    def close(self):
        pass


def make_window(qtbot, config, bridge):
    w = MainWindow(config, bridge)
    qtbot.addWidget(w)
    return w


def test_state_and_logs_before_the_window_reach_its_widgets(qtbot, gui_config):
    bridge = QuietBridge(gui_config)
    bridge.deliver("log_received", "[INFO] [Demo Recorder] early")   # from a ROS thread, say
    bridge.deliver("state_received", allow_all(DISCONNECT="not connected"))
    assert [name for name, _ in bridge.held()] == ["log_received", "state_received"]
    w = make_window(qtbot, gui_config, bridge)
    qtbot.waitUntil(lambda: w.state.received, timeout=5000)
    assert w.connect_button.isEnabled() and not w.disconnect_button.isEnabled()
    assert w.statusBar().currentMessage().startswith("State: Robot_Connected_Idle")
    assert "[INFO] [Demo Recorder] early" in w.log_view.lines()
    assert bridge.held() == []
    # After the hand-over messages go straight through.
    bridge.deliver("log_received", "[INFO] [Demo Recorder] later")
    qtbot.waitUntil(lambda: "[INFO] [Demo Recorder] later" in w.log_view.lines(), timeout=5000)


def test_history_lines_go_above_the_live_ones_once(qtbot, gui_config):
    bridge = QuietBridge(gui_config)
    bridge.deliver("log_received", "[INFO] [R] b")
    bridge.deliver("log_history_received", json.dumps(["[INFO] [R] a", "[INFO] [R] b"]))
    w = make_window(qtbot, gui_config, bridge)
    qtbot.waitUntil(lambda: w.log_view.lines() == ["[INFO] [R] a", "[INFO] [R] b"],
                    timeout=5000)
    bridge.deliver("log_history_received", json.dumps(["[INFO] [R] zzz"]))
    bridge.deliver("log_received", "[INFO] [R] c")
    qtbot.waitUntil(lambda: w.log_view.lines()[-1] == "[INFO] [R] c", timeout=5000)
    assert "[INFO] [R] zzz" not in w.log_view.lines()


@pytest.mark.ros
def test_latched_state_on_a_real_master_reaches_a_window_built_later(qtbot, rospy_node,
                                                                     gui_config):
    from std_msgs.msg import String

    from peppertrace.gui.ros_bridge import RosBridge

    state = rospy_node.Publisher(gui_config["state_topic"], String, queue_size=1, latch=True)
    history = rospy_node.Publisher(log_history_topic(gui_config["gui_system_logs_topic"]),
                                   String, queue_size=1, latch=True)
    state.publish(String(allow_all()))
    history.publish(String(json.dumps(["[WARN] [Demo Recorder] said before the GUI"])))
    bridge = RosBridge(gui_config)
    try:
        # Both latched messages are in before any widget exists.
        qtbot.waitUntil(lambda: {n for n, _ in bridge.held()}
                        == {"state_received", "log_history_received"}, timeout=15000)
        w = make_window(qtbot, gui_config, bridge)
        qtbot.waitUntil(lambda: w.state.received, timeout=5000)
        assert w.connect_button.isEnabled()
        assert "[WARN] [Demo Recorder] said before the GUI" in w.log_view.lines()
        w.shutdown()
    finally:
        bridge.close()
        state.unregister()
        history.unregister()
