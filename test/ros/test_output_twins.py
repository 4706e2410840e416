"""Twins: the skeletal node and `peppertrace offline` send the same messages for the same frames.

The node is its real class (SkeletalModelNode) on a real master, fed real Image messages on
its camera topics; `peppertrace offline`'s side is its real BagWriter, read back with rosbag.
Both get the same frames: real MediaPipe landmarks of a moving person (test/data, 60 fps)
through the real arm pipeline, handed out by a pipeline stand-in that returns each frame's
result by its stamp (MediaPipe itself is not what is compared here). Every command (arms,
head, hands: each tracked part on its topic) and joint-angle message must agree: joint
names, positions, time_from_start (the speed-aware step duration), stamps.
"""
import time
from contextlib import contextmanager
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from peppertrace.core.imitation import GROUP_NAMES as GROUPS

pytestmark = pytest.mark.ros

DATA = Path(__file__).resolve().parents[1] / "data"
FPS = 60.0
BASE = 1000.0   # seconds: a small epoch keeps the stamps' float gaps exact


def frames():
    """(t, ImitationStep) per frame of the moving clip, through the real pipeline of every
    part; from frame 60 on the right arm's elbow and wrist are missing (that arm held)."""
    from peppertrace.core.imitation import ImitationPipeline

    world = np.load(DATA / "pose2sim_cam01_moving_world.npy").astype(float)
    vis = np.load(DATA / "pose2sim_cam01_moving_visibility.npy").astype(float)
    parts = ImitationPipeline("mean", FPS, speed_fraction=0.5)
    out = []
    for i, points in enumerate(world):
        t = i / FPS
        points = points.copy()
        if i >= 60:
            points[[14, 16]] = np.nan
        out.append((t, parts.step(None if np.isnan(points).all() else points, t, vis[i])))
    return out


class Recorded:
    """Stands in for io.skeletal.SkeletalPipeline: each frame's result, found by its stamp."""

    filter_name = "mean"
    last_inference_s = 0.0
    estimator = SimpleNamespace(model="recorded", threads=1, chooser=None)
    counts = {"frames": 0, "tracked": 0, "clamped": 0, "speed_limited": 0, "refused": 0}

    def __init__(self, results):
        self.results = {round(BASE + t, 6): step for t, step in results}

    def filter_names(self):
        return ["mean"]

    def reset(self, rate_hz=None, pose=None):
        pass

    def process(self, img, stamp, depth=None, scale=None, intrinsics=None, order="bgr",
                hands_now=None, defer_hands=False):
        from peppertrace.io.skeletal import FrameResult

        step = self.results[round(stamp, 6)]
        return FrameResult(pose=object(), points=None, mode="depth", step=step, problem=None)

    def read_hands(self, hands_now=None):
        pass   # recorded steps carry their hands already

    def close(self):
        pass


def _config():
    from peppertrace.core import skeletal_config
    from peppertrace.paths import config_dir

    cfg = dict(skeletal_config.load(config_dir() / "skeletal_model.yaml"))
    for key, value in list(cfg.items()):
        if key.endswith("_topic") or key == "enable_service":
            cfg[key] = "/twin" + value
    cfg.update(start_enabled=True, speed_fraction=0.5, command_time_s=0.0)
    return cfg


def _wait(cond, what, timeout=20.0):
    deadline = time.monotonic() + timeout
    while not cond():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.005)


@contextmanager
def _fed_node(rospy, cfg, pipeline, subs, release=None):
    """The real node around `pipeline`, once its camera topics and `subs` are connected:
    yields (node, send), `send(t)` publishing one tiny depth and colour frame stamped
    BASE + t. Everything is shut down and unregistered after; `release()` first, when given
    (a held pipeline must let the node's worker go before it is shut down)."""
    from sensor_msgs.msg import Image

    from peppertrace.ros.skeletal_model import SkeletalModelNode

    node = SkeletalModelNode(cfg, pipeline=pipeline)
    color = rospy.Publisher(cfg["color_image_topic"], Image, queue_size=10)
    depth = rospy.Publisher(cfg["depth_image_topic"], Image, queue_size=10)

    def send(t):
        c = Image(height=4, width=4, encoding="bgr8", step=12, data=bytes(48))
        d = Image(height=4, width=4, encoding="16UC1", step=8, data=bytes(32))
        c.header.stamp = d.header.stamp = rospy.Time.from_sec(BASE + t)
        depth.publish(d)
        color.publish(c)

    try:
        _wait(lambda: color.get_num_connections() and depth.get_num_connections()
              and all(s.get_num_connections() for s in subs), "the node's connections")
        yield node, send
    finally:
        if release is not None:
            release()
        node.shutdown()
        node.srv.shutdown()
        for s in list(subs) + [color, depth, node.sub_info, node.sub_cmd, node.sub_color,
                               node.sub_depth]:
            s.unregister()


