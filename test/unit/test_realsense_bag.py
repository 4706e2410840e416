"""Old RealSense ROS 1 .bag recordings, written here in librealsense's own layout from real
frames (the Pose2Sim sample video) with a made depth (no RGB-D recording of a person exists in
any package): the layout itself, both readers (pyrealsense2 and rosbag) and their agreement,
`peppertrace offline` on them, and the clear messages for bags that cannot be played."""
import json
import struct
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
import rosbag

from peppertrace.ros.realsense_bag import open_recording
from peppertrace.ros.realsense_bag_writer import write_realsense_bag
from peppertrace.io.sources import RealSenseSource, SourceError

REPO = Path(__file__).resolve().parents[2]
VIDEO = REPO / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"
FPS = 15
COLOR_INTR = (300.0, 301.0, 134.5, 239.5)       # 270x480 colour
DEPTH_INTR = (190.0, 190.0, 100.0, 150.0)       # 200x300 depth: a D400's depth is not aligned
ANGLE = np.deg2rad(3.0)
ROT = np.array([[np.cos(ANGLE), 0, np.sin(ANGLE)], [0, 1, 0], [-np.sin(ANGLE), 0, np.cos(ANGLE)]])
SHIFT = (0.015, 0.0, 0.0)                         # colour lens 15 mm beside the depth lens


@pytest.fixture(scope="module")
def frames():
    assert VIDEO.exists(), "run 'make setup' (scripts/fetch_sample.py) for the sample video"
    cap = cv2.VideoCapture(str(VIDEO))
    out = [cv2.resize(cap.read()[1], (270, 480)) for _ in range(6)]
    cap.release()
    return out


def made_depth():
    """A wall 2.5 m away with a box 1.2 m away in front of it, top rows without data."""
    d = np.full((300, 200), 2500, np.uint16)
    d[100:200, 60:140] = 1200
    d[:10] = 0
    return d


def write(path, frames, **kw):
    return write_realsense_bag(path, frames, [made_depth()] * len(frames), fps=FPS,
                               color_intrinsics=COLOR_INTR, depth_intrinsics=DEPTH_INTR,
                               depth_to_color=(ROT, SHIFT), start_stamp=1712345678.25, **kw)


def read_all(path, **kw):
    with open_recording(path, **kw) as source:
        return source, list(source)


def read_with_pyrealsense2(path):
    with RealSenseSource(path) as source:
        return source, list(source)


