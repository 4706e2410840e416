"""Bad input to /gui/commands: the recorder answers every string, stays up and never writes
outside data_dir; a few thousand random commands and the crafted ones of issue 11."""
import json
import os

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from helpers import roslaunch, stop, wait_until

from peppertrace.core.record_topics import KINDS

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


@settings(max_examples=30, deadline=None, suppress_health_check=list(HealthCheck),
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


CJK_100 = "\u6f22" * 100      # 100 characters, 300 bytes: over the file system's 255
CRAFTED = [
    ("START_REPLAY,~nosuchuser", "cannot be expanded"),
    ("START_REPLAY,~nosuchuser/demo_1_x.bag", "cannot be expanded"),
    ("START_REPLAY,/" + "a" * 300, "300 bytes long"),
    ("START_REPLAY,/" + "a" * 300 + ".bag", "bytes long"),
    ("START_REPLAY," + ("/" + "\u6f22" * 80) * 20, "4095"),      # 4820 bytes
    ("START_REPLAY," + CJK_100, "300 bytes long"),
    ("START_RECORD," + CJK_100, "not allowed"),
    ("DELETE_DEMO," + CJK_100, "not allowed"),
    ("RENAME_DEMO," + CJK_100 + ",x", "not allowed"),
    ("RENAME_DEMO,x," + CJK_100, "not allowed"),
    ("DELETE_DEMO,\uff57\uff41\uff56\uff45", "not allowed"),     # fullwidth 'wave'
    ("DELETE_DEMO,w\u0430ve", "not allowed"),                       # Cyrillic 'а'
    ("DELETE_DEMO,.trash", "not allowed"),
    ("RENAME_DEMO,a,.trash", "not allowed"),
    ("START_RECORD," + "a" * 101, "not allowed"),
    ("START_RECORD," + "a" * 4000, "not allowed"),
    ("RECORD[" + ",".join(f"/t{i}" for i in range(600)) + "]", "RECORD names 600"),
    ("RECORD[" + ",".join(f"/fuzz/t{i}" for i in range(33)) + "]", "at most 32"),
    # estimated_angles is six topics (arms, head, hands, joint angles): 36 in all.
    ("RECORD[estimated_angles," + ",".join(f"/fuzz/t{i}" for i in range(30)) + "]",
     f"{len(KINDS['estimated_angles']) + 30} topics"),
    ("CONNECT,1.2.3.4,+9559", "not a whole number"),
    ("CONNECT,1.2.3.4,9_559", "not a whole number"),
    ("CONNECT,1.2.3.4,\u0669\u0665\u0665\u0669", "not a whole number"),
    ("START_REPLAY,/etc/passwd", None),
    ("START_REPLAY,/dev/zero", None),
    ("START_REPLAY,/proc/self/environ", None),
    ("START_REPLAY,../../../etc/x.bag", None),
    ("START_REPLAY,~", None),
    ("START_REPLAY,~/", None),
    ("START_REPLAY,/" * 2000, None),
    ("DELETE_DEMO,nosuchdemo/demo_99999", None),
    ("RENAME_DEMO,nosuch,other", None),
    ("START_REPLAY,nosuch/demo_0", None),
    ("DELETE_DEMO,abc\n", None),
]


def test_crafted_commands_are_refused_with_the_reason(recorder):
    proc, pub, logs, root, data, before = recorder
    for _round in range(3):
        for text, words in CRAFTED:
            n = len(logs)
            send_and_wait(pub, logs, text)
            if words is not None:
                wait_until(lambda: any(words in x for x in logs[n:]), 10,
                           f"{words!r} in the answer to {text[:60]!r}: {logs[n:][-3:]}")
    assert proc.poll() is None
    assert files_outside(root, data) == before


def test_delete_goes_to_the_trash_and_the_recorded_demo_is_protected(recorder, rospy_node):
    from std_msgs.msg import String

    proc, pub, logs, root, data, before = recorder
    listings, states = [], []
    sub = rospy_node.Subscriber("/peppertrace/demos", String, lambda m: listings.append(m.data))
    state_sub = rospy_node.Subscriber("/peppertrace/state", String,
                                      lambda m: states.append(json.loads(m.data)["states"]))
    try:
        # Whatever the random commands left running: stop it.
        send_and_wait(pub, logs, "STOP_ALL")
        wait_until(lambda: states and {"Logger_NotRecording", "Player_Stopped"} <= set(states[-1]),
                   30, f"the recorder to stop what it did (state {states[-1:]})")
        send_and_wait(pub, logs, "RECORD[/fuzz/recorded]")
        for text, answer in (("START_RECORD,trash_me", "Recording into"),
                             ("STOP_RECORD", "Recording stopped"),
                             ("START_RECORD,busy", "Recording into")):
            n = len(logs)
            send_and_wait(pub, logs, text)
            wait_until(lambda: any(answer in x for x in logs[n:]), 30,
                       f"{answer!r} after {text}: {logs[n:]}")
        n = len(logs)
        for text in ("DELETE_DEMO,busy", "RENAME_DEMO,busy,other", "RENAME_DEMO,trash_me,busy"):
            send_and_wait(pub, logs, text)
        refused = [x for x in logs[n:] if "wait until the recording has stopped" in x]
        assert len(refused) == 3, logs[n:]
        n = len(logs)
        send_and_wait(pub, logs, "STOP_RECORD")
        wait_until(lambda: any("Recording stopped" in x for x in logs[n:]), 30, "the stop")
        n, n_listings = len(logs), len(listings)
        send_and_wait(pub, logs, "DELETE_DEMO,trash_me")
        wait_until(lambda: any("trash" in x and "trash_me" in x for x in logs[n:]), 10,
                   f"the delete's answer: {logs[n:]}")
        assert not (data / "trash_me").exists()
        kept = list((data / ".trash").glob("*_trash_me/demo_1_fuzz_recorded.bag"))
        assert len(kept) == 1, list((data / ".trash").rglob("*"))
        send_and_wait(pub, logs, "LIST_DEMOS")
        wait_until(lambda: len(listings) > n_listings, 10, "a demo listing")
        names = [d["name"] for d in json.loads(listings[-1])]
        assert "busy" in names and "trash_me" not in names and ".trash" not in names
    finally:
        sub.unregister()
        state_sub.unregister()
    assert proc.poll() is None
