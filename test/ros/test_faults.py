"""Fault tests of the running system (issue 8): real master, real nodes, real MediaPipe.

Each test breaks one part the way it breaks in the field (a camera that stops, a robot
bring-up that dies, a `rosbag record` killed with SIGKILL, frames that are wrong) and checks
what the user sees (/peppertrace/state, /gui/system_logs, /skeletal_model/status) and what
the robot gets (the arm controller topics, pepper_sim's /joint_states).
The camera is the stub camera node on a real photo (opencv-doc's messi5.jpg, a man with his
arms out) with a made constant depth plane; the robot is pepper_sim, started by the recorder
itself (CONNECT,sim).
"""
import math
import os
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import rosbag

from helpers import stop, wait_until
from system_watch import (LEFT, PHOTO, RIGHT, alive, connect_sim, find_child, kill, recorder,
                          start_node, stub_camera)

pytestmark = pytest.mark.ros


# --- the camera stops mid-demonstration ------------------------------------------------------
def test_camera_lost_mid_demonstration_holds_the_pose_and_resumes(roscore, watch, tmp_path):
    skel = start_node(roscore, "skeletal_model", log=tmp_path / "skeletal.log")
    rec = recorder(roscore, tmp_path / "data")
    cam = stub_camera(roscore, tmp_path, "stub_camera_a")
    cam2 = None
    try:
        connect_sim(watch, rec)
        wait_until(lambda: watch.status().get("received", 0) > 0, 60,
                   "frames at the skeletal model")
        watch.send("START_DEMONSTRATE")
        watch.wait_state("Robot_Connected_Demonstrating_Tracking", 60)
        wait_until(lambda: len(watch.get(LEFT)) >= 5, 30, "arm commands while tracking")
        time.sleep(1.0)  # the arms reach the photo's pose

        cam.send_signal(signal.SIGKILL)     # the camera driver dies: no goodbye, no more frames
        cam.wait(5)
        t_dead = time.monotonic()
        # camera_timeout_s is 1 s; the margin is for a loaded machine (how soon: printed).
        watch.wait_state("Robot_Connected_Demonstrating_CameraLost", 15)
        lost_after = time.monotonic() - t_dead
        print(f"camera lost shown {lost_after:.2f} s after the camera died")
        # The recorder's own frame watcher and the skeletal model both tell: either may be first.
        wait_until(lambda: any("[Skeletal Model] camera lost" in l for l in watch.logs(t_dead)),
                   15, "the skeletal model's camera lost message")
        wait_until(lambda: "camera_lost" in [m.data for m in watch.get(
            "/peppertrace/skeletal_model/events", t_dead)], 15, "the camera_lost event")
        # Holding: no command reaches the arms and pepper_sim's arms do not move.
        t_hold = time.monotonic()
        time.sleep(2.0)
        late = watch.times(LEFT, t_hold) + watch.times(RIGHT, t_hold)
        assert late == [], (f"{len(late)} arm commands {[round(t - t_dead, 2) for t in late]} s "
                            f"after the camera died; status {watch.status()}")
        held = watch.arm_positions(t_hold)
        assert len(held) > 20, "pepper_sim publishes /joint_states at 50 Hz"
        assert np.all(np.isfinite(held))
        # pepper_sim may still finish the last commanded step (speed-limited): under 0.6 deg.
        assert np.ptp(held, axis=0).max() < 0.01, np.ptp(held, axis=0)
        assert watch.in_state("Robot_Connected_Demonstrating_CameraLost")

        t_back = time.monotonic()
        cam2 = stub_camera(roscore, tmp_path, "stub_camera_b")
        try:
            watch.wait_state("Robot_Connected_Demonstrating_Tracking", 30)
        except AssertionError as exc:
            raise AssertionError(f"{exc}; logs since the camera came back: "
                                 f"{watch.logs(t_back)}") from None
        wait_until(lambda: len(watch.get(LEFT, t_back)) >= 3 and len(watch.get(RIGHT, t_back)) >= 3,
                   30, "arm commands again")
        for m in watch.get(LEFT, t_back) + watch.get(RIGHT, t_back):
            assert all(math.isfinite(v) for v in m.points[0].positions)
        assert any("[Skeletal Model] camera back" in l for l in watch.logs(t_back))
        # Depth came back with the colour: the frames after the gap are depth frames too.
        assert not [l for l in watch.logs(t_back) if "mode world" in l], watch.logs(t_back)
        assert watch.status()["mode"] == "depth"
    finally:
        for p in (cam, cam2):
            if p is not None:
                kill(p)
        out = stop(rec)
        kill(skel)
    assert "Traceback" not in out, out[-3000:]
    assert "Traceback" not in Path(skel.log_path).read_text()