def test_the_written_bag_has_librealsenses_layout(tmp_path, frames):
    path = tmp_path / "rec.bag"
    assert write(path, frames) == 6
    with rosbag.Bag(str(path)) as bag:
        info = bag.get_type_and_topic_info().topics
        types = {t: i.msg_type for t, i in info.items()}
        md5 = {c.topic: c.md5sum for c in bag._connections.values()}
        version = next(bag.read_messages(["/file_version"]))
        units = next(bag.read_messages(["/device_0/sensor_0/option/Depth_Units/value"]))
        raw = next(bag.read_messages(["/device_0/sensor_0/Depth_0/image/data"], raw=True))
        meta = [m.key for _, m, _ in
                bag.read_messages(["/device_0/sensor_1/Color_0/image/metadata"])]
    # Names, types and md5sums as librealsense's ros_file_format.h and its message headers.
    assert types == {
        "/file_version": "std_msgs/UInt32",
        "/device_0/info": "diagnostic_msgs/KeyValue",
        "/device_0/sensor_0/info": "diagnostic_msgs/KeyValue",
        "/device_0/sensor_1/info": "diagnostic_msgs/KeyValue",
        "/device_0/sensor_0/Depth_0/info": "realsense_msgs/StreamInfo",
        "/device_0/sensor_1/Color_0/info": "realsense_msgs/StreamInfo",
        "/device_0/sensor_0/Depth_0/info/camera_info": "sensor_msgs/CameraInfo",
        "/device_0/sensor_1/Color_0/info/camera_info": "sensor_msgs/CameraInfo",
        "/device_0/sensor_0/Depth_0/image/data": "sensor_msgs/Image",
        "/device_0/sensor_1/Color_0/image/data": "sensor_msgs/Image",
        "/device_0/sensor_0/Depth_0/image/metadata": "diagnostic_msgs/KeyValue",
        "/device_0/sensor_1/Color_0/image/metadata": "diagnostic_msgs/KeyValue",
        "/device_0/sensor_0/Depth_0/tf/0": "geometry_msgs/Transform",
        "/device_0/sensor_1/Color_0/tf/0": "geometry_msgs/Transform",
        "/device_0/sensor_0/option/Depth_Units/value": "std_msgs/Float32",
        "/device_0/sensor_0/option/Depth_Units/description": "std_msgs/String",
    }
    assert md5["/device_0/sensor_0/Depth_0/info"] == "311d7e24eac31bb87271d041bf70ff7d"
    assert md5["/device_0/info"] == "cf57fdc6617a881a88c16e768132149c"
    assert md5["/device_0/sensor_0/Depth_0/image/data"] == "060021388200f6f0f447d0fcd9c64743"
    assert version.message.data == 4 and version.timestamp.to_nsec() == 1   # ros::TIME_MIN
    assert units.message.data == pytest.approx(0.001)
    assert info["/device_0/sensor_1/Color_0/image/data"].message_count == 6
    # librealsense 2.45+: "1" where frame_id goes, the depth units after the pixels.
    data = raw.message[1]
    assert data[12:17] == struct.pack("<I", 1) + b"1"
    assert struct.unpack("<f", data[-4:])[0] == pytest.approx(0.001)
    assert {"system_time", "timestamp_domain", "Frame Counter"} <= set(meta)


def check_recording(source, got, frames):
    assert source.intrinsics == pytest.approx(COLOR_INTR)
    assert source.depth_scale == pytest.approx(0.001)
    assert source.fps == FPS and len(got) == len(frames)
    assert [f.t for f in got] == pytest.approx([i / FPS for i in range(len(frames))], abs=1e-4)
    for f, img in zip(got, frames):
        assert np.array_equal(f.bgr, img)            # rgb8 in the bag, BGR out
        assert f.depth.shape == img.shape[:2] and f.depth_scale == pytest.approx(0.001)
        assert set(np.unique(f.depth)) <= {0, 1200, 2500}


@pytest.mark.parametrize("compression", ["none", "lz4", "bz2"])
def test_an_old_bag_plays_every_frame_with_depth_aligned(tmp_path, frames, compression):
    path = tmp_path / "rec.bag"
    write(path, frames, compression=compression)
    source, got = read_all(path)
    assert "read with rosbag" in source.describe()
    assert source.frame_count == len(frames)
    check_recording(source, got, frames)
    # Aligned: the box's centre (1.2 m, on the depth camera's axis) lands where the recorded
    # extrinsics put it in the colour image: p_color = R p_depth + t, then colour intrinsics.
    box = np.argwhere(got[0].depth == 1200)
    centre = ROT @ np.array([(99.5 - DEPTH_INTR[2]) / DEPTH_INTR[0] * 1.2,
                             (149.5 - DEPTH_INTR[3]) / DEPTH_INTR[1] * 1.2, 1.2]) + SHIFT
    fx, fy, cx, cy = COLOR_INTR
    assert len(box) > 5000
    assert box[:, 1].mean() == pytest.approx(fx * centre[0] / centre[2] + cx, abs=1.5)
    assert box[:, 0].mean() == pytest.approx(fy * centre[1] / centre[2] + cy, abs=1.5)


