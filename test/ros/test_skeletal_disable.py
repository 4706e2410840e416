"""No arm command from a frame that finishes after the skeletal model was disabled.

A slow inference (a loaded machine: a second or more per frame) used to publish its command
after STOP_DEMONSTRATE, into the replay's lead-in that the statechart started next: two
sources commanding the arms. The node is its real class on a real master; the pipeline is
fed_node's stand-in (each frame's real arm-pipeline result), held inside `process`
until the disable has been answered.
"""
import threading
import time

import pytest

from fed_node import Recorded, fed_node, held_setup, wait

pytestmark = pytest.mark.ros


class Held(Recorded):
    """Recorded, but `process` waits for `release` (a slow inference)."""

    def __init__(self, results):
        super().__init__(results)
        self.entered = threading.Event()
        self.release = threading.Event()

    def process(self, *args, **kwargs):
        self.entered.set()
        self.release.wait(20)
        return super().process(*args, **kwargs)


def test_frame_finished_after_disable_sends_nothing(rospy_node):
    from std_srvs.srv import SetBool

    rospy = rospy_node
    cfg, results, got, sub = held_setup(rospy, "/held/enable", 3, queue_size=100)
    pipeline = Held(results)
    with fed_node(rospy, cfg, pipeline, [sub], pipeline.release.set) as (node, send):
        send(results[0][0])
        assert pipeline.entered.wait(20), "the frame never reached the pipeline"
        rospy.wait_for_service(cfg["enable_service"], 10)
        assert rospy.ServiceProxy(cfg["enable_service"], SetBool)(False).success
        pipeline.release.set()
        wait(lambda: node.stats["stale"] >= 1 or got, "the late frame's outcome")
        time.sleep(0.5)
        assert got == [], f"{len(got)} arm command(s) after the disable"
        assert node.stats["stale"] == 1
