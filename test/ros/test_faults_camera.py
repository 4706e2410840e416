"""Camera faults of the running system (issue 8): real master, real nodes, real MediaPipe.

Each test breaks the camera side the way it breaks in the field (a camera that stops
mid-demonstration, a driver that sends no frames and then wrong ones, a depth camera back
after a gap) and checks what the user sees (/peppertrace/state, /gui/system_logs,
/skeletal_model/status) and what the robot gets (the arm controller topics, pepper_sim's
/joint_states). The camera is the stub camera node on a real photo (opencv-doc's messi5.jpg,
a man with his arms out) with a made constant depth plane, or that photo published by the
test itself; the robot is pepper_sim, started by the recorder itself (CONNECT,sim).
The robot's and the recording's faults are in test_faults_robot.py.
"""
import math
import signal
import time
from pathlib import Path

import numpy as np
import pytest

from helpers import stop, wait_until
from system_watch import (LEFT, PHOTO, RIGHT, connect_sim, kill, recorder, start_node,
                          stub_camera)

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
