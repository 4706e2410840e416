"""The specification's skeletal model unit test, automated (spec section 7).

`roslaunch peppertrace skeletal_model.launch unit_test:=true` starts the skeletal model and
the stub camera, which publishes a real photo (opencv-doc's messi5.jpg, a man with his arms
out) with a made depth image (a constant plane at 2.5 m, 16UC1) five times. Real master,
real MediaPipe, real topics.
"""
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from peppertrace.core.pepper import LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS

sys.path.insert(0, str(Path(__file__).parent))
from skeletal_helpers import (COUNT, LEFT, RIGHT, TOPICS, Collector, Launch, check_arm,  # noqa: E402
                              last_status, run_unit_test, wait_for)

pytestmark = pytest.mark.ros


def test_photo_of_a_person_gives_both_arm_commands(roscore, rospy_node, tmp_path):
    col, out = run_unit_test(roscore, rospy_node, tmp_path)
    left, right = col.get(LEFT), col.get(RIGHT)
    angles = col.get("/peppertrace/joint_angles")
    status = last_status(col)
    assert len(left) == COUNT and len(right) == COUNT, out[-3000:]
    for m in left:
        check_arm(m, LEFT_ARM_JOINTS)
    for m in right:
        check_arm(m, RIGHT_ARM_JOINTS)
    assert len(angles) == COUNT
    # The default mean filter's window filled, and its output
    # settled on the repeated photo.
    assert status["filtered_frames"] >= 3
    last = np.array([m.points[0].positions for m in left[-2:]])
    assert np.allclose(last[0], last[1], atol=0.05), [m.points[0].positions for m in left]
    # Arms out to the sides: shoulder rolls open outward on both sides.
    assert left[-1].points[0].positions[1] > 0.2 and right[-1].points[0].positions[1] < -0.2
    events = [m.data for m in col.get("/peppertrace/skeletal_model/events")]
    assert events.count("person_found") == 1 and "person_lost" not in events
    logs = [m.data for m in col.get("/gui/system_logs")]
    assert any(l.startswith("[INFO] [Skeletal Model] person found") for l in logs)
    assert status["mode"] == "depth" and status["bad_frames"] == 0


def test_photo_without_person_publishes_nothing(roscore, rospy_node, tmp_path):
    # A real texture without anyone in it: a smooth gradient with noise.
    rng = np.random.default_rng(1)
    blank = np.clip(np.linspace(40, 200, 640)[None, :, None] + rng.normal(0, 8, (480, 640, 3)),
                    0, 255).astype(np.uint8)
    path = tmp_path / "nobody.png"
    cv2.imwrite(str(path), blank)
    col, out = run_unit_test(roscore, rospy_node, tmp_path, f"stub_image:={path}")
    status = last_status(col)
    assert status["processed"] >= COUNT
    assert col.get(LEFT) == [] and col.get(RIGHT) == []
    assert col.get("/peppertrace/joint_angles") == []
    events = [m.data for m in col.get("/peppertrace/skeletal_model/events")]
    assert events.count("person_lost") == 1 and "person_found" not in events


def test_idle_until_enabled_and_filter_command(roscore, rospy_node, tmp_path):
    from std_srvs.srv import SetBool
    rospy = rospy_node
    col = Collector(rospy, TOPICS)
    cmd = rospy.Publisher("/gui/commands", String, queue_size=10)
    launch = Launch(roscore, "skeletal_model.launch", "unit_test:=true", "start_enabled:=false",
                    "stub_count:=12", "stub_period:=0.3", "stub_wait_for_go:=true",
                    log=tmp_path / "launch.log")
    try:
        assert wait_for(lambda: col.connected("/skeletal_model") and cmd.get_num_connections() > 0,
                        60)
        rospy.set_param("/stub_camera/go", True)
        wait_for(lambda: "published image pair 3/12" in launch.output(), 30)
        assert col.get(LEFT) == [] and last_status(col).get("processed") == 0
        cmd.publish(String(data="FILTER,nope"))
        cmd.publish(String(data="FILTER,none"))
        rospy.wait_for_service("/skeletal_model/enable", 10)
        assert rospy.ServiceProxy("/skeletal_model/enable", SetBool)(True).success
        assert wait_for(lambda: len(col.get(LEFT)) >= 2, 30), launch.output()[-3000:]
        logs = [m.data for m in col.get("/gui/system_logs")]
        assert any(l.startswith("[ERROR] [Skeletal Model] unknown filter 'nope' refused: valid "
                                "filters are") for l in logs), logs
        assert wait_for(lambda: any("filter set to none" in m.data
                                    for m in col.get("/gui/system_logs")), 10)
        assert rospy.ServiceProxy("/skeletal_model/enable", SetBool)(False).success
        wait_for(lambda: False, 0.8)
        n = len(col.get(LEFT))
        wait_for(lambda: False, 1.0)
        assert len(col.get(LEFT)) == n  # idle again: no more commands
    finally:
        launch.stop()
        col.close()
        cmd.unregister()
        if rospy.has_param("/stub_camera/go"):
            rospy.delete_param("/stub_camera/go")