def test_pyrealsense2_plays_every_frame_when_the_machine_is_slow_to_start(
        tmp_path, frames, monkeypatch):
    """A playback that starts in real time drops the frames it is late for: a machine busy for
    a moment after start() (here a real pipeline whose start returns 0.3 s late, as a loaded
    CI machine did) lost the recording's first frames. Non-real-time is set before it plays."""
    import time

    import pyrealsense2 as rs

    class LateStart(rs.pipeline):
        def start(self, *args):
            profile = super().start(*args)
            time.sleep(0.3)
            return profile

    path = tmp_path / "rec.bag"
    write(path, frames)
    monkeypatch.setattr(rs, "pipeline", LateStart)
    source, got = read_with_pyrealsense2(path)
    assert "read by pyrealsense2" in source.describe()
    # The old order lost the first 4 frames here, every time. pyrealsense2's pipeline can
    # still drop the very first frameset on a loaded machine (1 run in 25 with two CPU
    # burners; the reason .bag files play through rosbag): at most that one, the rest whole
    # and in order.
    skipped = len(frames) - len(got)
    assert skipped <= 1, f"{skipped} frames lost"
    assert all(np.array_equal(f.bgr, img) for f, img in zip(got, frames[skipped:]))
    if not skipped:
        check_recording(source, got, frames)


def test_rosbag_reader_agrees_with_pyrealsense2(tmp_path, frames):
    """The rosbag reader gives what pyrealsense2's playback and rs.align give: the same
    frames, times, intrinsics and aligned depth, pixel for pixel (after the first frameset,
    which pyrealsense2 may drop on a busy machine: see the late-start test)."""
    path = tmp_path / "lz4.bag"
    write(path, frames, compression="lz4")
    ref_source, ref = read_with_pyrealsense2(path)
    source, got = read_all(path)
    assert "read by pyrealsense2" in ref_source.describe()
    assert source.intrinsics == pytest.approx(ref_source.intrinsics)
    assert source.depth_scale == pytest.approx(ref_source.depth_scale)
    lost = len(got) - len(ref)
    assert lost in (0, 1), f"pyrealsense2 lost {lost} frames"
    for a, b in zip(ref, got[lost:]):
        assert a.t == pytest.approx(b.t - got[lost].t, abs=1e-4)
        assert np.array_equal(a.bgr, b.bgr)
        assert np.array_equal(a.depth, b.depth)       # pixel for pixel what rs.align gives


def test_old_spelling_and_plain_images_read_the_depth_units_option(tmp_path, frames):
    """Before librealsense 2.45 the frames carry no depth units; before 2.25 the option topic
    is "Depth Units" with a space."""
    path = tmp_path / "old.bag"
    write_realsense_bag(path, frames[:3], [made_depth()] * 3, fps=FPS, depth_scale=0.0001,
                        depth_intrinsics=DEPTH_INTR, color_intrinsics=COLOR_INTR,
                        depth_units_name="Depth Units", frame_depth_units=False,
                        compression="bz2")
    with rosbag.Bag(str(path)) as bag:
        assert "/device_0/sensor_0/option/Depth Units/value" in bag.get_type_and_topic_info().topics
    source, got = read_all(path)
    assert "read with rosbag" in source.describe()
    assert source.depth_scale == pytest.approx(0.0001)
    assert all(f.depth_scale == pytest.approx(0.0001) for f in got) and len(got) == 3


def run_offline(*argv):
    proc = subprocess.run([sys.executable, "-m", "peppertrace.apps.cli", "offline",
                           *map(str, argv)], capture_output=True, text=True, timeout=240, cwd=REPO)
    return proc.returncode, proc.stderr


@pytest.mark.parametrize("compression", ["none", "bz2"])
def test_offline_converts_an_old_bag_in_depth_mode(tmp_path, frames, compression):
    reader = "read with rosbag"
    path = tmp_path / "video_input.bag"
    write(path, frames, compression=compression)
    code, err = run_offline(path, "--out", tmp_path / "out", "--quiet", "--filter", "none")
    assert code == 0, err[-3000:]
    assert reader in err
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["frames"] == len(frames) and summary["mode"] == "depth"
    assert reader in summary["reader"] and summary["source_fps"] == FPS
    assert summary["tracked_frames"] > 0 and summary["depth_problems"] == []
    rows = (tmp_path / "out" / "angles.csv").read_text().splitlines()[1:]
    assert [float(r.split(",")[0]) for r in rows] == pytest.approx(
        [i / FPS for i in range(len(frames))], abs=1e-5)


