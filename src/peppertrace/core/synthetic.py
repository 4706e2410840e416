"""Synthetic MediaPipe landmarks of a person posed like Pepper: for tests and benchmarks.

A Pepper arm pose is turned into a human one by taking the directions of Pepper's upper arms
and forearms (from forward kinematics) and laying human-length segments along them, then the
body is turned and placed in front of a camera (optical frame: x right, y down, z forward).
The hands carry MediaPipe's pinky and index landmarks so that the palm normal is Pepper's
(see `peppertrace.core.wrist` for the wrist-yaw convention).
`gesture(t)` is a waving motion of Pepper's own arms (the GUI's sample and benchmark feed).
"""
import math

import numpy as np

from .pepper import LOWER, UPPER, forward_kinematics_batch

# Body frame (x forward, y left, z up) to camera optical frame, person facing the camera.
BODY_TO_CAMERA = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]])


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _rot_z(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def human_landmarks(q, rng=None, distance=(1.5, 3.5), max_turn_deg=30.0, noise_m=1e-3,
                    world=False, hands=True):
    """(N, 33, 3) landmarks of people holding Pepper poses `q` (N, 10); NaN where unused.

    Human proportions vary per person (upper arm 0.26-0.34 m, forearm 0.22-0.30 m, shoulder
    half-width 0.16-0.22 m); the person stands `distance` metres away, turned about the
    vertical by up to `max_turn_deg`, shifted sideways; `noise_m` is the half-width of the
    uniform noise added to every coordinate. `world=True` gives MediaPipe's world landmarks
    instead (hip-centred, same axes as the camera).
    """
    rng = np.random.default_rng(0) if rng is None else rng
    q = np.atleast_2d(np.asarray(q, dtype=float))
    n = len(q)
    fk = forward_kinematics_batch(q)
    upper = rng.uniform(0.26, 0.34, (n, 1))
    fore = rng.uniform(0.22, 0.30, (n, 1))
    half = rng.uniform(0.16, 0.22, (n, 1))
    body = np.full((n, 33, 3), np.nan)
    zero = np.zeros((n, 1))
    for side, sign, sh, el, wr, pinky, index in (("L", 1, 11, 13, 15, 17, 19),
                                                 ("R", -1, 12, 14, 16, 18, 20)):
        s = np.hstack([zero, sign * half, zero])
        e = s + upper * _unit(fk[side + "Elbow"] - fk[side + "Shoulder"])
        w = e + fore * _unit(fk[side + "Wrist"] - fk[side + "Elbow"])
        body[:, sh], body[:, el], body[:, wr] = s, e, w
        if hands:
            # Pepper's own hand (URDF): the index finger on the wrist frame's -y on the left
            # (+y on the right), the pinky opposite, the palm toward -z (core.wrist).
            frame = fk[side + "WristFrame"]
            x, y = frame[:, :, 0], frame[:, :, 1]
            body[:, index] = w + 0.08 * x - sign * 0.04 * y
            body[:, pinky] = w + 0.08 * x + sign * 0.04 * y
        body[:, 23 if side == "L" else 24] = np.hstack([zero, sign * 0.1 * np.ones((n, 1)),
                                                        -0.5 * np.ones((n, 1))])
    turn = np.radians(rng.uniform(-max_turn_deg, max_turn_deg, n))
    rot = BODY_TO_CAMERA @ _rot_z(turn)
    cam = np.einsum("nij,nkj->nki", rot, body)
    if world:
        cam = cam - 0.5 * (cam[:, 23:24] + cam[:, 24:25])
    else:
        cam = cam + np.stack([rng.uniform(-0.5, 0.5, n), rng.uniform(-0.3, 0.3, n),
                              rng.uniform(*distance, n)], -1)[:, None, :]
    if noise_m:
        cam = cam + rng.uniform(-noise_m, noise_m, cam.shape)
    return cam


def arm_directions(q):
    """Unit upper-arm and forearm directions (N, 4, 3): L upper, L fore, R upper, R fore."""
    fk = forward_kinematics_batch(q)
    return np.stack([_unit(fk["LElbow"] - fk["LShoulder"]), _unit(fk["LWrist"] - fk["LElbow"]),
                     _unit(fk["RElbow"] - fk["RShoulder"]), _unit(fk["RWrist"] - fk["RElbow"])], 1)


def random_poses(n, rng=None):
    """`n` random arm poses uniformly inside the limits (collision limit included)."""
    from .pepper import COLLISION_ELBOW_ROLL, COLLISION_ELBOW_YAW
    rng = np.random.default_rng(0) if rng is None else rng
    q = rng.uniform(LOWER, UPPER, (n, 10))
    # Redraw the elbow roll where the collision limit forbids it (no pile-up on its edge).
    bad = (q[:, 2] <= -COLLISION_ELBOW_YAW) & (q[:, 3] < -COLLISION_ELBOW_ROLL)
    q[bad, 3] = rng.uniform(-COLLISION_ELBOW_ROLL, UPPER[3], bad.sum())
    bad = (q[:, 7] >= COLLISION_ELBOW_YAW) & (q[:, 8] > COLLISION_ELBOW_ROLL)
    q[bad, 8] = rng.uniform(LOWER[8], COLLISION_ELBOW_ROLL, bad.sum())
    return q


def gesture(t):
    """Ten angles at time t (s): right hand waves above the shoulder, left arm swings."""
    w = 2 * math.pi * 0.5
    q = np.array([
        0.9 + 0.5 * math.sin(w * 0.5 * t),          # LShoulderPitch: swings fore and aft
        0.25 + 0.15 * math.sin(w * 0.5 * t + 1.0),  # LShoulderRoll
        -1.2 + 0.3 * math.sin(w * 0.3 * t),         # LElbowYaw
        -0.35 - 0.4 * math.sin(w * 0.5 * t),        # LElbowRoll: straight (limit) at times
        0.0 + 0.6 * math.sin(w * 0.4 * t),          # LWristYaw
        -0.9 + 0.1 * math.sin(w * t),               # RShoulderPitch: arm raised
        -0.35 - 0.25 * math.sin(w * t),             # RShoulderRoll: waving out and in
        1.5 + 0.2 * math.sin(w * t + 0.5),          # RElbowYaw
        1.0 + 0.45 * math.sin(w * t + 1.2),         # RElbowRoll
        0.4 * math.sin(w * 0.7 * t),                # RWristYaw
    ])
    return np.clip(q, LOWER, UPPER)
