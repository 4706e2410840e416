"""The spec's demonstration_recorder unit test (section 7), automated.

The stub node drives the real recorder through a real master: RECORD a topic, START_RECORD,
three messages, STOP_RECORD, START_REPLAY of the bag. We check the bag itself, the replayed
messages and that /peppertrace/state followed the chart.
"""
import json

import pytest
import rosbag

from helpers import roslaunch, stop

pytestmark = pytest.mark.ros


def test_spec_recorder_unit_test(rospy_node, roscore, tmp_path):
    rospy = rospy_node
    from std_msgs.msg import String

    states = []
    sub = rospy.Subscriber("/peppertrace/state", String,
                           lambda m: states.append(json.loads(m.data)["states"]))
    data = tmp_path / "data"
    proc = roslaunch(roscore, "demonstration_recorder.launch", "unit_test:=true",
                     f"data_dir:={data}")
    try:
        proc.wait(90)
    finally:
        out = stop(proc)
        sub.unregister()
    assert "Unit test sequence completed." in out, out[-3000:]
    bags = sorted((data / "unit_test").glob("*.bag"))
    assert [b.name for b in bags] == ["demo_1_demonstration_recorder_unit_test.bag"]
    with rosbag.Bag(str(bags[0])) as bag:
        got = [(t, m.data) for t, m, _ in bag.read_messages()]
    assert got == [("/demonstration_recorder/unit_test", f"Unit Test Message {i}") for i in (1, 2, 3)]
    assert "Replay published ['Unit Test Message 1', 'Unit Test Message 2', 'Unit Test Message 3']" in out
    # The state topic went through the behavioural graph in order.
    seen = []
    for s in states:
        for name in ("Logger_Recording", "Logger_NotRecording", "Player_Replaying", "Player_Stopped"):
            if name in s and (not seen or seen[-1] != name):
                seen.append(name)
    order = [x for x in seen if x in ("Logger_Recording", "Player_Replaying")]
    assert order == ["Logger_Recording", "Player_Replaying"], seen
    assert all("Robot_Disconnected" in s for s in states)


def test_the_same_sequence_runs_under_rostest(tmp_path):
    import os
    import subprocess
    import sys
    from pathlib import Path

    repo = Path(__file__).resolve().parents[2]
    env = dict(os.environ, ROS_HOME=str(tmp_path), ROS_LOG_DIR=str(tmp_path / "log"),
               ROS_PACKAGE_PATH=f"{repo}:{os.environ.get('ROS_PACKAGE_PATH', '')}",
               PATH=str(Path(sys.executable).parent) + os.pathsep + os.environ["PATH"])
    env.pop("ROS_MASTER_URI", None)   # rostest starts its own master
    out = subprocess.run(["rostest", "peppertrace", "recorder_unit_test.test",
                          f"data_dir:={tmp_path / 'data'}"], env=env, capture_output=True,
                         text=True, timeout=180)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-2000:]
    assert "SUCCESS" in out.stdout and "* TESTS: 1" in out.stdout