def plain_bag(path, depth_size=(270, 480)):
    """A camera bag as realsense2_camera records it (no librealsense layout)."""
    import rospy
    from cv_bridge import CvBridge
    from sensor_msgs.msg import CameraInfo
    from peppertrace.core.depth import Intrinsics
    from peppertrace.ros.camera_publisher import camera_info_msg
    bridge = CvBridge()
    cap = cv2.VideoCapture(str(VIDEO))
    with rosbag.Bag(str(path), "w") as bag:
        for i in range(4):
            stamp = rospy.Time.from_sec(1000.0 + i / FPS)
            img = bridge.cv2_to_imgmsg(cv2.resize(cap.read()[1], (270, 480)), "bgr8")
            depth = bridge.cv2_to_imgmsg(np.full(depth_size[::-1], 2500, np.uint16), "16UC1")
            img.header.stamp = depth.header.stamp = stamp
            info = camera_info_msg(Intrinsics(*COLOR_INTR), 270, 480, stamp, "cam")
            assert isinstance(info, CameraInfo)
            bag.write("/camera/color/image_raw", img, stamp)
            bag.write("/camera/aligned_depth_to_color/image_raw", depth, stamp)
            bag.write("/camera/color/camera_info", info, stamp)
    cap.release()
    return path


def test_a_plain_ros_bag_is_named_and_plays_with_its_topics(tmp_path):
    path = plain_bag(tmp_path / "camera.bag")
    with pytest.raises(SourceError) as exc:
        open_recording(path)
    text = str(exc.value)
    assert "not a RealSense recording" in text and "--color-topic" in text
    assert "/camera/aligned_depth_to_color/image_raw, /camera/color/image_raw" in text
    source, got = read_all(path, color_topic="/camera/color/image_raw",
                           depth_topic="/camera/aligned_depth_to_color/image_raw")
    assert len(got) == 4 and source.has_depth and source.intrinsics == pytest.approx(COLOR_INTR)
    assert [f.t for f in got] == pytest.approx([i / FPS for i in range(4)], abs=1e-6)
    assert all(f.depth.shape == (480, 270) and f.depth_scale == 0.001 for f in got)
    code, err = run_offline(path, "--out", tmp_path / "o", "--quiet", "--color-topic",
                            "/camera/color/image_raw", "--depth-topic",
                            "/camera/aligned_depth_to_color/image_raw")
    assert code == 0, err[-3000:]
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["mode"] == "depth"


def test_a_plain_bag_with_unaligned_depth_says_it_must_be_aligned(tmp_path):
    path = plain_bag(tmp_path / "camera.bag", depth_size=(200, 300))
    with open_recording(path, color_topic="/camera/color/image_raw",
                        depth_topic="/camera/aligned_depth_to_color/image_raw") as source:
        with pytest.raises(SourceError, match="not aligned to colour"):
            list(source)


def one_line_error(code, err, *words):
    lines = [ln for ln in err.splitlines() if "peppertrace offline" in ln or "Traceback" in ln]
    assert code == 2 and "Traceback" not in err, err
    assert len(lines) == 1 and lines[0].startswith("peppertrace offline: error:"), err
    for w in words:
        assert w in lines[0], lines[0]