def _node_messages(rospy, cfg, results):
    from sensor_msgs.msg import JointState
    from trajectory_msgs.msg import JointTrajectory

    got = []
    subs = [rospy.Subscriber(topic, kind, lambda m, topic=topic: got.append((topic, m)),
                             queue_size=1000)
            for topic, kind in [(cfg[f"{g}_command_topic"], JointTrajectory) for g in GROUPS]
            + [(cfg["joint_angles_topic"], JointState)]]
    with _fed_node(rospy, cfg, Recorded(results), subs) as (node, send):
        sent = 0
        for i, (t, step) in enumerate(results):
            send(t)
            # One frame at a time, and its messages received before the next: the node may
            # drop frames it has no time for, and its arm publishers keep one message only.
            _wait(lambda: node.stats["processed"] == i + 1, f"frame {i} processed")
            sent += (sum(step.tracked.values()) + 1) if step.command is not None else 0
            _wait(lambda: len(got) >= sent, f"the messages of frame {i}")
    return got


def _offline_messages(tmp_path, cfg, results):
    import rosbag

    from peppertrace.apps.offline import BagWriter

    writer = BagWriter(tmp_path / "trajectory.bag", cfg, BASE)
    for t, step in results:
        writer.frame(t, step.command, step.tracked)
    writer.close()
    with rosbag.Bag(str(tmp_path / "trajectory.bag")) as bag:
        return [(topic, msg) for topic, msg, _ in bag.read_messages()]


def _by_topic(messages):
    out = {}
    for topic, msg in messages:
        out.setdefault(topic, []).append(msg)
    return out


def test_node_and_offline_send_the_same_messages_for_the_same_frames(rospy_node, tmp_path):
    results = frames()
    tracked = sum(step.command is not None for _, step in results)
    assert tracked > 50   # a real moving person, mostly tracked
    per_part = {g: sum(step.tracked[g] for _, step in results) for g in GROUPS}
    assert per_part["right_arm"] < per_part["left_arm"]   # the right arm hidden from frame 60
    cfg = _config()
    node = _by_topic(_node_messages(rospy_node, cfg, results))
    offline = _by_topic(_offline_messages(tmp_path, cfg, results))
    expected = {cfg["joint_angles_topic"]: tracked}
    expected.update({cfg[f"{g}_command_topic"]: n for g, n in per_part.items() if n})
    assert sorted(node) == sorted(offline) == sorted(expected)
    for topic in node:
        assert len(node[topic]) == len(offline[topic]) == expected[topic], topic
        for a, b in zip(node[topic], offline[topic]):
            if hasattr(a, "points"):
                assert a.joint_names == b.joint_names
                assert a.points[0].positions == pytest.approx(b.points[0].positions, abs=1e-12)
                # Durations are whole nanoseconds; the camera rate behind them may differ in
                # the last float bit (which frames' stamps it was taken over).
                assert abs((a.points[0].time_from_start
                            - b.points[0].time_from_start).to_nsec()) <= 1
            else:
                assert a.name == b.name and a.header.stamp == b.header.stamp
                assert a.position == pytest.approx(b.position, abs=1e-12)
    steps = [m.points[0].time_from_start.to_sec() for m in node[cfg["left_arm_command_topic"]]]
    # The speed-aware rule shows: never less than a frame period, longer for big steps.
    assert min(steps) >= 1.0 / FPS - 1e-9 and max(steps) > 1.5 / FPS
