"""Pepper's arms: joint names, limits, speeds (pepper_description URDF, Aldebaran docs).

Angles are radians; frames are the torso's (x forward, y left, z up).
"""
import math
from types import MappingProxyType

import numpy as np

from . import topics

LEFT_ARM_JOINTS = ("LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw")
RIGHT_ARM_JOINTS = ("RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw")
# The order of every 10-vector in PepperTrace (filters, safety, CSV columns).
ARM_JOINTS = LEFT_ARM_JOINTS + RIGHT_ARM_JOINTS

JOINT_LIMITS = MappingProxyType({
    "LShoulderPitch": (-2.08567, 2.08567),
    "LShoulderRoll": (0.00873, 1.56207),
    "LElbowYaw": (-2.08567, 2.08567),
    "LElbowRoll": (-1.56207, -0.00873),
    "LWristYaw": (-1.82387, 1.82387),
    "RShoulderPitch": (-2.08567, 2.08567),
    "RShoulderRoll": (-1.56207, -0.00873),
    "RElbowYaw": (-2.08567, 2.08567),
    "RElbowRoll": (0.00873, 1.56207),
    "RWristYaw": (-1.82387, 1.82387),
})

MAX_VELOCITY = MappingProxyType({
    "LShoulderPitch": 7.34, "LShoulderRoll": 9.23, "LElbowYaw": 7.34,
    "LElbowRoll": 9.23, "LWristYaw": 17.38,
    "RShoulderPitch": 7.34, "RShoulderRoll": 9.23, "RElbowYaw": 7.34,
    "RElbowRoll": 9.23, "RWristYaw": 17.38,
})

# Pepper's rest posture for the arms (arms hanging, slightly bent), as NAOqi's "Stand".
REST_POSTURE = MappingProxyType({
    "LShoulderPitch": 1.56, "LShoulderRoll": 0.14, "LElbowYaw": -1.22,
    "LElbowRoll": -0.52, "LWristYaw": 0.0,
    "RShoulderPitch": 1.56, "RShoulderRoll": -0.14, "RElbowYaw": 1.22,
    "RElbowRoll": 0.52, "RWristYaw": 0.0,
})

# Pepper's other joints, published at rest by the simulated robot.
OTHER_JOINTS_AT_REST = MappingProxyType({
    "HeadYaw": 0.0, "HeadPitch": -0.21, "HipRoll": 0.0, "HipPitch": -0.05,
    "KneePitch": 0.0, "LHand": 0.6, "RHand": 0.6,
})

# Head and hands (qibullet's pepper_description; the head pitch is Aldebaran's documented,
# stricter range, FACTS.md section 6): exported and checked when a recording commands them.
OTHER_JOINT_LIMITS = MappingProxyType({
    "HeadYaw": (-2.08567, 2.08567), "HeadPitch": (-0.7068, 0.4451),
    "LHand": (0.02, 0.98), "RHand": (0.02, 0.98),
})
OTHER_MAX_VELOCITY = MappingProxyType({
    "HeadYaw": 7.34, "HeadPitch": 9.23, "LHand": 12.56, "RHand": 12.56,
})
# Hands open from 0 to 1 rather than turning: their unit in a .qianim is "dimensionless".
DIMENSIONLESS_JOINTS = frozenset({"LHand", "RHand"})


# Every joint PepperTrace commands (arms, head, hands) -> limits / maximum speed: the command
# rule's default tables. The hip and knee are in neither: Pepper balances on them, so any
# command naming them is refused.
ALL_JOINT_LIMITS = MappingProxyType({**JOINT_LIMITS, **OTHER_JOINT_LIMITS})
ALL_MAX_VELOCITY = MappingProxyType({**MAX_VELOCITY, **OTHER_MAX_VELOCITY})


def hand_position(openness):
    """A hand's openness (0 closed .. 1 open, the hand topics' meaning) as LHand/RHand.

    The robot's hand joints span only 0.02 .. 0.98 (pepper_description): 0 and 1 are its most
    closed and most open, so openness is clamped into that range, not rescaled (0.5 stays 0.5).
    The command rule does the same to whatever reaches a hand topic.
    """
    lo, hi = OTHER_JOINT_LIMITS["LHand"]
    return min(max(float(openness), lo), hi)


