"""The skeletal model's command is out before the frame's hand read begins.

The wrist-crop hand model takes ~0.3x Pose's time on one frame in two; read before the
command, it delayed every such frame's arm command (latency p95 40.8 ms against 21-30 ms
after it, README: Speed of the live skeletal model). The node is its real class on a real
master; the pipeline is fed_node's stand-in (each frame's real arm-pipeline result),
whose hand read waits until the test has seen the command on its topic.
"""
import threading

import pytest

from fed_node import Recorded, fed_node, held_setup, wait

pytestmark = pytest.mark.ros


class SlowHands(Recorded):
    """Recorded, with a hand read that waits for `release` (a slow hand model)."""

    def __init__(self, results):
        super().__init__(results)
        self.reading = threading.Event()
        self.release = threading.Event()
        self.read_done = threading.Event()
        self.calls = []

    def process(self, *args, **kwargs):
        self.calls.append(("process", kwargs.get("defer_hands")))
        return super().process(*args, **kwargs)

    def read_hands(self, hands_now=None):
        self.calls.append(("read_hands", hands_now is not None))
        self.reading.set()
        self.release.wait(60)
        self.read_done.set()


def test_the_command_is_published_before_the_hand_read(rospy_node):
    rospy = rospy_node
    cfg, results, got, sub = held_setup(rospy, "/slow_hands/enable", 1)
    pipeline = SlowHands(results)
    with fed_node(rospy, cfg, pipeline, [sub], pipeline.release.set) as (node, send):
        send(results[0][0])
        assert pipeline.reading.wait(20), "the frame's hands were never read"
        # The hand read has begun and is held: the command must already be on its way.
        wait(lambda: got or pipeline.read_done.is_set(), "the frame's arm command")
        assert got and not pipeline.read_done.is_set(), "the command waited for the hand read"
        # The node defers the read to after the command, and gates it (its time check).
        assert pipeline.calls == [("process", True), ("read_hands", True)]
