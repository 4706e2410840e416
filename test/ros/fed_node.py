"""The real skeletal node fed by a pipeline stand-in, for the node's output tests
(test_output_twins, test_skeletal_order, test_skeletal_disable).

`frames()` gives real arm-pipeline results of a moving person (test/data, 60 fps);
`Recorded` stands in for the pipeline and hands out each frame's result by its stamp;
`config()` is the node's config on /twin topics (`held_setup()` adds what the tests that
hold the pipeline share); `fed_node()` runs the real
SkeletalModelNode around a pipeline on the test's master and sends it tiny frames.
"""
import time
from contextlib import contextmanager
from pathlib import Path
from types import SimpleNamespace

import numpy as np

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


def config():
    """skeletal_model.yaml with every topic and the enable service under /twin, enabled."""
    from peppertrace.core import skeletal_config
    from peppertrace.paths import config_dir

    cfg = dict(skeletal_config.load(config_dir() / "skeletal_model.yaml"))
    for key, value in list(cfg.items()):
        if key.endswith("_topic") or key == "enable_service":
            cfg[key] = "/twin" + value
    cfg.update(start_enabled=True, speed_fraction=0.5, command_time_s=0.0)
    return cfg


def held_setup(rospy, service, count, queue_size=10):
    """For a test that holds the pipeline: config() with the enable service at `service`
    (one of its own), the first `count` frames with a command, and every left-arm command
    the node sends: (cfg, results, got, subscriber)."""
    from trajectory_msgs.msg import JointTrajectory

    cfg = config()
    cfg["enable_service"] = service
    results = [(t, step) for t, step in frames() if step.command is not None][:count]
    got = []
    sub = rospy.Subscriber(cfg["left_arm_command_topic"], JointTrajectory, got.append,
                           queue_size=queue_size)
    return cfg, results, got, sub


def wait(cond, what, timeout=20.0):
    """Poll `cond` every 5 ms; fail naming `what` after `timeout` s."""
    deadline = time.monotonic() + timeout
    while not cond():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.005)


@contextmanager
def fed_node(rospy, cfg, pipeline, subs, release=None):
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
        wait(lambda: color.get_num_connections() and depth.get_num_connections()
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

