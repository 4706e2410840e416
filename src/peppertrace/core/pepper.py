"""Pepper's arms: joint names, limits, speeds (pepper_description URDF, Aldebaran docs).

Angles are radians; frames are the torso's (x forward, y left, z up).
"""
from types import MappingProxyType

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

ARM_COMMAND_TOPICS = MappingProxyType({
    "left": "/pepper_dcm/LeftArm_controller/command",
    "right": "/pepper_dcm/RightArm_controller/command",
})
