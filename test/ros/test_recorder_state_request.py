"""STATE on /gui/commands: the recorder publishes its state and its log history again,
latched, for a GUI that has not seen them (issue 15)."""
import json

import pytest

from helpers import roslaunch, stop, wait_until
from peppertrace.core import topics

pytestmark = pytest.mark.ros


def test_state_request_republishes_state_and_history(roscore, rospy_node, tmp_path):
    from std_msgs.msg import String

    states, history = [], []
    state_sub = rospy_node.Subscriber(topics.STATE, String, lambda m: states.append(m.data))
    history_sub = rospy_node.Subscriber(topics.SYSTEM_LOG_HISTORY, String,
                                        lambda m: history.append(m.data))
    pub = rospy_node.Publisher(topics.GUI_COMMANDS, String, queue_size=10)
    proc = roslaunch(roscore, "demonstration_recorder.launch", f"data_dir:={tmp_path}")
    try:
        wait_until(lambda: pub.get_num_connections() > 0 and states, 60, "the recorder")
        pub.publish(String("NOT_A_COMMAND"))
        wait_until(lambda: history and "NOT_A_COMMAND" in history[-1], 15, "the history")
        lines = json.loads(history[-1])
        assert lines[-1].startswith("[ERROR] [Demo Recorder] bad command 'NOT_A_COMMAND'")
        n_states, n_history = len(states), len(history)
        pub.publish(String("STATE"))
        wait_until(lambda: len(states) > n_states and len(history) > n_history, 15,
                   "the state and history again")
        assert states[-1] == states[n_states - 1]   # the same state, published once more
        assert json.loads(history[-1]) == lines     # STATE itself adds no log line
        assert "Robot_Disconnected" in json.loads(states[-1])["states"]
    finally:
        state_sub.unregister()
        history_sub.unregister()
        pub.unregister()
        out = stop(proc)
        assert "Traceback" not in out, out[-3000:]
