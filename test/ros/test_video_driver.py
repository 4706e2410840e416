"""The skeletal model fed by the video driver: a real plain video (world landmarks) and a
RealSense recording written here from real frames with made depth (depth landmarks)."""
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory

from peppertrace.core.pepper import IMITATED_JOINTS, joint_limits

sys.path.insert(0, str(Path(__file__).parent))
from skeletal_helpers import REPO, Collector, Launch, last_status, wait_for  # noqa: E402

pytestmark = pytest.mark.ros
VIDEO = REPO / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"
LEFT = "/pepper_dcm/LeftArm_controller/command"
TOPICS = {LEFT: JointTrajectory, "/peppertrace/joint_angles": JointState,
          "/skeletal_model/status": String, "/gui/system_logs": String}


def play(roscore, rospy, tmp_path, video, frames, fps):
    col = Collector(rospy, TOPICS)
    launch = Launch(roscore, "skeletal_model.launch", f"video:={video}", "start_enabled:=true",
                    f"video_max_frames:={frames}", f"video_fps:={fps}",
                    log=tmp_path / "launch.log")
    try:
        wait_for(lambda: "video_driver: finished" in launch.output()
                 or launch.proc.poll() is not None, 90)
        wait_for(lambda: False, 1.5)
        return col, launch.output()
    finally:
        launch.stop()
        col.close()


def check_angles(msgs):
    assert msgs
    for m in msgs:
        assert tuple(m.name) == IMITATED_JOINTS
        for name, v in zip(m.name, m.position):
            lo, hi = joint_limits(name)
            assert np.isfinite(v) and lo <= v <= hi


def test_plain_video_uses_world_landmarks(roscore, rospy_node, tmp_path):
    assert VIDEO.exists(), "run 'make setup' (scripts/fetch_sample.py) for the sample video"
    # Paced well below the inference rate, so a loaded machine still processes most frames.
    col, out = play(roscore, rospy_node, tmp_path, VIDEO, 60, 10)
    assert "video_driver: finished" in out, out[-3000:]
    status = last_status(col)
    assert status["mode"] == "world", status
    assert any("mode world" in m.data for m in col.get("/gui/system_logs"))
    check_angles(col.get("/peppertrace/joint_angles"))
    assert len(col.get(LEFT)) >= status["published"] > 5


def test_realsense_recording_uses_depth(roscore, rospy_node, tmp_path):
    from peppertrace.io.realsense_recording import write_realsense_recording
    cap = cv2.VideoCapture(str(VIDEO))
    frames = [cv2.resize(cap.read()[1], (540, 960)) for _ in range(20)]
    cap.release()
    # Made depth: the whole scene as a plane 2.5 m from the camera (no RGB-D recording of a
    # person exists in any package).
    depth = np.full((960, 540), 2500, np.uint16)
    rec = tmp_path / "video_input.db3"
    write_realsense_recording(rec, frames, [depth] * len(frames), fps=15)
    col, out = play(roscore, rospy_node, tmp_path, rec, 0, 5)
    assert "video_driver: finished" in out and "(20 frames)" in out, out[-3000:]
    status = last_status(col)
    assert status["mode"] == "depth", status
    logs = [m.data for m in col.get("/gui/system_logs")]
    assert any("intrinsics from CameraInfo (540x960" in m for m in logs), logs
    check_angles(col.get("/peppertrace/joint_angles"))
    assert status["published"] > 5 and status["bad_frames"] == 0


def test_missing_video_says_so(roscore, tmp_path):
    launch = Launch(roscore, "skeletal_model.launch", f"video:={tmp_path}/nope.mp4",
                    log=tmp_path / "launch.log")
    try:
        assert wait_for(lambda: "no such file or folder" in launch.output(), 60), launch.output()
    finally:
        launch.stop()


def test_live_launch_without_camera_says_so(roscore, tmp_path):
    from peppertrace.io.realsense import connected_devices
    if connected_devices():
        pytest.skip("a RealSense camera is connected: the no-camera path cannot be checked")
    launch = Launch(roscore, "skeletal_model.launch", log=tmp_path / "launch.log")
    try:
        assert wait_for(lambda: "no RealSense camera connected" in launch.output(), 60), \
            launch.output()[-3000:]
        # The camera node is required: the launch stops instead of idling without images.
        assert wait_for(lambda: launch.proc.poll() is not None, 30)
    finally:
        launch.stop()


def test_frames_scale_to_a_width_with_depth_and_intrinsics():
    from peppertrace.core.depth import Intrinsics
    from peppertrace.ros.video_driver import resize_frame
    from peppertrace.io.sources import Frame
    bgr = np.zeros((1920, 1080, 3), np.uint8)
    bgr[:960] = 255                       # top half white
    depth = np.full((1920, 1080), 1500, np.uint16)
    depth[:, :540] = 0                    # left half missing: no made-up depths at the edge
    frame = Frame(0.5, bgr, depth, 0.001, Intrinsics(1000.0, 1000.0, 539.5, 959.5))
    small = resize_frame(frame, 360)
    assert small.bgr.shape == (640, 360, 3) and small.depth.shape == (640, 360)
    assert small.bgr[:300].min() == 255 and small.bgr[340:].max() == 0
    assert set(np.unique(small.depth)) == {0, 1500}
    assert small.intrinsics.fx == pytest.approx(1000.0 / 3)
    assert small.intrinsics.cx == pytest.approx(179.5)
    assert small.t == 0.5 and small.depth_scale == 0.001
    assert resize_frame(frame, 0) is frame and resize_frame(frame, 1080) is frame


def test_a_looped_clip_is_kept_in_memory_up_to_a_limit():
    from peppertrace.ros.video_driver import FrameCache, play
    from peppertrace.io.sources import Frame
    frames = [Frame(i / 100, np.zeros((4, 4, 3), np.uint8), None, None, None) for i in range(3)]
    cache = FrameCache(100.0, limit=3 * 48)
    for f in frames:
        cache.keep(f)
    assert cache.usable and list(cache) == frames
    played = []
    assert play(cache, played.append) == 3 and played == frames
    small = FrameCache(100.0, limit=2 * 48)
    for f in frames:
        small.keep(f)
    assert not small.usable and small.full


def test_a_60_fps_clip_plays_as_a_30_fps_camera_at_its_real_pace():
    """play() with the camera's rate: every other frame of a 60 fps source, each published
    when its own time comes (not every frame, and not in slow motion)."""
    import time
    from peppertrace.ros.video_driver import FrameCache, play
    from peppertrace.io.sources import Frame
    source = FrameCache(60.0)
    for i in range(30):
        source.keep(Frame(i / 60, np.full((2, 2, 3), i, np.uint8), None, None, None))
    played = []
    start = time.monotonic()
    n = play(source, lambda f: played.append((time.monotonic() - start, f)), rate=30)
    assert n == 15 and [f.t for _, f in played] == [i / 60 for i in range(0, 30, 2)]
    # Never early: each frame waits for its time (how late depends on the machine).
    assert all(at >= f.t - 0.002 for at, f in played)
    assert play(source, lambda f: None, rate=0) == 30   # 0: every frame
