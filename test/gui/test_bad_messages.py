"""Malformed JSON on the window's three JSON topics, over a real master: the window logs each
problem, keeps its last good state and goes on (PyQt5 aborts on an exception in a slot;
pytest-qt turns such an exception into a failure of the test that caused it)."""
import json
import subprocess
import sys
import time
from pathlib import Path

import pytest
from std_msgs.msg import String

from conftest import allow_all

pytestmark = [pytest.mark.gui, pytest.mark.ros]
REPO = Path(__file__).resolve().parents[2]

DEEP = "[" * 100_000 + "]" * 100_000
COMMON = ["", "nope", "{", "null", "3", '"text"', "1e400", "NaN", "[-Infinity]", DEEP,
          '{"a": ' * 5000 + "1" + "}" * 5000, "1" * 5000, "\x00"]
BAD = {
    "state_topic": COMMON + [
        '{"states": 3}', '{"states": [1, 2]}', '{"states": [null]}', '{"states": "abc"}',
        '{"states": ["Robot_Connected_Idle"], "allowed": []}',
        '{"states": [], "allowed": {"CONNECT": 1e400}}',
        '{"states": [], "allowed": {"CONNECT": {"deep": [[[[1]]]]}}}',
        '{"states": [], "allowed": {}, "filter": 7}', '{"states": [], "camera": [1]}'],
    "demos_topic": COMMON + [
        "{}", "[1]", '[{"name": 3}]', '[{"name": "w", "recordings": 1}]',
        '[{"name": "w", "recordings": [1]}]',
        '[{"name": "w", "recordings": [{"index": 1e400}]}]',
        '[{"name": "w", "recordings": [{"index": 99999999999999999999}]}]',
        '[{"name": "w", "recordings": [{"index": true}]}]',
        '[{"name": "w", "recordings": [{"index": 1, "duration": 1e400}]}]',
        '[{"name": "w", "recordings": [{"index": 1, "duration": "long"}]}]',
        '[{"name": "w", "recordings": [{"index": 1, "whats": [1, 2]}]}]',
        '[{"name": "w", "recordings": [{"index": 1, "paths": {"a": 1}}]}]',
        '[{"name": "w", "recordings": [{"index": 1, "date": []}]}]',
        '[{"name": "w", "recordings": [{"index": 1, "active": "yes"}]}]',
        '[{"name": "w", "recordings": [{"index": 1, "demo": 5}]}]'],
    "skeletal_model_status_topic": COMMON + [
        "[]", '{"filter": 3}', '{"filter": ["mean"]}', '{"filter": {"x": 1}}'],
}
GOOD_DEMOS = json.dumps([{"name": "wave", "recordings": [
    {"demo": "wave", "index": 1, "ref": "wave/demo_1", "date": "2026-01-01 10:00:00",
     "duration": 2.5, "whats": ["joint_states"], "paths": ["/d/wave/demo_1_joint_states.bag"],
     "active": False}]}])


def test_window_survives_and_logs_every_bad_message(window, publisher, qtbot):
    w = window
    state = publisher("state_topic", String)
    demos = publisher("demos_topic", String)
    status = publisher("skeletal_model_status_topic", String)
    pubs = {"state_topic": state, "demos_topic": demos, "skeletal_model_status_topic": status}
    # A good state and demo list first: bad messages must not replace them.
    state.publish(String(data=allow_all(CONNECT="already connected")))
    demos.publish(String(data=GOOD_DEMOS))
    status.publish(String(data=json.dumps({"filter": "one_euro", "frame_rate": None})))
    qtbot.waitUntil(lambda: w.state.received and len(w.library.recordings) == 1
                    and w.current_filter == "one_euro", timeout=10000)
    for key, texts in BAD.items():
        topic = w.config[key]
        for text in texts:
            before = len(w.log_view.lines())
            pubs[key].publish(String(data=text))
            # The window answers each bad message with a log line naming the topic.
            qtbot.waitUntil(lambda: len(w.log_view.lines()) > before, timeout=10000)
            line = w.log_view.lines()[-1]
            assert line.startswith("[ERROR] [GUI]"), (text[:80], line)
            short = topic.rsplit("/", 2)[-2] + "/" + topic.rsplit("/", 1)[-1]
            assert short.split("/")[-1] in line or "status" in line, (text[:80], line)
            if key == "skeletal_model_status_topic":
                # Latched status problems are said once per kind: a good one in between.
                status.publish(String(data=json.dumps({"filter": "one_euro"})))
                qtbot.waitUntil(lambda: w._status_problem is None, timeout=10000)
    # Still the last good state, still working: a new good state is applied.
    assert w.state.refusal("CONNECT") == "already connected"
    assert [r.ref for r in w.library.recordings] == ["wave/demo_1"]
    assert w.current_filter == "one_euro"
    state.publish(String(data=allow_all(CONNECT="not now")))
    qtbot.waitUntil(lambda: w.state.refusal("CONNECT") == "not now", timeout=10000)
    assert not w.connect_button.isEnabled()
    assert w.isVisible()


def test_a_failing_slot_is_logged_not_raised(window, qtbot, monkeypatch):
    """Whatever a slot hits beyond the parsers (here: the table itself) is caught and logged."""
    def broken(_recordings):
        raise RuntimeError("table broke")
    monkeypatch.setattr(window.library, "set_recordings", broken)
    for _ in range(3):
        window.bridge.demos_received.emit(GOOD_DEMOS)
    qtbot.waitUntil(lambda: any("table broke" in x for x in window.log_view.lines()),
                    timeout=5000)
    said = [x for x in window.log_view.lines() if "table broke" in x]
    assert len(said) == 1 and "on_demos_text failed" in said[0]   # once, not per message
    window.bridge.state_received.emit(allow_all())
    qtbot.waitUntil(lambda: window.state.received, timeout=5000)


def test_the_gui_node_process_survives_bad_messages(roscore, rospy_node, tmp_path):
    """The real demonstration_gui process (where PyQt5 would abort) on the fixture's master."""
    env = dict(roscore)
    env.pop("PYTHONPATH", None)
    env.update({"QT_QPA_PLATFORM": "offscreen", "HOME": str(tmp_path)})
    proc = subprocess.Popen(
        [sys.executable, str(REPO / "nodes" / "demonstration_gui"), "__name:=gui_bad_messages"],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    pubs = []
    try:
        topics = ["/peppertrace/state", "/peppertrace/demos", "/skeletal_model/status"]
        pubs = [rospy_node.Publisher(t, String, queue_size=100) for t in topics]
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not all(p.get_num_connections() for p in pubs):
            assert proc.poll() is None, proc.communicate()[0][-3000:]
            time.sleep(0.1)
        assert all(p.get_num_connections() for p in pubs), "the GUI did not subscribe"
        for pub, key in zip(pubs, BAD):
            for text in BAD[key]:
                # Paced: the GUI's subscriber queues are short and would drop a burst.
                pub.publish(String(data=text))
                time.sleep(0.05)
        time.sleep(2.0)     # let every message arrive; the process must still be there
        assert proc.poll() is None, proc.communicate()[0][-3000:]
        # ...and still subscribed: it has not hung up on the master either.
        assert all(p.get_num_connections() for p in pubs)
    finally:
        for pub in pubs:
            pub.unregister()
        if proc.poll() is None:
            proc.terminate()
        out = proc.communicate(timeout=20)[0]
    assert "Traceback" not in out and "Aborted" not in out, out[-3000:]
