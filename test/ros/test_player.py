"""Replay against a real master: recorded timing, replay_finished, a safe lead-in for the arms."""
import queue
import threading
import time

import numpy as np
import pytest
import rosbag

from peppertrace.core import recordings as lib
from peppertrace.core.interfaces import InterfaceError
from peppertrace.core.pepper import (ARM_COMMAND_TOPICS, ARM_JOINTS, LEFT_ARM_JOINTS, MAX_VELOCITY,
                                     REST_POSTURE)
from peppertrace.ros.bag_info import bag_summary
from peppertrace.ros.player import BagPlayer

pytestmark = pytest.mark.ros


def write_bag(path, messages):
    import rospy
    path.parent.mkdir(parents=True, exist_ok=True)
    with rosbag.Bag(str(path), "w") as bag:
        for topic, msg, t in messages:
            bag.write(topic, msg, rospy.Time.from_sec(t))
    return path


def make_player(tmp_path, **kw):
    posted = queue.Queue()
    player = BagPlayer(tmp_path / "data", display=lambda *a: None, **kw)
    player.setup(lambda trigger, **k: posted.put(trigger))
    return player, posted


def test_replays_a_plain_topic_at_its_timing(rospy_node, tmp_path):
    from std_msgs.msg import String
    topic = "/test_player/plain"
    write_bag(tmp_path / "data" / "unit_test" / "demo_1_test_player_plain.bag",
              [(topic, String(f"m{i}"), 1000.0 + 0.05 * i) for i in range(20)])
    got = []
    sub = rospy_node.Subscriber(topic, String, lambda m: got.append((time.monotonic(), m.data)))
    player, posted = make_player(tmp_path)
    rec = player.resolve("unit_test")
    assert rec.topics == [topic] and not rec.commands_arms
    assert rec.duration == pytest.approx(0.95)
    assert player.resolve("unit_test/demo_1").paths == rec.paths
    assert player.resolve(rec.paths[0]).path == rec.paths[0]
    player.start(rec)
    assert posted.get(timeout=10) == "replay_finished"
    time.sleep(0.1)
    sub.unregister()
    assert [d for _, d in got] == [f"m{i}" for i in range(20)]
    span = got[-1][0] - got[0][0]
    # Recorded timing, not as fast as possible (the recording spans 0.95 s).
    assert span > 0.6
    [demo] = lib.list_demos(tmp_path / "data", info_of=bag_summary)
    assert demo.recordings[0].duration == pytest.approx(0.95)
    assert demo.recordings[0].topics == [topic] and demo.recordings[0].messages == 20


def test_stop_ends_the_replay_early_without_finishing(rospy_node, tmp_path):
    from std_msgs.msg import String
    topic = "/test_player/long"
    write_bag(tmp_path / "data" / "long" / "demo_1_long.bag",
              [(topic, String(f"m{i}"), 10.0 + 0.05 * i) for i in range(60)])
    got = []
    sub = rospy_node.Subscriber(topic, String, lambda m: got.append(m.data))
    player, posted = make_player(tmp_path)
    player.start(player.resolve("long"))
    with pytest.raises(InterfaceError, match="already replaying"):
        player.start(player.resolve("long"))
    time.sleep(0.5)
    player.stop()
    assert not player.is_playing()
    n = len(got)
    time.sleep(0.3)
    sub.unregister()
    assert 0 < n == len(got) < 60
    assert posted.empty()


def test_resolve_names_the_fix(rospy_node, tmp_path):
    player, _ = make_player(tmp_path)
    with pytest.raises(InterfaceError, match="LIST_DEMOS"):
        player.resolve("nothing_here")
    with pytest.raises(InterfaceError, match="not allowed"):
        player.resolve("../etc")
    with pytest.raises(InterfaceError, match="outside the data directory"):
        player.resolve("../../x.bag")
    broken = tmp_path / "data" / "bad" / "demo_1_x.bag"
    broken.parent.mkdir(parents=True)
    broken.write_bytes(b"not a bag at all")
    with pytest.raises(InterfaceError, match="cannot read"):
        player.resolve("bad")
    (tmp_path / "data" / "bad" / "demo_2_x.bag.active").write_bytes(b"")
    with pytest.raises(InterfaceError, match="reindex"):
        player.resolve(str(tmp_path / "data" / "bad" / "demo_2_x.bag"))


def test_arm_replay_leads_in_from_the_current_pose_at_safe_speed(rospy_node, tmp_path):
    from sensor_msgs.msg import JointState
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
    rest = np.array([REST_POSTURE[j] for j in ARM_JOINTS])
    stop = threading.Event()
    js_pub = rospy_node.Publisher("/joint_states", JointState, queue_size=5)

    def fake_robot():
        while not stop.is_set():
            js_pub.publish(JointState(name=list(ARM_JOINTS), position=list(rest)))
            time.sleep(0.02)
    threading.Thread(target=fake_robot, daemon=True).start()

    left = ARM_COMMAND_TOPICS["left"]
    q_first = rest[:5] + np.array([-0.6, 0.4, 0.5, -0.4, 0.8])
    recorded = []
    for i in range(10):
        q = q_first + 0.002 * i
        point = JointTrajectoryPoint(positions=list(q), time_from_start=rospy_node.Duration(0.02))
        recorded.append((left, JointTrajectory(joint_names=list(LEFT_ARM_JOINTS), points=[point]),
                         50.0 + 0.02 * i))
    write_bag(tmp_path / "data" / "wave" / "demo_1_pepper_dcm_LeftArm_controller_command.bag",
              recorded)
    commands = []
    sub = rospy_node.Subscriber(left, JointTrajectory, lambda m: commands.append(m))
    fraction, rate = 0.5, 50.0
    player, posted = make_player(tmp_path, speed_fraction=fraction, rate_hz=rate,
                                 min_lead_in_s=0.3)
    try:
        rec = player.resolve("wave")
        assert rec.commands_arms and rec.arm_topics == {"left": left}
        deadline = time.monotonic() + 5
        while not player.current_pose() and time.monotonic() < deadline:
            time.sleep(0.02)
        player.start(rec)
        assert posted.get(timeout=10) == "replay_finished"
        time.sleep(0.1)
    finally:
        stop.set()
        sub.unregister()
    qs = np.array([m.points[0].positions for m in commands])
    assert all(list(m.joint_names) == list(LEFT_ARM_JOINTS) for m in commands)
    assert len(qs) > 10                                  # a lead-in came first
    vmax = np.array([MAX_VELOCITY[j] for j in LEFT_ARM_JOINTS])
    steps = np.abs(np.diff(np.vstack([rest[:5], qs]), axis=0))
    assert np.all(steps <= vmax * fraction / rate + 1e-9)
    assert np.allclose(qs[0], rest[:5], atol=0.02)       # starts where the arm is
    assert np.allclose(qs[-10:], [q_first + 0.002 * i for i in range(10)])


def test_arm_replay_needs_a_known_pose(rospy_node, tmp_path):
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
    left = ARM_COMMAND_TOPICS["left"]
    point = JointTrajectoryPoint(positions=[0.0] * 5)
    write_bag(tmp_path / "data" / "w" / "demo_1_left.bag",
              [(left, JointTrajectory(joint_names=list(LEFT_ARM_JOINTS), points=[point]), 5.0)])
    player, _ = make_player(tmp_path, pose_max_age_s=0.0)
    with pytest.raises(InterfaceError, match="connect the robot"):
        player.start(player.resolve("w"))