def joint_limits(name):
    """(lower, upper) of any joint PepperTrace can command; KeyError for other names."""
    return JOINT_LIMITS[name] if name in JOINT_LIMITS else OTHER_JOINT_LIMITS[name]


def max_velocity(name):
    return MAX_VELOCITY[name] if name in MAX_VELOCITY else OTHER_MAX_VELOCITY[name]


ARM_COMMAND_TOPICS = MappingProxyType({
    "left": topics.LEFT_ARM_COMMAND,
    "right": topics.RIGHT_ARM_COMMAND,
})

HEAD_JOINTS = ("HeadYaw", "HeadPitch")
HAND_JOINTS = ("LHand", "RHand")
# The order of every imitated-joint vector once head and hands are imitated (angles.csv
# columns: the arm joints first, as before, then these).
IMITATED_JOINTS = ARM_JOINTS + HEAD_JOINTS + HAND_JOINTS

# One controller a part of the body: each is tracked, commanded and held on its own
# (pepper_dcm's controllers, FACTS.md section 6).
JOINT_GROUPS = MappingProxyType({
    "left_arm": (LEFT_ARM_JOINTS, topics.LEFT_ARM_COMMAND),
    "right_arm": (RIGHT_ARM_JOINTS, topics.RIGHT_ARM_COMMAND),
    "head": (HEAD_JOINTS, topics.HEAD_COMMAND),
    "left_hand": (("LHand",), topics.LEFT_HAND_COMMAND),
    "right_hand": (("RHand",), topics.RIGHT_HAND_COMMAND),
})

# --- kinematics ---------------------------------------------------------------------------
# Offsets from pepper_description (FACTS.md section 1), left arm; the right mirrors y.
# qibullet's URDF puts the shoulders at z 0.22582 (another torso origin): directions agree.
SHOULDER_OFFSET = (-0.057, 0.14974, 0.08682)
# The elbow is not on the shoulder's x axis: ignoring the 0.015 m puts the arm ~4.7 deg off.
ELBOW_OFFSET = (0.1812, 0.015, 0.00013)
# The forearm frame is pitched by this about y at the elbow-yaw joint (URDF rpy 0 -0.157079 0).
FOREARM_PITCH = -0.157079
WRIST_OFFSET = 0.15
HAND_OFFSET = 0.025

# Aldebaran's collision limit: LElbowRoll may not go below -78 deg while LElbowYaw <= -60 deg
# (the forearm would hit the torso); mirrored on the right.
COLLISION_ELBOW_YAW = math.radians(60.0)
COLLISION_ELBOW_ROLL = math.radians(78.0)

FK_POINTS = ("LShoulder", "LElbow", "LWrist", "LHand", "RShoulder", "RElbow", "RWrist", "RHand")

LOWER = np.array([JOINT_LIMITS[j][0] for j in ARM_JOINTS])
UPPER = np.array([JOINT_LIMITS[j][1] for j in ARM_JOINTS])
MAX_VELOCITY_VECTOR = np.array([MAX_VELOCITY[j] for j in ARM_JOINTS])
REST_VECTOR = np.array([REST_POSTURE[j] for j in ARM_JOINTS])
_INDEX = {name: i for i, name in enumerate(ARM_JOINTS)}


def angles_to_vector(angles, default=0.0):
    """Dict of joint -> rad (missing joints at `default`) to the 10-vector in ARM_JOINTS order."""
    return np.array([float(angles.get(j, default)) for j in ARM_JOINTS])


def vector_to_angles(vector):
    """10-vector in ARM_JOINTS order to a dict of joint -> rad (plain floats)."""
    return dict(zip(ARM_JOINTS, (float(v) for v in vector)))


def _rot_y(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2)


