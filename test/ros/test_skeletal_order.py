"""The skeletal model's command is out before the frame's hand read begins.

The wrist-crop hand model takes ~0.3x Pose's time on one frame in two; read before the
command, it delayed every such frame's arm command (latency p95 40.8 ms against 21-30 ms
after it, README: Speed of the live skeletal model). The node is its real class on a real
master; the pipeline is the twins test's stand-in (each frame's real arm-pipeline result),
whose hand read waits until the test has seen the command on its topic.
"""
import threading

import pytest

from test_output_twins import BASE, Recorded, _config, _wait, frames

pytestmark = pytest.mark.ros


class SlowHands(Recorded):
    """Recorded, with a hand read that waits for `release` (a slow hand model)."""

    def __init__(self, results):
        super().__init__(results)
        self.reading = threading.Event()
        self.release = threading.Event()
        self.calls = []

    def process(self, *args, **kwargs):
        self.calls.append(("process", kwargs.get("defer_hands")))
        return super().process(*args, **kwargs)

    def read_hands(self, hands_now=None):
        self.calls.append(("read_hands", hands_now is not None))
        self.reading.set()
        self.release.wait(20)


def test_the_command_is_published_before_the_hand_read(rospy_node):
    from sensor_msgs.msg import Image
    from trajectory_msgs.msg import JointTrajectory

    from peppertrace.ros.skeletal_model import SkeletalModelNode
    rospy = rospy_node
    cfg = _config()
    cfg["enable_service"] = "/slow_hands/enable"
    results = [(t, step) for t, step in frames() if step.command is not None][:1]
    got = []
    sub = rospy.Subscriber(cfg["left_arm_command_topic"], JointTrajectory, got.append,
                           queue_size=10)
    pipeline = SlowHands(results)
    node = SkeletalModelNode(cfg, pipeline=pipeline)
    color = rospy.Publisher(cfg["color_image_topic"], Image, queue_size=10)
    depth = rospy.Publisher(cfg["depth_image_topic"], Image, queue_size=10)
    try:
        _wait(lambda: color.get_num_connections() and depth.get_num_connections()
              and sub.get_num_connections(), "the node's connections")
        t, _ = results[0]
        c = Image(height=4, width=4, encoding="bgr8", step=12, data=bytes(48))
        d = Image(height=4, width=4, encoding="16UC1", step=8, data=bytes(32))
        c.header.stamp = d.header.stamp = rospy.Time.from_sec(BASE + t)
        depth.publish(d)
        color.publish(c)
        assert pipeline.reading.wait(20), "the frame's hands were never read"
        # The hand read has begun and is held: the command must already be on its way.
        _wait(lambda: got, "the frame's arm command while its hand read is held")
        assert not pipeline.release.is_set()
        # The node defers the read to after the command, and gates it (its time check).
        assert pipeline.calls == [("process", True), ("read_hands", True)]
    finally:
        pipeline.release.set()
        node.shutdown()
        for s in (sub, color, depth, node.sub_info, node.sub_cmd, node.sub_color,
                  node.sub_depth):
            s.unregister()