def test_demonstration_starts_from_the_measured_pose_and_a_bad_filter_falls_back(
        roscore, rospy_node, tmp_path):
    """Issue 11 item 6: the first command after enabling is speed-limited against the robot's
    /joint_states pose, and a butterworth that cannot run at the measured 4 frames/s falls
    back to `none` with one warning instead of stopping the worker."""
    import threading

    import yaml
    from std_srvs.srv import SetBool

    from peppertrace.core.command_rule import RuleChecker
    from peppertrace.core.pepper import ARM_JOINTS, MAX_VELOCITY, REST_POSTURE
    rospy = rospy_node
    cfg = yaml.safe_load((Path(__file__).parents[2] / "config" / "skeletal_model.yaml").read_text())
    cfg.update(filter="butterworth", filter_params={"butterworth": {"cutoff_hz": 2.0}})
    config = tmp_path / "skeletal_model.yaml"
    config.write_text(yaml.safe_dump(cfg))
    # The robot's arms are raised forward; the man in the photo holds his out to the sides.
    measured = dict(REST_POSTURE, LShoulderPitch=-1.0, RShoulderPitch=-1.0)
    js = rospy.Publisher("/joint_states", JointState, queue_size=5)
    stop = threading.Event()

    def robot():
        while not stop.wait(0.02):
            js.publish(JointState(name=list(ARM_JOINTS), position=[measured[j] for j in ARM_JOINTS]))
    threading.Thread(target=robot, daemon=True).start()
    col = Collector(rospy, TOPICS)
    launch = Launch(roscore, "skeletal_model.launch", "unit_test:=true", "start_enabled:=false",
                    f"config:={config}", "stub_count:=40", "stub_period:=0.25",
                    "stub_wait_for_go:=true", log=tmp_path / "launch.log")
    try:
        assert wait_for(lambda: col.connected("/skeletal_model"), 60), launch.output()[-3000:]
        rospy.set_param("/stub_camera/go", True)
        assert wait_for(lambda: "published image pair 4/40" in launch.output(), 30)
        rospy.wait_for_service("/skeletal_model/enable", 10)
        assert rospy.ServiceProxy("/skeletal_model/enable", SetBool)(True).success
        assert wait_for(lambda: len(col.get(LEFT)) >= 6, 60), launch.output()[-3000:]
        processed = last_status(col).get("processed", 0)
        assert wait_for(lambda: last_status(col).get("processed", 0) > processed + 2, 30)
    finally:
        stop.set()
        launch.stop()
        col.close()
        js.unregister()
        if rospy.has_param("/stub_camera/go"):
            rospy.delete_param("/stub_camera/go")
    logs = [m.data for m in col.get("/gui/system_logs")]
    fallback = [l for l in logs if "cannot run at the measured" in l]
    assert len(fallback) == 1 and fallback[0].startswith("[WARN]"), logs
    assert "butterworth" in fallback[0] and "using none" in fallback[0]
    left, right = col.get(LEFT), col.get(RIGHT)
    first = left[0].points[0]
    reach = 0.5 * MAX_VELOCITY["LShoulderPitch"] * 0.25 * 1.2   # one frame at half speed
    assert abs(first.positions[0] - measured["LShoulderPitch"]) <= reach, first.positions
    checker = RuleChecker(0.5, measured)
    for lm, rm in zip(left, right):
        for m in (lm, rm):
            checker.check(m.joint_names, [(p.positions, p.time_from_start.to_sec())
                                          for p in m.points])
    assert checker.found == [], [str(v) for v in checker.found[:5]]
    assert "Traceback" not in launch.output()
