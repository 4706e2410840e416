"""Data logger against a real master: nothing lost, bags closed, N counts up, crashes recovered."""
import os
import queue
import signal
import time

import pytest
import rosbag

from peppertrace.core.interfaces import InterfaceError
from peppertrace.ros.data_logger import RosbagDataLogger

pytestmark = pytest.mark.ros


def make_logger(tmp_path, **kw):
    logs = queue.Queue()
    logger = RosbagDataLogger(tmp_path / "data", demo_name="unit_test",
                              display=lambda *a: logs.put(a), **kw)
    logger.setup(lambda *a, **k: None)
    assert logger.recovery_done.wait(10)
    return logger, logs


def test_records_exactly_what_was_published_and_counts_up(rospy_node, tmp_path):
    from std_msgs.msg import String
    topic = "/demonstration_recorder/unit_test"
    pub = rospy_node.Publisher(topic, String, queue_size=200)
    logger, logs = make_logger(tmp_path)
    assert logger.set_topics([topic, "measured_angles"]) == [topic, "/joint_states"]
    assert not logger.records_arm_commands()
    paths = logger.start_recording()
    data = tmp_path / "data" / "unit_test"
    assert paths == [str(data / "demo_1_demonstration_recorder_unit_test.bag"),
                     str(data / "demo_1_joint_states.bag")]
    # start_recording returned only once the recorder was connected to our publisher.
    assert pub.get_num_connections() >= 1
    for i in range(150):
        pub.publish(String(f"message {i}"))
        time.sleep(0.02)
    written = logger.stop_recording()
    assert written == paths and logger.last_ref == "unit_test/demo_1"
    assert not any(p.name.endswith(".active") for p in data.iterdir())
    with rosbag.Bag(paths[0]) as bag:
        got = [m.message.data for m in bag.read_messages()]
    assert got == [f"message {i}" for i in range(150)]
    assert logger.last_counts[paths[1]] == 0
    assert any("nothing was published on /joint_states" in t for _, _, t in list(logs.queue))

    first = os.stat(paths[0])
    second = logger.start_recording()
    assert second[0].endswith("demo_2_demonstration_recorder_unit_test.bag")
    pub.publish(String("again"))
    time.sleep(0.1)
    logger.stop_recording()
    again = os.stat(paths[0])
    assert (again.st_size, again.st_mtime_ns) == (first.st_size, first.st_mtime_ns)
    # A fresh logger (a new session) continues the numbering.
    logger2, _ = make_logger(tmp_path)
    logger2.set_topics([topic])
    third = logger2.start_recording(name="other")
    assert third[0].endswith("other/demo_1_demonstration_recorder_unit_test.bag")
    logger2.stop_recording()
    logger2.set_topics([topic])
    fourth = logger2.start_recording()
    assert fourth[0].endswith("unit_test/demo_3_demonstration_recorder_unit_test.bag")
    logger2.stop_recording()


def test_wrong_use_is_refused_with_the_fix(rospy_node, tmp_path):
    logger, _ = make_logger(tmp_path)
    with pytest.raises(InterfaceError, match="RECORD"):
        logger.start_recording()
    with pytest.raises(InterfaceError, match="not recording"):
        logger.stop_recording()
    with pytest.raises(InterfaceError, match="estimated_angles, measured_angles"):
        logger.set_topics(["elbows"])
    logger.set_topics(["estimated_angles"])
    assert logger.records_arm_commands()
    for bad in ["../escape", "a/b", "", ".."]:
        with pytest.raises(InterfaceError, match="not allowed"):
            logger.start_recording(name=bad)
    assert sorted(os.listdir(tmp_path)) == ["data"]
    with pytest.raises(InterfaceError, match="demo_name"):
        RosbagDataLogger(tmp_path, demo_name="../x")


def test_killed_recorder_is_recovered_on_next_setup(rospy_node, tmp_path):
    from std_msgs.msg import String
    topic = "/test_logger/crash"
    pub = rospy_node.Publisher(topic, String, queue_size=200)
    logger, _ = make_logger(tmp_path)
    logger.set_topics([topic])
    [path] = logger.start_recording()
    payload = "x" * 1000           # several 16 KB chunks, so some are complete when killed
    for i in range(80):
        pub.publish(String(f"{i} {payload}"))
        time.sleep(0.01)
    time.sleep(0.3)
    rec = logger._recorders[0]
    os.kill(rec.proc.pid, signal.SIGKILL)
    rec.proc.wait()
    logger._recorders = []          # the node died with it
    assert os.path.exists(path + ".active") and not os.path.exists(path)

    fresh, logs = make_logger(tmp_path)
    [(recovered, count)] = fresh.recovered
    assert str(recovered) == path and os.path.exists(path)
    assert not os.path.exists(path + ".active")
    assert not [p for p in os.listdir(os.path.dirname(path)) if "orig" in p]
    with rosbag.Bag(path) as bag:
        kept = [int(m.message.data.split()[0]) for m in bag.read_messages()]
    assert 0 < count <= 80 and len(kept) == count and kept == list(range(count))
    level, component, text = logs.get(timeout=1)
    assert (level, component) == ("INFO", "Data Logger")
    assert path in text and f"kept {count} messages" in text
    # The recovered recording still counts: the next one is demo_2.
    fresh.set_topics([topic])
    assert "demo_2_" in fresh.start_recording()[0]
    fresh.stop_recording()
