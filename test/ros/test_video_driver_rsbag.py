"""Old RealSense ROS 1 .bag recordings through the video driver and the skeletal model on a
real master (`video:=file.bag`), by both readers, and plain ROS bags with and without their
topics named. The recordings are written here in librealsense's layout from the Pose2Sim
sample video's frames with a made depth plane (no RGB-D recording of a person exists in any
package)."""
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
from sensor_msgs.msg import CameraInfo, Image, JointState
from std_msgs.msg import String

from peppertrace.core.pepper import IMITATED_JOINTS, joint_limits
from peppertrace.ros.realsense_bag_writer import write_realsense_bag

sys.path.insert(0, str(Path(__file__).parent))
from skeletal_helpers import REPO, Collector, Launch, last_status, wait_for  # noqa: E402

pytestmark = pytest.mark.ros
VIDEO = REPO / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"
COLOR, DEPTH, INFO = ("/camera/color/image_raw", "/camera/aligned_depth_to_color/image_raw",
                      "/camera/color/camera_info")
TOPICS = {COLOR: Image, DEPTH: Image, INFO: CameraInfo, "/peppertrace/joint_angles": JointState,
          "/skeletal_model/status": String, "/gui/system_logs": String}
N = 12
COLOR_INTR = (380.0, 381.0, 269.5, 479.5)


def sample_frames(n, size=(540, 960)):
    assert VIDEO.exists(), "run 'make setup' (scripts/fetch_sample.py) for the sample video"
    cap = cv2.VideoCapture(str(VIDEO))
    frames = [cv2.resize(cap.read()[1], size) for _ in range(n)]
    cap.release()
    return frames


def skeletal_model_listens(rospy):
    import rosgraph
    _, subscribers, _ = rosgraph.Master(rospy.get_name()).getSystemState()
    return "/skeletal_model" in dict(subscribers).get(COLOR, [])


def run(roscore, rospy, tmp_path, *args, until="video_driver: finished"):
    """The launch's output and what was heard. The camera topics are listened to once the
    skeletal model listens: the driver starts at its first subscriber, and the model (which
    loads MediaPipe first) must not miss the frames."""
    col = Collector(rospy, {t: c for t, c in TOPICS.items() if not t.startswith("/camera")})
    launch = Launch(roscore, "skeletal_model.launch", *args, "start_enabled:=true",
                    "video_fps:=5", log=tmp_path / "launch.log")
    try:
        wait_for(lambda: skeletal_model_listens(rospy) or launch.proc.poll() is not None
                 or until in launch.output(), 120)
        camera = Collector(rospy, {t: c for t, c in TOPICS.items() if t.startswith("/camera")})
        wait_for(lambda: until in launch.output() or launch.proc.poll() is not None, 120)
        wait_for(lambda: False, 1.5)
        camera.close()
        return col, camera, launch.output()
    finally:
        launch.stop()
        col.close()


@pytest.mark.parametrize("compression", ["none", "bz2"])
def test_an_old_realsense_bag_drives_the_skeletal_model_with_depth(
        roscore, rospy_node, tmp_path, compression):
    reader = "read with rosbag"
    # Depth as a D400 records it: its own smaller image and intrinsics, 0.1 mm units.
    depth = np.full((480, 270), 25000, np.uint16)
    bag = tmp_path / "video_input.bag"
    write_realsense_bag(bag, sample_frames(N), [depth] * N, fps=15, depth_scale=0.0001,
                        color_intrinsics=COLOR_INTR, depth_intrinsics=(190.0, 190.0, 134.5, 239.5),
                        compression=compression)
    col, camera, out = run(roscore, rospy_node, tmp_path, f"video:={bag}")
    assert f"video_driver: finished {bag} ({N} frames)" in out, out[-3000:]
    assert reader in out, out[-3000:]
    colour = camera.get(COLOR)
    assert N - 2 <= len(colour) <= N          # a subscriber may connect a frame late
    assert all((m.width, m.height) == (540, 960) for m in colour)
    stamps = [m.header.stamp.to_sec() for m in colour]
    assert stamps == sorted(stamps) and len(set(stamps)) == len(stamps)
    infos = camera.get(INFO)
    assert infos and all(list(m.K) == pytest.approx(
        [COLOR_INTR[0], 0, COLOR_INTR[2], 0, COLOR_INTR[1], COLOR_INTR[3], 0, 0, 1])
        for m in infos)
    depths = camera.get(DEPTH)
    assert len(depths) == len(colour) and all(m.encoding == "16UC1" for m in depths)
    mm = np.frombuffer(depths[-1].data, np.uint16).reshape(960, 540)
    assert set(np.unique(mm)) <= {0, 2500} and (mm == 2500).mean() > 0.9   # 0.1 mm -> mm
    status = last_status(col)
    assert status["mode"] == "depth" and status["bad_frames"] == 0, status
    logs = [m.data for m in col.get("/gui/system_logs")]
    assert any("intrinsics from CameraInfo (540x960" in m for m in logs), logs
    angles = col.get("/peppertrace/joint_angles")
    assert angles
    for m in angles:
        assert tuple(m.name) == IMITATED_JOINTS
        assert all(np.isfinite(v) and joint_limits(n)[0] <= v <= joint_limits(n)[1]
                   for n, v in zip(m.name, m.position))


def plain_bag(path, n=4):
    import rosbag
    import rospy
    from cv_bridge import CvBridge
    bridge = CvBridge()
    with rosbag.Bag(str(path), "w") as bag:
        for i, img in enumerate(sample_frames(n, (270, 480))):
            stamp = rospy.Time.from_sec(500.0 + i / 15)
            cmsg = bridge.cv2_to_imgmsg(img, "bgr8")
            dmsg = bridge.cv2_to_imgmsg(np.full((480, 270), 2500, np.uint16), "16UC1")
            cmsg.header.stamp = dmsg.header.stamp = stamp
            bag.write("/rgb/image", cmsg, stamp)
            bag.write("/rgb/depth_aligned", dmsg, stamp)
    return path


def test_a_plain_ros_bag_is_explained_then_plays_with_its_topics(roscore, rospy_node, tmp_path):
    bag = plain_bag(tmp_path / "other_camera.bag")
    _, _, out = run(roscore, rospy_node, tmp_path, f"video:={bag}", until="not a RealSense")
    assert "a ROS 1 bag but not a RealSense recording" in out, out[-3000:]
    assert "/rgb/depth_aligned, /rgb/image" in out and "video_color_topic:=" in out
    assert "Traceback" not in out
    col, camera, out = run(roscore, rospy_node, tmp_path, f"video:={bag}",
                           "video_color_topic:=/rgb/image",
                           "video_depth_topic:=/rgb/depth_aligned")
    assert f"video_driver: finished {bag} (4 frames)" in out, out[-3000:]
    assert "ROS bag" in out and "/rgb/image + /rgb/depth_aligned" in out
    assert camera.get(DEPTH) and last_status(col)["mode"] == "depth"