# --- the robot's bring-up dies mid-replay ---------------------------------------------------
def write_arm_replay(directory, seconds=8.0, rate=20.0):
    """A recording of both arm controller topics: a slow wave about the rest pose."""
    import rospy
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    from peppertrace.core.pepper import LEFT_ARM_JOINTS, REST_VECTOR, RIGHT_ARM_JOINTS
    directory.mkdir(parents=True)
    paths = {LEFT: directory / "demo_1_pepper_dcm_LeftArm_controller_command.bag",
             RIGHT: directory / "demo_1_pepper_dcm_RightArm_controller_command.bag"}
    t0 = 1_700_000_000.0
    for topic, names, sl in ((LEFT, LEFT_ARM_JOINTS, slice(0, 5)),
                             (RIGHT, RIGHT_ARM_JOINTS, slice(5, 10))):
        with rosbag.Bag(str(paths[topic]), "w") as bag:
            for i in range(int(seconds * rate)):
                t = i / rate
                q = REST_VECTOR[sl].copy()
                q[0] -= 0.4 + 0.3 * math.sin(2 * math.pi * 0.25 * t)   # shoulder pitch: arm up
                msg = JointTrajectory(joint_names=list(names))
                msg.header.stamp = rospy.Time.from_sec(t0 + t)
                msg.points = [JointTrajectoryPoint(positions=list(q),
                                                   time_from_start=rospy.Duration(1 / rate))]
                bag.write(topic, msg, msg.header.stamp)
    return paths


