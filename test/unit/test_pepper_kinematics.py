"""Pepper's forward kinematics: hand-worked poses, the limits, and pybullet on qibullet's URDF."""
import math
import re
from pathlib import Path

import numpy as np
import pytest

from peppertrace.core import pepper
from peppertrace.core.pepper import (ARM_JOINTS, JOINT_LIMITS, clamp_to_limits, elbow_roll_limits,
                                     forward_kinematics, forward_kinematics_batch, within_limits)

SH = np.array(pepper.SHOULDER_OFFSET)
UPPER = math.hypot(0.1812, 0.015)  # the 0.00013 z offset is below the tolerance used here


def unit(v):
    return v / np.linalg.norm(v)


def test_zero_pose_arm_forward_with_elbow_offset_and_forearm_pitch():
    p = forward_kinematics({})
    np.testing.assert_allclose(p["LShoulder"], SH)
    np.testing.assert_allclose(p["LElbow"], SH + [0.1812, 0.015, 0.00013])
    # The forearm is pitched 9 deg upward at zero angles (URDF rpy 0 -0.157079 0).
    fore = p["LWrist"] - p["LElbow"]
    np.testing.assert_allclose(fore, 0.15 * np.array([math.cos(0.157079), 0, math.sin(0.157079)]),
                               atol=1e-12)
    np.testing.assert_allclose(p["LHand"] - p["LWrist"], fore / 0.15 * 0.025, atol=1e-12)
    # Right arm mirrors the left in y.
    for name in ("Shoulder", "Elbow", "Wrist", "Hand"):
        np.testing.assert_allclose(p["R" + name], p["L" + name] * [1, -1, 1])


def test_arm_down():
    p = forward_kinematics({"LShoulderPitch": math.pi / 2, "RShoulderPitch": math.pi / 2})
    # Pitch +pi/2 turns x to -z: the elbow hangs 0.1812 below the shoulder, 0.015 outward.
    np.testing.assert_allclose(p["LElbow"] - SH, [0.00013, 0.015, -0.1812], atol=1e-12)
    np.testing.assert_allclose(p["RElbow"] - SH * [1, -1, 1], [0.00013, -0.015, -0.1812], atol=1e-12)
    # The forearm keeps its 9 deg pitch: forward of straight down by 9 deg.
    np.testing.assert_allclose(unit(p["LWrist"] - p["LElbow"]),
                               [math.sin(0.157079), 0, -math.cos(0.157079)], atol=1e-12)


def test_arm_sideways():
    p = forward_kinematics({"LShoulderRoll": math.pi / 2 - math.atan2(0.015, 0.1812)})
    # Roll opens the left arm toward +y; this roll puts the elbow exactly on the y axis.
    np.testing.assert_allclose(unit(p["LElbow"] - SH)[:2], [0, 1], atol=1e-3)
    p = forward_kinematics({"RShoulderRoll": -(math.pi / 2 - math.atan2(0.015, 0.1812))})
    np.testing.assert_allclose(unit(p["RElbow"] - SH * [1, -1, 1])[:2], [0, -1], atol=1e-3)


def test_elbow_bent_90_deg_inward():
    # Arm forward, elbow yaw 0, elbow roll -90 deg: the left forearm turns toward -y (inward).
    p = forward_kinematics({"LElbowRoll": -math.pi / 2})
    np.testing.assert_allclose(unit(p["LWrist"] - p["LElbow"]), [0, -1, 0], atol=1e-12)
    # With elbow yaw -90 deg the same bend points the forearm up (yaw turns about the upper arm).
    p = forward_kinematics({"LElbowYaw": -math.pi / 2, "LElbowRoll": -math.pi / 2})
    f = unit(p["LWrist"] - p["LElbow"])
    np.testing.assert_allclose(f, [-math.sin(0.157079), 0, math.cos(0.157079)], atol=1e-12)


def test_batch_matches_single_and_vectorises():
    rng = np.random.default_rng(1)
    q = rng.uniform(pepper.LOWER, pepper.UPPER, size=(50, 10))
    batch = forward_kinematics_batch(q)
    for i in (0, 17, 49):
        single = forward_kinematics(dict(zip(ARM_JOINTS, q[i])))
        for name in pepper.FK_POINTS:
            np.testing.assert_allclose(batch[name][i], single[name], atol=1e-14)


