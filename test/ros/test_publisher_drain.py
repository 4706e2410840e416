"""A replay's publishers let their queued messages out before they are unregistered: rospy
drops what its sending threads have not written yet when a publisher closes (a camera
replay's last colour frame went missing on a loaded machine)."""
import threading
import time

from std_msgs.msg import String

from peppertrace.ros.camera_replay import let_queued_messages_out

BIG = "x" * 2_000_000      # beyond loopback's socket buffers: the sender has to wait


def _send(rospy, topic, drain):
    got, done = [], threading.Event()

    def slow(msg):      # a busy subscriber: reads the next message only after this
        time.sleep(0.05)
        got.append(msg.data[:3])
        if len(got) == 8:
            done.set()

    sub = rospy.Subscriber(topic, String, slow, queue_size=100, buff_size=2 ** 24)
    pub = rospy.Publisher(topic, String, queue_size=100)
    deadline = time.monotonic() + 10
    while pub.get_num_connections() == 0 and time.monotonic() < deadline:
        time.sleep(0.02)
    for i in range(8):
        pub.publish(String(data=f"{i:03d}" + BIG))
    if drain:
        let_queued_messages_out([pub], timeout_s=5.0)
    pub.unregister()
    done.wait(3.0)
    sub.unregister()
    return got


def test_every_queued_message_arrives_when_the_publisher_lets_them_out(rospy_node):
    got = _send(rospy_node, "/peppertrace_test/drain", drain=True)
    assert got == [f"{i:03d}" for i in range(8)]


def test_without_it_rospy_drops_what_is_still_queued(rospy_node):
    """The reason for it: the same eight messages, unregistered at once."""
    got = _send(rospy_node, "/peppertrace_test/no_drain", drain=False)
    assert len(got) < 8