@pytest.mark.parametrize("victim", ["pepper_sim node", "bring-up roslaunch"])
def test_robot_bringup_dies_mid_replay_closes_the_recording(roscore, watch, tmp_path, victim):
    """SIGKILL the simulated robot's node (its roslaunch then ends: the node is required), or
    the bring-up's roslaunch itself (its node is left running without a parent)."""
    data = tmp_path / "data"
    write_arm_replay(data / "wave")
    rec = recorder(roscore, data)
    try:
        connect_sim(watch, rec)
        watch.send("RECORD[measured_angles]")
        watch.send("START_RECORD,during_fault")
        watch.wait_state("Logger_Recording", 30)
        t_rec = time.monotonic()
        watch.send("START_REPLAY,wave")
        watch.wait_state("Player_Replaying", 30)
        t_replay = time.monotonic()
        # Past the lead-in: the replay's own commands reach the arms.
        wait_until(lambda: len(watch.get(LEFT, t_replay)) > 40, 30, "replayed arm commands")
        assert watch.in_state("Player_Replaying")

        sim = find_child(rec.pid, lambda argv: "__name:=pepper_sim" in argv, "the pepper_sim node")
        launch = find_child(rec.pid, lambda argv: "pepper_sim.launch" in argv, "its roslaunch")
        t_kill = time.monotonic()
        os.kill(sim if victim == "pepper_sim node" else launch, signal.SIGKILL)
        seen = len(watch.get("/joint_states", t_rec)) - len(watch.get("/joint_states", t_kill))
        watch.wait_state("Robot_Disconnected", 15)
        states = watch.states()
        assert "Logger_NotRecording" in states and "Player_Stopped" in states, states
        logs = watch.logs(t_kill)
        reason = [l for l in logs if l.startswith("[ERROR] [Robot") and "Disconnected:" in l]
        assert reason and "the simulated Pepper exited with code" in reason[0], logs
        print(reason[0])
        assert any("Recording stopped; written:" in l for l in logs), logs
        # The replay ended with the robot: no arm command after the state said so.
        time.sleep(1.0)
        t_after = time.monotonic()
        time.sleep(1.0)
        assert watch.get(LEFT, t_after) == [] and watch.get(RIGHT, t_after) == []
        # No robot process is left behind by the dead bring-up.
        wait_until(lambda: not alive(sim) and not alive(launch), 10,
                   f"the bring-up's processes to end (node {sim}, roslaunch {launch})")
    finally:
        out = stop(rec)
    assert "Traceback" not in out, out[-3000:]
    bags = sorted((data / "during_fault").iterdir())
    assert [b.name for b in bags] == ["demo_1_joint_states.bag"], bags
    with rosbag.Bag(str(bags[0])) as bag:
        msgs = [m for _, m, _ in bag.read_messages(topics=["/joint_states"])]
    # Everything pepper_sim published while recording is there, bar the last moments
    # (the state reached Logger_Recording a little after the recorder subscribed).
    assert seen > 20 and len(msgs) >= 0.9 * seen, (len(msgs), seen)
    assert all(np.all(np.isfinite(m.position)) for m in msgs)


# --- rosbag record killed with SIGKILL ------------------------------------------------------
def test_record_killed_then_next_start_recovers_the_bag(roscore, rospy_node, watch, tmp_path):
    """`rosbag record` and then the recorder itself die without a goodbye (a power cut of the
    recording PC); the next start of the recorder reindexes the bag and says what it kept."""
    import re

    from std_msgs.msg import String
    rospy = rospy_node
    topic = "/fault_test/payload"
    pub = rospy.Publisher(topic, String, queue_size=100)
    sent = []
    stop_pub = threading.Event()

    def publish():
        # 1 kB messages: several 16 kB chunks are complete on disk before the kill.
        while not stop_pub.wait(0.02):
            sent.append(len(sent))
            pub.publish(String(data=f"{sent[-1]:06d}" + "x" * 1000))

    data = tmp_path / "data"
    rec = recorder(roscore, data)
    rec2 = None
    thread = threading.Thread(target=publish, daemon=True)
    try:
        watch.wait_state("Logger_NotRecording", 60)
        thread.start()
        watch.send(f"RECORD[{topic}]")
        watch.send("START_RECORD,killed")
        watch.wait_state("Logger_Recording", 30)
        active = data / "killed" / "demo_1_fault_test_payload.bag.active"
        wait_until(active.exists, 10, f"{active}")
        time.sleep(2.0)
        record = find_child(rec.pid, lambda argv: "-O" in argv and str(active)[:-7] in argv,
                            "the rosbag record process")
        t_kill = time.monotonic()
        os.kill(record, signal.SIGKILL)
        wait_until(lambda: any("stopped unexpectedly" in l for l in watch.logs(t_kill)), 10,
                   "the recorder to notice")
        assert any(l.startswith(f"[ERROR] [Data Logger] rosbag record for {topic} stopped "
                                "unexpectedly") for l in watch.logs(t_kill))
        node = find_child(rec.pid, lambda argv: "__name:=demonstration_recorder" in argv,
                          "the recorder node")
        os.kill(node, signal.SIGKILL)
        rec.wait(15)   # the node is required: roslaunch ends with it
        assert active.exists() and not active.with_suffix("").exists()

        t_restart = time.monotonic()
        rec2 = recorder(roscore, data)
        wait_until(lambda: any("recovered" in l for l in watch.logs(t_restart)), 60,
                   "the recovery report")
    finally:
        stop_pub.set()
        pub.unregister()
        stop(rec)
        out = stop(rec2) if rec2 is not None else ""
    [line] = [l for l in watch.logs(t_restart) if "recovered" in l]
    bag_path = data / "killed" / "demo_1_fault_test_payload.bag"
    assert line.startswith(f"[INFO] [Data Logger] recovered {bag_path} "), line
    kept = int(re.search(r"kept (\d+) messages", line).group(1))
    assert not active.exists()
    with rosbag.Bag(str(bag_path)) as bag:
        got = [int(m.data[:6]) for _, m, _ in bag.read_messages(topics=[topic])]
    print(f"published {len(sent)}, recovered {kept}")
    assert len(got) == kept and kept > 20
    # What was kept is what was published, in order, without gaps.
    assert got == list(range(got[0], got[0] + kept))
    assert "Traceback" not in out, out[-3000:]


