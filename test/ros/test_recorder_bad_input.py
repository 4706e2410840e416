"""Bad input to /gui/commands: the recorder answers every string and never writes outside data_dir."""
import os

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from helpers import roslaunch, stop, wait_until

pytestmark = pytest.mark.ros

WORDS = ["CONNECT", "DISCONNECT", "START_DEMONSTRATE", "STOP_DEMONSTRATE", "RECORD[",
         "START_RECORD", "STOP_RECORD", "START_REPLAY", "STOP_REPLAY", "LIST_DEMOS",
         "DELETE_DEMO", "RENAME_DEMO", "TOGGLE_RECORD", "TOGGLE_DEMONSTRATE", "REPLAY_LAST",
         "STOP_ALL"]
NASTY = [",../../outside/evil", ",/etc/passwd", ",..", ",a/../../b", ",99999", ",-1",
         ",1.2.3.4,0", ",1.2.3.4,65536", ",256.1.1.1,9559", ",∂∆˚¬", "]", "[[[", ",,,,",
         ",../outside,x", ",\u202e", ",nan", ",1e308"]
command_like = st.builds(lambda w, tail: w + tail, st.sampled_from(WORDS),
                         st.one_of(st.sampled_from(NASTY), st.text(max_size=40)))
strings = st.one_of(st.text(max_size=80), command_like)


def files_outside(root, data_dir):
    found = set()
    for folder, _dirs, names in os.walk(root):
        if not folder.startswith(str(data_dir)):
            found |= {os.path.join(folder, n) for n in names}
    return found


@pytest.fixture(scope="module")
def recorder(roscore, rospy_node, tmp_path_factory):
    rospy = rospy_node
    from std_msgs.msg import String

    root = tmp_path_factory.mktemp("badinput")
    data = root / "data"
    (root / "outside").mkdir()
    logs, states = [], []
    sub = rospy.Subscriber("/gui/system_logs", String, lambda m: logs.append(m.data))
    state_sub = rospy.Subscriber("/peppertrace/state", String, lambda m: states.append(m.data))
    pub = rospy.Publisher("/gui/commands", String, queue_size=1000)
    proc = roslaunch(roscore, "demonstration_recorder.launch", f"data_dir:={data}")
    wait_until(lambda: pub.get_num_connections() > 0 and states and sub.get_num_connections(),
               60, "the recorder")
    before = files_outside(root, data)
    yield proc, pub, logs, root, data, before
    sub.unregister()
    state_sub.unregister()
    out = stop(proc)
    assert "Traceback" not in out, out[-3000:]


SENT = []


def send_and_wait(pub, logs, text):
    from std_msgs.msg import String

    n = len(logs)
    SENT.append(text)
    pub.publish(String(text))
    wait_until(lambda: len(logs) > n, 10, f"an answer to {text[:80]!r} (sent before: {SENT[-4:-1]}, last lines: {[x[:200] for x in logs[-3:]]})", step=0.005)


@settings(max_examples=20, deadline=None, suppress_health_check=list(HealthCheck),
          phases=[Phase.generate], print_blob=False)
@given(st.lists(strings, min_size=100, max_size=100))
def test_random_commands_are_answered(recorder, batch):
    proc, pub, logs, root, data, before = recorder
    for text in batch:
        if text.strip().startswith("FILTER") or text.strip() == "STATE":
            # FILTER: the skeletal model answers (tested with it); STATE: the state, no line
            continue
        send_and_wait(pub, logs, text)
    assert proc.poll() is None
    assert files_outside(root, data) == before


def test_huge_and_traversal_commands(recorder):
    proc, pub, logs, root, data, before = recorder
    for text in ["X" * 1_000_000, "START_RECORD," + "a" * 1_000_000, "START_RECORD,../outside",
                 "RENAME_DEMO,../outside,x", "DELETE_DEMO,../outside", "START_REPLAY,../outside",
                 "START_REPLAY," + str(root / "outside"), "RECORD[/a/b/../../c]", ""]:
        send_and_wait(pub, logs, text)
    assert proc.poll() is None
    assert files_outside(root, data) == before
    assert any("longer than 4096" in line for line in logs)
