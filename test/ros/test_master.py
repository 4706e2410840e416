"""The roscore fixture gives a real master on a private port with logs in a temp dir."""
import os
import subprocess

import pytest

pytestmark = pytest.mark.ros


def test_master_is_private_and_answers(roscore):
    assert roscore["ROS_MASTER_URI"] != "http://localhost:11311"
    out = subprocess.run(["rosnode", "list"], env=roscore, capture_output=True, text=True)
    assert out.returncode == 0 and "/rosout" in out.stdout
    assert os.environ["ROS_LOG_DIR"] == roscore["ROS_LOG_DIR"]


def test_topic_round_trip(rospy_node):
    rospy = rospy_node
    from std_msgs.msg import String

    got = []
    sub = rospy.Subscriber("/peppertrace_test/echo", String, lambda m: got.append(m.data))
    pub = rospy.Publisher("/peppertrace_test/echo", String, queue_size=10)
    deadline = rospy.Time.now() + rospy.Duration(5)
    while pub.get_num_connections() == 0 and rospy.Time.now() < deadline:
        rospy.sleep(0.05)
    pub.publish("hello")
    while not got and rospy.Time.now() < deadline:
        rospy.sleep(0.05)
    sub.unregister()
    assert got == ["hello"]