def test_elbow_roll_limits_collision():
    assert elbow_roll_limits("L", 0.0) == JOINT_LIMITS["LElbowRoll"]
    lo, hi = elbow_roll_limits("L", math.radians(-60))
    assert lo == pytest.approx(math.radians(-78)) and hi == JOINT_LIMITS["LElbowRoll"][1]
    assert elbow_roll_limits("R", math.radians(59.9)) == JOINT_LIMITS["RElbowRoll"]
    lo, hi = elbow_roll_limits("R", math.radians(90))
    assert hi == pytest.approx(math.radians(78)) and lo == JOINT_LIMITS["RElbowRoll"][0]
    with pytest.raises(ValueError):
        elbow_roll_limits("X", 0.0)


def test_clamp_to_limits_honours_collision_limit():
    v = np.array([3, -1, -1.5, -1.56, 5, -3, 1, 2.0, 1.56, -5])
    c = clamp_to_limits(v)
    assert within_limits(c)
    assert c[0] == JOINT_LIMITS["LShoulderPitch"][1] and c[1] == JOINT_LIMITS["LShoulderRoll"][0]
    assert c[3] == pytest.approx(-math.radians(78))  # yaw -1.5 <= -60 deg
    assert c[8] == pytest.approx(math.radians(78))   # yaw 2.0 >= 60 deg
    assert not within_limits(v)
    assert not within_limits(np.full(10, np.nan))
    inside = pepper.REST_VECTOR
    np.testing.assert_array_equal(clamp_to_limits(inside), inside)


# --- pybullet on the URDF that qibullet ships (both are in requirements.txt) -----------------

def _pepper_urdf_without_meshes(tmp_path):
    """qibullet's pepper.urdf, read from its installed package, with meshes stripped.

    The meshes ship zipped in qibullet; FK needs only the joints, so the visual and collision
    elements go (the file is written to a temp dir, never into the repo).
    """
    import qibullet
    text = (Path(qibullet.__file__).parent / "robot_data" / "pepper.urdf").read_text()
    text = re.sub(r"<visual>.*?</visual>|<collision>.*?</collision>", "", text, flags=re.S)
    out = tmp_path / "pepper_nomesh.urdf"
    out.write_text(text)
    return out


def test_fk_matches_pybullet_on_qibullet_urdf(tmp_path):
    import pybullet as pb
    client = pb.connect(pb.DIRECT)
    try:
        robot = pb.loadURDF(str(_pepper_urdf_without_meshes(tmp_path)), useFixedBase=True,
                            physicsClientId=client)
        joints, links = {}, {}
        for i in range(pb.getNumJoints(robot, physicsClientId=client)):
            info = pb.getJointInfo(robot, i, physicsClientId=client)
            joints[info[1].decode()] = i
            links[info[12].decode()] = i
        link_of = {"LShoulder": "LShoulder", "LElbow": "LElbow", "LWrist": "l_wrist",
                   "LHand": "l_hand", "RShoulder": "RShoulder", "RElbow": "RElbow",
                   "RWrist": "r_wrist", "RHand": "r_hand"}

        def pose(link):
            st = pb.getLinkState(robot, links[link], computeForwardKinematics=True,
                                 physicsClientId=client)
            return np.array(st[4]), np.array(pb.getMatrixFromQuaternion(st[5])).reshape(3, 3)

        rng = np.random.default_rng(7)
        samples = [np.zeros(10), pepper.REST_VECTOR] + list(
            clamp_to_limits(rng.uniform(pepper.LOWER, pepper.UPPER)) for _ in range(40))
        for q in samples:
            for name, value in zip(ARM_JOINTS, q):
                pb.resetJointState(robot, joints[name], value, physicsClientId=client)
            t_pos, t_rot = pose("torso")
            ours = forward_kinematics(dict(zip(ARM_JOINTS, q)))
            for key, link in link_of.items():
                pos, _ = pose(link)
                theirs = t_rot.T @ (pos - t_pos)
                # qibullet's torso origin sits 0.139 m lower: compare relative to the shoulder.
                sh = "LShoulder" if key[0] == "L" else "RShoulder"
                sh_pos = t_rot.T @ (pose(link_of[sh])[0] - t_pos)
                np.testing.assert_allclose(theirs - sh_pos, ours[key] - ours[sh], atol=1e-6,
                                           err_msg=f"{key} at {q}")
            assert abs(sh_pos[1]) == pytest.approx(0.14974) and sh_pos[0] == pytest.approx(-0.057)
    finally:
        pb.disconnect(client)
