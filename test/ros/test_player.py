"""Replay against a real master: recorded timing, replay_finished, a safe lead-in for the arms."""
import queue
import threading
import time
from pathlib import Path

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


_made = []


@pytest.fixture(autouse=True)
def _shut_players_down():
    """Every player a test made is shut down after it: its publishers on Pepper's controller
    topics would otherwise outlive the test in this process, where a later test could take
    them for the publishers of the node it launched."""
    yield
    while _made:
        _made.pop().shutdown()


def make_player(tmp_path, **kw):
    posted = queue.Queue()
    player = BagPlayer(tmp_path / "data", display=lambda *a: None, **kw)
    player.setup(lambda trigger, **k: posted.put(trigger))
    _made.append(player)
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


def test_a_topic_replayed_again_with_another_type_is_published_as_that_type(rospy_node,
                                                                             tmp_path):
    """A replay's publishers are its own: the next replay may carry the same topic with another
    message type (another recording session), and gets it, not rospy's type mismatch."""
    from std_msgs.msg import Int32, String
    topic = "/test_player/retyped"
    write_bag(tmp_path / "data" / "first" / "demo_1_first.bag",
              [(topic, String(f"m{i}"), 10.0 + 0.05 * i) for i in range(5)])
    write_bag(tmp_path / "data" / "second" / "demo_1_second.bag",
              [(topic, Int32(i), 10.0 + 0.05 * i) for i in range(5)])
    got = []
    sub = rospy_node.Subscriber(topic, Int32, lambda m: got.append(m.data))
    player, posted = make_player(tmp_path)
    for name in ("first", "second"):
        player.start(player.resolve(name))
        assert posted.get(timeout=10) == "replay_finished"
    time.sleep(0.3)
    sub.unregister()
    player.shutdown()
    assert got == list(range(5))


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


def test_a_realsense_recording_plays_as_the_camera(rospy_node, tmp_path):
    """An old RealSense .bag (written here in librealsense's layout from the sample video's
    frames and a made depth plane) chosen for replay publishes colour, aligned depth in
    millimetres and the recorded intrinsics on the camera topics, every frame."""
    import cv2
    from sensor_msgs.msg import CameraInfo, Image
    from peppertrace.ros.realsense_bag_writer import write_realsense_bag
    video = Path(__file__).resolve().parents[2] / ".cache/samples/pose2sim/videos/cam01.mp4"
    assert video.exists(), "run 'make setup' (scripts/fetch_sample.py) for the sample video"
    cap = cv2.VideoCapture(str(video))
    frames = [cv2.resize(cap.read()[1], (135, 240)) for _ in range(8)]
    cap.release()
    depth = np.full((120, 90), 25000, np.uint16)          # 2.5 m in units of 0.1 mm
    path = tmp_path / "data" / "camera_take.bag"
    path.parent.mkdir(parents=True)
    write_realsense_bag(path, frames, [depth] * 8, fps=10, depth_scale=0.0001,
                        color_intrinsics=(160.0, 161.0, 67.0, 119.5),
                        depth_intrinsics=(80.0, 80.0, 44.5, 59.5))
    got = {"color": [], "depth": [], "info": []}
    subs = [rospy_node.Subscriber(t, cls, got[k].append, queue_size=100) for k, t, cls in (
        ("color", "/camera/color/image_raw", Image),
        ("depth", "/camera/aligned_depth_to_color/image_raw", Image),
        ("info", "/camera/color/camera_info", CameraInfo))]
    shown = []
    player = BagPlayer(tmp_path / "data", display=lambda *a: shown.append(a[-1]))
    posted = queue.Queue()
    player.setup(lambda trigger, **k: posted.put(trigger))
    try:
        rec = player.resolve(str(path))
        assert rec.camera_recording and not rec.commands_arms
        player.start(rec)
        assert posted.get(timeout=30) == "replay_finished"
        # Its publishers stay (unregistered, they would drop the frames not yet sent).
        assert "/camera/color/image_raw" in [t for t, _ in rospy_node.get_published_topics()]
        deadline = time.monotonic() + 10
        while len(got["color"]) < 8 and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(0.3)
    finally:
        for s in subs:
            s.unregister()
        player.shutdown()
    assert len(got["color"]) == len(got["depth"]) == len(got["info"]) == 8
    assert all((m.width, m.height, m.encoding) == (135, 240, "bgr8") for m in got["color"])
    assert all(m.encoding == "16UC1" and (m.width, m.height) == (135, 240) for m in got["depth"])
    mm = np.frombuffer(got["depth"][3].data, np.uint16)
    assert set(np.unique(mm)) <= {0, 2500} and (mm == 2500).mean() > 0.9
    assert list(got["info"][0].K) == pytest.approx([160.0, 0, 67.0, 0, 161.0, 119.5, 0, 0, 1])
    stamps = [m.header.stamp.to_sec() for m in got["color"]]
    assert stamps == sorted(stamps) and len(set(stamps)) == 8
    assert any("read with rosbag" in s for s in shown), shown
    assert any("8 frames played" in s for s in shown), shown


def test_a_realsense_recording_is_refused_while_a_live_camera_publishes(roscore, rospy_node,
                                                                       tmp_path):
    import subprocess
    from peppertrace.ros.player_io import _system_state
    from peppertrace.ros.realsense_bag_writer import write_realsense_bag
    path = tmp_path / "data" / "take.bag"
    path.parent.mkdir(parents=True)
    write_realsense_bag(path, [np.zeros((24, 32, 3), np.uint8)] * 2,
                        [np.full((24, 32), 2000, np.uint16)] * 2, fps=10)
    camera = subprocess.Popen(["rostopic", "pub", "-r", "1", "/camera/color/image_raw",
                               "sensor_msgs/Image", "{}", "__name:=live_camera"], env=roscore,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    player, _ = make_player(tmp_path)

    def publishers():
        return dict(_system_state()[0]).get("/camera/color/image_raw", [])
    try:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and "/live_camera" not in publishers():
            time.sleep(0.1)
        with pytest.raises(InterfaceError, match="/live_camera already publishes "
                                                 "/camera/color/image_raw"):
            player.resolve(str(path))
        # A camera killed outright stays registered at the master: it no longer counts.
        camera.kill()
        camera.wait(10)
        assert "/live_camera" in publishers()
        assert player.resolve(str(path)).camera_recording
    finally:
        camera.kill()
        camera.wait(10)
        player.shutdown()
