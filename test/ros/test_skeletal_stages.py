"""The skeletal node's stage timings and its feed, seen from outside (issue 15 item 3).

The real node on a real master, fed a real photo of a person (rgb8, as a RealSense sends
it) with a made depth plane: its status tells each stage's time, the work outside inference
and the thread chooser's measurements; its feed comes scaled down to feed_width, in BGR,
with the stamp of the frame it shows.
"""
import json
import math
import os
import sys
import time
from pathlib import Path

import cv2
import numpy as np
import pytest

from helpers import node_env, stop, wait_until

pytestmark = pytest.mark.ros
REPO = Path(__file__).resolve().parents[2]
PHOTO = "/usr/share/doc/opencv-doc/examples/data/messi5.jpg"
FRAMES = 12


def image_msg(array, encoding, stamp):
    from sensor_msgs.msg import Image
    a = np.ascontiguousarray(array)
    msg = Image(height=a.shape[0], width=a.shape[1], encoding=encoding, is_bigendian=0,
                step=a.strides[0], data=a.tobytes())
    msg.header.stamp = stamp
    return msg


def test_status_times_every_stage_and_the_feed_is_scaled_down(roscore, rospy_node, tmp_path):
    import subprocess
    from sensor_msgs.msg import Image
    from std_msgs.msg import String

    from peppertrace.core.stage_timing import OVERHEAD, STAGES
    rospy = rospy_node
    log = open(tmp_path / "skeletal.log", "w")
    node = subprocess.Popen([sys.executable, str(REPO / "nodes" / "skeletal_model"),
                             "_start_enabled:=true", "_feed_width:=320", "_feed_rate_hz:=20"],
                            env=node_env(roscore), stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)
    node.log_path = str(tmp_path / "skeletal.log")
    status, feed = [], []
    subs = [rospy.Subscriber("/skeletal_model/status", String,
                             lambda m: status.append(json.loads(m.data))),
            rospy.Subscriber("/mediapipe/image_feed", Image, feed.append, queue_size=50)]
    pub_c = rospy.Publisher("/camera/color/image_raw", Image, queue_size=5)
    pub_d = rospy.Publisher("/camera/aligned_depth_to_color/image_raw", Image, queue_size=5)
    bgr = cv2.resize(cv2.imread(PHOTO), (640, 424))
    depth = np.full(bgr.shape[:2], 2500, np.uint16)
    stamps = []
    try:
        wait_until(lambda: pub_c.get_num_connections() and pub_d.get_num_connections()
                   and subs[1].get_num_connections() and status, 90, "the node's connections")
        for _ in range(FRAMES):
            stamp = rospy.Time.now()
            stamps.append(stamp.to_nsec())
            pub_d.publish(image_msg(depth, "16UC1", stamp))
            pub_c.publish(image_msg(bgr[..., ::-1], "rgb8", stamp))
            time.sleep(0.3)
        wait_until(lambda: status and status[-1].get("processed", 0) >= FRAMES - 2
                   and feed, 30, "the frames processed and a feed image")
        time.sleep(1.2)   # one more status, with the last frames' figures
        last = status[-1]
    finally:
        for s in subs + [pub_c, pub_d]:
            s.unregister()
        out = stop(node)
    assert "Traceback" not in out, out[-3000:]
    timing, over = last["timing_ms"], last["overhead"]
    assert set(timing) == set(STAGES)
    assert timing["inference"]["mean"] > 0 and timing["frame"]["mean"] >= timing["inference"]["mean"]
    # receive: the node deserialised both images (the time is small but measured).
    assert timing["receive"]["mean"] > 0 and timing["convert"]["mean"] == 0.0   # rgb8: as is
    assert set(over["stages_ms"]) == set(OVERHEAD) and over["target"] == 0.10
    assert math.isfinite(over["share"]) and over["share"] > 0
    assert over["stages_ms"]["feed"] > 0, "the feed images' time is charged to the frames"
    totals = last["stage_totals_s"]
    assert totals["frames"] == last["processed"]
    assert totals["inference"] == pytest.approx(last["inference_s"], rel=1e-6)
    if len(os.sched_getaffinity(0)) > 1:   # a chooser only where there are two counts
        choice = last["thread_choice"]
        assert choice["checks"] >= 1 and "1" in choice["measured_ms"]
        assert last["inference_threads"] in (1, len(os.sched_getaffinity(0)))
    # 0.3 s between frames leaves the hand model time: it read hands (each once in 4 frames).
    reads = last["hand_reads"]
    assert 1 <= reads["tried"] <= FRAMES // 2 and 0 <= reads["found"] <= reads["tried"]
    # The feed: 320 wide, the photo's aspect, BGR like the photo, a frame's own stamp.
    img = feed[-1]
    assert (img.width, img.height, img.encoding) == (320, 212, "bgr8")
    assert img.header.stamp.to_nsec() in stamps
    pixels = np.frombuffer(img.data, np.uint8).reshape(212, 320, 3).astype(float)
    small = cv2.resize(bgr, (320, 212), interpolation=cv2.INTER_AREA).astype(float)
    # Mostly the photo (lines and dots cover a little of it), not its channels swapped.
    same = np.mean(np.all(np.abs(pixels - small) < 12, axis=2))
    assert same > 0.8, same
    assert np.mean(np.abs(pixels - small[..., ::-1])) > np.mean(np.abs(pixels - small))
    drawn = np.all(pixels == (0, 220, 0), axis=2) | np.all(pixels == (0, 0, 255), axis=2)
    assert drawn.sum() > 20, "no skeleton drawn on the feed"