def test_truncated_plain_and_broken_bags_get_one_clear_line(tmp_path, frames):
    whole = tmp_path / "whole.bag"
    write(whole, frames)
    cut = tmp_path / "cut.bag"
    cut.write_bytes(whole.read_bytes()[: whole.stat().st_size // 2])
    one_line_error(*run_offline(cut, "--out", tmp_path / "o1"), "no index",
                   f"rosbag reindex {cut}")
    plain = plain_bag(tmp_path / "camera.bag")
    one_line_error(*run_offline(plain, "--out", tmp_path / "o2"), "not a RealSense recording",
                   "--color-topic", "/camera/color/image_raw")
    junk = tmp_path / "junk.bag"
    junk.write_bytes(b"not a bag: some other file renamed")
    one_line_error(*run_offline(junk, "--out", tmp_path / "o3"), "not a readable ROS 1 bag")
    one_line_error(*run_offline(plain, "--out", tmp_path / "o4", "--color-topic", "/nope"),
                   "--color-topic /nope is not a sensor_msgs/Image topic")


def filtered(src, dst, drop):
    """`rosbag filter` as a user trims a recording: the messages kept byte for byte."""
    with rosbag.Bag(str(src)) as bag, rosbag.Bag(str(dst), "w") as out:
        for topic, raw, t in bag.read_messages(raw=True):
            if not drop(topic):
                out.write(topic, raw, t, raw=True)
    return dst


def test_a_bag_without_the_sensors_info_is_read_whole(tmp_path, frames):
    """Without the sensors' info topics pyrealsense2 finds no stream ("No streams are
    selected!"); the rosbag reader needs only the streams' own topics."""
    whole = tmp_path / "whole.bag"
    write(whole, frames[:3])
    trimmed = filtered(whole, tmp_path / "trimmed.bag",
                       lambda t: t in ("/device_0/sensor_0/info", "/device_0/sensor_1/info"))
    ref_source, ref = read_all(whole)
    source, got = read_all(trimmed)
    assert "read with rosbag" in source.describe()
    with pytest.raises(SourceError, match="No streams are selected"):
        read_with_pyrealsense2(trimmed)
    assert len(got) == 3 and source.intrinsics == pytest.approx(COLOR_INTR)
    for a, b in zip(ref, got):
        assert np.array_equal(a.bgr, b.bgr) and np.array_equal(a.depth, b.depth)
        assert a.t == pytest.approx(b.t, abs=1e-6)


def test_both_readers_take_each_frames_own_depth_units(tmp_path, frames):
    """Without the Depth Units option pyrealsense2's sensor reports a made-up 0.01 m; the
    frames (librealsense 2.45+) carry their own units, which both readers use."""
    whole = tmp_path / "whole.bag"
    write_realsense_bag(whole, frames[:2], [made_depth()] * 2, fps=FPS, depth_scale=0.0001)
    trimmed = filtered(whole, tmp_path / "no_option.bag", lambda t: "/option/" in t)
    source, got = read_all(trimmed)
    assert [f.depth_scale for f in got] == pytest.approx([0.0001, 0.0001])
    assert "no Depth Units option recorded" in source.describe()
    source, got = read_with_pyrealsense2(trimmed)
    assert got and all(f.depth_scale == pytest.approx(0.0001) for f in got)


def test_a_recording_without_colour_says_so(tmp_path, frames):
    whole = tmp_path / "whole.bag"
    write(whole, frames[:2])
    depth_only = filtered(whole, tmp_path / "depth_only.bag", lambda t: "/Color_0/" in t)
    with pytest.raises(SourceError, match=r"a RealSense recording without a colour stream "
                                          r"\(it has Depth\): record with colour enabled"):
        open_recording(depth_only)


def test_a_version_1_recording_goes_to_pyrealsense2_only(tmp_path):
    """librealsense 2.0-beta recordings (/FILE_VERSION = 1, realsense_legacy_msgs) are
    pyrealsense2's alone: this one (a version topic and nothing else) it refuses, and the
    message says what it is instead of calling it no RealSense recording."""
    from std_msgs.msg import UInt32
    from genpy import Time
    path = tmp_path / "beta.bag"
    with rosbag.Bag(str(path), "w") as bag:
        bag.write("/FILE_VERSION", UInt32(1), Time(0, 1))
    with pytest.raises(SourceError, match="file version 1 .* pyrealsense2 refused it"):
        open_recording(path)
