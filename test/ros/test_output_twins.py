"""Twins: the skeletal node and `peppertrace offline` send the same messages for the same frames.

The node is its real class (SkeletalModelNode) on a real master, fed real Image messages on
its camera topics; `peppertrace offline`'s side is its real BagWriter, read back with rosbag.
Both get the same frames: real MediaPipe landmarks of a moving person (test/data, 60 fps)
through the real arm pipeline, handed out by a pipeline stand-in that returns each frame's
result by its stamp (MediaPipe itself is not what is compared here). Every command (arms,
head, hands: each tracked part on its topic) and joint-angle message must agree: joint
names, positions, time_from_start (the speed-aware step duration), stamps.
"""
import pytest

from fed_node import BASE, FPS, Recorded, config, fed_node, frames, wait

from peppertrace.core.imitation import GROUP_NAMES as GROUPS

pytestmark = pytest.mark.ros


def _node_messages(rospy, cfg, results):
    from sensor_msgs.msg import JointState
    from trajectory_msgs.msg import JointTrajectory

    got = []
    subs = [rospy.Subscriber(topic, kind, lambda m, topic=topic: got.append((topic, m)),
                             queue_size=1000)
            for topic, kind in [(cfg[f"{g}_command_topic"], JointTrajectory) for g in GROUPS]
            + [(cfg["joint_angles_topic"], JointState)]]
    with fed_node(rospy, cfg, Recorded(results), subs) as (node, send):
        sent = 0
        for i, (t, step) in enumerate(results):
            send(t)
            # One frame at a time, and its messages received before the next: the node may
            # drop frames it has no time for, and its arm publishers keep one message only.
            wait(lambda: node.stats["processed"] == i + 1, f"frame {i} processed")
            sent += (sum(step.tracked.values()) + 1) if step.command is not None else 0
            wait(lambda: len(got) >= sent, f"the messages of frame {i}")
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
    cfg = config()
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
