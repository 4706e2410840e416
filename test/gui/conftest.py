"""GUI fixtures: a real window on a real master, sharing the test process's rospy node.

Each test gets its own topic names, so latched messages of one test never reach another.
"""
import itertools
import threading

import pytest

_ids = itertools.count()


@pytest.fixture
def gui_overrides():
    """Config keys a test module replaces (override this fixture)."""
    return {}


@pytest.fixture
def gui_config(tmp_path, gui_overrides):
    from peppertrace.gui.config import check

    p = f"/t{next(_ids)}"
    data_dir = tmp_path / "demos"
    data_dir.mkdir()
    return check({
        "gui_system_logs_topic": p + "/gui/system_logs",
        "gui_commands_topic": p + "/gui/commands",
        "skeletal_model_feed_topic": p + "/mediapipe/image_feed",
        "skeletal_model_status_topic": p + "/skeletal_model/status",
        "joint_angles_topic": p + "/peppertrace/joint_angles",
        "joint_states_topic": p + "/joint_states",
        "state_topic": p + "/peppertrace/state",
        "demos_topic": p + "/peppertrace/demos",
        "head_command_topic": p + "/pepper_dcm/Head_controller/command",
        "left_hand_command_topic": p + "/pepper_dcm/LeftHand_controller/command",
        "right_hand_command_topic": p + "/pepper_dcm/RightHand_controller/command",
        "skeletal_model_events_topic": p + "/peppertrace/skeletal_model/events",
        "data_dir": str(data_dir),
        "robot_ip": "172.29.111.230",
        "robot_port": 5995,
        **gui_overrides,
    })


class Heard:
    """Collects what arrives on one topic (filled from a rospy thread)."""

    def __init__(self):
        self.items = []
        self._lock = threading.Lock()

    def add(self, msg):
        with self._lock:
            self.items.append(msg.data)

    def __contains__(self, item):
        with self._lock:
            return item in self.items

    def snapshot(self):
        with self._lock:
            return list(self.items)

    def clear(self):
        with self._lock:
            self.items.clear()


@pytest.fixture
def window(qtbot, rospy_node, gui_config):
    from peppertrace.gui.app import create_window

    w = create_window(gui_config)
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    w.activateWindow()
    yield w
    w.shutdown()


@pytest.fixture
def commands(rospy_node, window, qtbot):
    """What the window publishes on its /gui/commands, heard over the real master."""
    from std_msgs.msg import String

    heard = Heard()
    sub = rospy_node.Subscriber(window.config["gui_commands_topic"], String, heard.add)
    qtbot.waitUntil(lambda: window.bridge.publisher.get_num_connections() > 0, timeout=10000)
    yield heard
    sub.unregister()


@pytest.fixture
def publisher(rospy_node, window, qtbot):
    """publisher(config_key, msg_type, latch=False) -> a connected rospy Publisher."""
    made = []

    def make(key, msg_type, latch=False):
        pub = rospy_node.Publisher(window.config[key], msg_type, queue_size=50, latch=latch)
        made.append(pub)
        qtbot.waitUntil(lambda: pub.get_num_connections() > 0, timeout=10000)
        return pub
    yield make
    for pub in made:
        pub.unregister()


def allow_all(**refused):
    """A /peppertrace/state JSON text where everything is allowed except `refused`."""
    import json

    from peppertrace.gui.self_test import COMMANDS

    allowed = {c: None for c in COMMANDS}
    allowed.update(refused)
    return json.dumps({"states": ["Robot_Connected_Idle", "Logger_NotRecording",
                                  "Player_Stopped"], "allowed": allowed})
