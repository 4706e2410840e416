"""The live skeletal model imitates each arm on its own (issue 16 item 1), on a real master.

The stub camera publishes a real photo (opencv-doc's messi5.jpg, a man with his arms out)
with everything beyond his right shoulder painted black, so MediaPipe sees his left arm and
not his right. Subscribed to what the node really sends: the left arm's controller gets
every command, the right arm's none; the status and events say which arm is imitated; the
head and hand commands that go out are finite, inside Pepper's limits and within the speed
rule.
"""
import math
import sys
from pathlib import Path

import cv2
import pytest
from trajectory_msgs.msg import JointTrajectory

from peppertrace.core.command_rule import violations
from peppertrace.core.pepper import JOINT_GROUPS, LEFT_ARM_JOINTS, joint_limits, max_velocity

sys.path.insert(0, str(Path(__file__).parent))
from skeletal_helpers import COUNT, TOPICS as ARM_TOPICS, check_arm, last_status, run_unit_test  # noqa: E402,E501

pytestmark = pytest.mark.ros
PHOTO = Path("/usr/share/doc/opencv-doc/examples/data/messi5.jpg")
TOPICS = {**ARM_TOPICS, **{JOINT_GROUPS[g][1]: JointTrajectory for g in JOINT_GROUPS}}
EXTRA = ("head", "left_hand", "right_hand")


def test_only_the_arm_in_view_is_commanded_and_the_status_says_which(roscore, rospy_node,
                                                                      tmp_path):
    img = cv2.imread(str(PHOTO))
    assert img is not None, f"{PHOTO} missing: run 'make setup' (Debian package opencv-doc)"
    img[:, :200] = 0   # his right arm (left in the image) beyond the shoulder
    path = tmp_path / "right_arm_hidden.png"
    cv2.imwrite(str(path), img)
    col, out = run_unit_test(roscore, rospy_node, tmp_path, f"stub_image:={path}",
                             topics=TOPICS, period=0.9)   # under camera_timeout_s, slow enough for a busy machine
    left = col.get(JOINT_GROUPS["left_arm"][1])
    assert len(left) == COUNT, out[-3000:]
    for m in left:
        check_arm(m, LEFT_ARM_JOINTS)
    assert col.get(JOINT_GROUPS["right_arm"][1]) == []
    status = last_status(col)
    assert status["tracked"]["left_arm"] is True and status["tracked"]["right_arm"] is False
    assert set(status["tracked"]) == set(JOINT_GROUPS)
    events = [m.data for m in col.get("/peppertrace/skeletal_model/events")]
    # Found once (again after each camera_ok, should a busy machine starve the camera).
    found = 1 + events.count("camera_ok")
    assert events.count("person_found") == events.count("left_arm_found") == found, events
    assert "right_arm_found" not in events and "person_lost" not in events
    logs = [m.data for m in col.get("/gui/system_logs")]
    assert any("[Skeletal Model] person found: imitating the left arm" in l for l in logs), logs
    assert any("[Skeletal Model] left arm found" in l for l in logs)
    angles = col.get("/peppertrace/joint_angles")
    assert len(angles) == COUNT
    # The joint angles carry every imitated joint; the held right arm at rest.
    assert "HeadYaw" in angles[-1].name and "RHand" in angles[-1].name
    # Head and hands: whatever was sent is safe (his face and left hand are in view).
    assert col.get(JOINT_GROUPS["head"][1]), "the face is in view: the head is imitated"
    limits = {j: joint_limits(j) for g in EXTRA for j in JOINT_GROUPS[g][0]}
    speeds = {j: max_velocity(j) for j in limits}
    for g in EXTRA:
        msgs = col.get(JOINT_GROUPS[g][1])
        previous = None
        for m in msgs:
            assert tuple(m.joint_names) == JOINT_GROUPS[g][0]
            points = [(p.positions, p.time_from_start.to_sec()) for p in m.points]
            for p, _ in points:
                assert all(math.isfinite(v) for v in p)
            bad = violations(m.joint_names, points, 0.5, previous, joints=tuple(limits),
                             limits=limits, max_velocity=speeds)
            assert bad == [], [str(v) for v in bad]
            previous = dict(zip(m.joint_names, points[-1][0]))