# --- the skeletal model: no frames at all, then bad frames ------------------------------------
def image_msg(array, encoding, stamp):
    from sensor_msgs.msg import Image
    a = np.ascontiguousarray(array)
    msg = Image(height=a.shape[0], width=a.shape[1], encoding=encoding, is_bigendian=0,
                step=a.strides[0], data=a.tobytes())
    msg.header.stamp = stamp
    msg.header.frame_id = "camera_color_optical_frame"
    return msg


BAD_FRAMES = {
    # kind (the node's status key) -> (what the log line says, colour, depth)
    "depth:depth image is all zeros": (
        "depth image is all zeros", lambda bgr: (bgr, "bgr8"),
        lambda bgr: (np.zeros(bgr.shape[:2], np.uint16), "16UC1")),
    "depth:depth image holds only NaN/inf": (
        "depth image holds only NaN/inf", lambda bgr: (bgr, "bgr8"),
        lambda bgr: (np.full(bgr.shape[:2], np.nan, np.float32), "32FC1")),
    # Colour and depth topics swapped in a launch file.
    "color_encoding": (
        "colour image encoding '16UC1' is not supported",
        lambda bgr: (np.full(bgr.shape[:2], 2500, np.uint16), "16UC1"),
        lambda bgr: (bgr, "bgr8")),
    "depth_encoding": (
        "depth image encoding 'mono8' is not supported", lambda bgr: (bgr, "bgr8"),
        lambda bgr: (np.full(bgr.shape[:2], 250, np.uint8), "mono8")),
    # Depth not aligned to colour: another resolution.
    "depth_size": (
        "differ: align depth to colour", lambda bgr: (bgr, "bgr8"),
        lambda bgr: (np.full((bgr.shape[0] // 2, bgr.shape[1] // 2), 2500, np.uint16), "16UC1")),
}
REPEAT = 3


def test_skeletal_model_without_frames_then_bad_frames(roscore, rospy_node, watch, tmp_path):
    import cv2
    from sensor_msgs.msg import Image
    rospy = rospy_node
    skel = start_node(roscore, "skeletal_model", "_start_enabled:=true",
                      log=tmp_path / "skeletal.log")
    pub_c = rospy.Publisher("/camera/color/image_raw", Image, queue_size=5)
    pub_d = rospy.Publisher("/camera/aligned_depth_to_color/image_raw", Image, queue_size=5)
    try:
        # A dead camera driver: enabled, and not a single frame.
        wait_until(lambda: any("no images on /camera/color/image_raw yet: is the camera or "
                               "video driver running?" in l for l in watch.logs()), 60,
                   "the no-frames message")
        t = time.monotonic()
        wait_until(lambda: len(watch.times("/skeletal_model/status", t)) >= 2, 10,
                   "status while waiting for frames")
        assert skel.poll() is None and watch.status()["enabled"] is True

        # Frames that cannot be used, a real person in every colour image.
        wait_until(lambda: pub_c.get_num_connections() > 0 and pub_d.get_num_connections() > 0,
                   30, "the skeletal model to subscribe to the images")
        bgr = cv2.resize(cv2.imread(PHOTO), (424, 240))
        t_bad = time.monotonic()
        for kind, (_, color, depth) in BAD_FRAMES.items():
            for _ in range(REPEAT):
                stamp = rospy.Time.now()
                pub_d.publish(image_msg(*depth(bgr), stamp))
                pub_c.publish(image_msg(*color(bgr), stamp))
                time.sleep(0.3)   # slower than inference: every pair is processed, none dropped
        total = len(BAD_FRAMES) * REPEAT
        wait_until(lambda: watch.status().get("bad_frames", 0) >= total, 30,
                   f"{total} bad frames counted")
        time.sleep(1.2)  # one more status
        status = watch.status()
        logs = watch.logs(t_bad)
        assert skel.poll() is None, "the skeletal model must survive bad frames"
    finally:
        pub_c.unregister()
        pub_d.unregister()
        kill(skel)
    assert status["bad_frames"] == total, status
    assert status["bad_frame_kinds"] == {k: REPEAT for k in BAD_FRAMES}, status
    assert status["dropped"] == 0 and status["published"] == 0, status
    for kind, (text, _, _) in BAD_FRAMES.items():
        lines = [l for l in logs if text in l]
        assert len(lines) == 1 and lines[0].startswith("[WARN] [Skeletal Model]"), (kind, logs)
        assert "reported once" in lines[0]
    assert watch.get(LEFT) == [] and watch.get(RIGHT) == []
    assert "Traceback" not in Path(skel.log_path).read_text()


def test_depth_camera_back_after_a_gap_stays_in_depth_mode(roscore, rospy_node, watch, tmp_path):
    """After a gap the first colour image may arrive before its depth: that is no plain video,
    and no frame may be imitated from MediaPipe's world landmarks in between."""
    import cv2
    from sensor_msgs.msg import Image
    rospy = rospy_node
    skel = start_node(roscore, "skeletal_model", "_start_enabled:=true",
                      log=tmp_path / "skeletal.log")
    pub_c = rospy.Publisher("/camera/color/image_raw", Image, queue_size=5)
    pub_d = rospy.Publisher("/camera/aligned_depth_to_color/image_raw", Image, queue_size=5)
    bgr = cv2.resize(cv2.imread(PHOTO), (424, 240))
    depth = np.full(bgr.shape[:2], 2500, np.uint16)

    def burst(n):
        for _ in range(n):
            stamp = rospy.Time.now()
            pub_c.publish(image_msg(bgr, "bgr8", stamp))
            time.sleep(0.03)          # the depth image of a pair comes a little later
            pub_d.publish(image_msg(depth, "16UC1", stamp))
            time.sleep(0.2)

    try:
        wait_until(lambda: pub_c.get_num_connections() > 0 and pub_d.get_num_connections() > 0,
                   60, "the skeletal model to subscribe to the images")
        time.sleep(0.5)
        burst(12)    # MediaPipe's first frames are slow: a few of these are dropped
        wait_until(lambda: watch.status().get("published", 0) >= 3, 30,
                   f"commands (status {watch.status()})")
        time.sleep(2.5)   # the camera pauses: longer than depth_wait_s and camera_timeout_s
        t_back = time.monotonic()
        before = watch.status()["processed"]
        burst(8)
        wait_until(lambda: watch.status().get("processed", 0) >= before + 4, 30,
                   "frames processed after the gap")
        time.sleep(1.2)
        logs = watch.logs()
        status = watch.status()
    finally:
        pub_c.unregister()
        pub_d.unregister()
        kill(skel)
    assert any("camera back" in l for l in watch.logs(t_back)), logs
    assert not [l for l in logs if "mode world" in l], logs
    assert status["mode"] == "depth", status