def _rot_z(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def _rot_x(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2)


def forward_kinematics_batch(q):
    """Vectorised FK: `q` is (N, 10) in ARM_JOINTS order; returns FK_POINTS -> (N, 3) arrays.

    Also returns "LForearmFrame"/"RForearmFrame": (N, 3, 3) rotations of the wrist-yaw link
    (columns are its axes in the torso frame), which the retargeting tests use for the hand.
    """
    q = np.atleast_2d(np.asarray(q, dtype=float))
    out = {}
    for side, sign, base in (("L", 1.0, 0), ("R", -1.0, 5)):
        pitch, roll, eyaw, eroll, wyaw = (q[:, base + k] for k in range(5))
        shoulder = np.array([SHOULDER_OFFSET[0], sign * SHOULDER_OFFSET[1], SHOULDER_OFFSET[2]])
        r_upper = _rot_y(pitch) @ _rot_z(roll)
        elbow_offset = np.array([ELBOW_OFFSET[0], sign * ELBOW_OFFSET[1], ELBOW_OFFSET[2]])
        elbow = shoulder + r_upper @ elbow_offset
        r_fore = r_upper @ _rot_y(np.full_like(pitch, FOREARM_PITCH)) @ _rot_x(eyaw) @ _rot_z(eroll)
        axis = r_fore[:, :, 0]
        wrist = elbow + WRIST_OFFSET * axis
        out[side + "Shoulder"] = np.broadcast_to(shoulder, elbow.shape).copy()
        out[side + "Elbow"] = elbow
        out[side + "Wrist"] = wrist
        out[side + "Hand"] = wrist + HAND_OFFSET * axis
        out[side + "WristFrame"] = r_fore @ _rot_x(wyaw)
    return out


def forward_kinematics(angles):
    """Shoulder, elbow, wrist and hand positions (numpy (3,), metres, torso frame) of both arms.

    `angles` maps joint names to radians; joints not given are at 0. Keys are FK_POINTS.
    """
    points = forward_kinematics_batch(angles_to_vector(angles)[None, :])
    return {name: points[name][0] for name in FK_POINTS}


def elbow_roll_limits(side, elbow_yaw):
    """(lower, upper) of the elbow roll of arm `side` ("L"/"R") given its elbow yaw.

    The plain URDF limits, narrowed by Aldebaran's collision limit (FACTS.md): with
    LElbowYaw <= -60 deg, LElbowRoll >= -78 deg; with RElbowYaw >= 60 deg, RElbowRoll <= 78 deg.
    """
    side = str(side)[:1].upper()
    if side not in ("L", "R"):
        raise ValueError(f"side {side!r} is neither 'L' nor 'R'")
    lo, hi = JOINT_LIMITS[side + "ElbowRoll"]
    if side == "L":
        if elbow_yaw <= -COLLISION_ELBOW_YAW:
            lo = max(lo, -COLLISION_ELBOW_ROLL)
    elif side == "R":
        if elbow_yaw >= COLLISION_ELBOW_YAW:
            hi = min(hi, COLLISION_ELBOW_ROLL)
    return lo, hi


def clamp_to_limits(vector):
    """Copy of a 10-vector clamped into the joint limits and the elbow collision limit.

    The elbow yaw is clamped first because it decides which elbow-roll range applies.
    Non-finite entries are left as they are: refusing them is the safety stage's job.
    """
    out = np.minimum(np.maximum(np.asarray(vector, dtype=float), LOWER), UPPER)
    if out[2] <= -COLLISION_ELBOW_YAW and out[3] < -COLLISION_ELBOW_ROLL:
        out[3] = -COLLISION_ELBOW_ROLL
    if out[7] >= COLLISION_ELBOW_YAW and out[8] > COLLISION_ELBOW_ROLL:
        out[8] = COLLISION_ELBOW_ROLL
    return out


def within_limits(vector, tol=1e-9):
    """True when a 10-vector is finite and inside all limits, the collision limit included."""
    v = np.asarray(vector, dtype=float)
    if v.shape != (10,) or not np.all(np.isfinite(v)):
        return False
    if np.any(v < LOWER - tol) or np.any(v > UPPER + tol):
        return False
    if v[2] <= -COLLISION_ELBOW_YAW and v[3] < -COLLISION_ELBOW_ROLL - tol:
        return False
    if v[7] >= COLLISION_ELBOW_YAW and v[8] > COLLISION_ELBOW_ROLL + tol:
        return False
    return True
