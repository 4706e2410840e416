"""A small reader for BVH (Biovision Hierarchy) motion capture, with forward kinematics.

Enough of the format for real mocap files: a HIERARCHY of ROOT / JOINT / End Site blocks with
OFFSET and CHANNELS (any order of X/Y/Z position and rotation channels), then MOTION with
`Frames:`, `Frame Time:` and one line of channel values per frame. Rotations are in degrees,
applied in the order the CHANNELS line lists them (intrinsic), as the format defines.

`joint_positions` gives every joint's position per frame (the file's units and axes); the
retargeting tests and benchmarks turn those into MediaPipe-like landmarks with `to_landmarks`.
"""
import math

import numpy as np

# BVH joint names of the usual skeletons -> MediaPipe Pose landmark rows.
# Each entry lists the names tried, first found wins (Mixamo, CMU and Xsens-like spellings).
LANDMARK_JOINTS = {
    11: ("LeftArm", "LeftShoulder", "upper_arm.L"),
    12: ("RightArm", "RightShoulder", "upper_arm.R"),
    13: ("LeftForeArm", "LeftElbow", "forearm.L"),
    14: ("RightForeArm", "RightElbow", "forearm.R"),
    15: ("LeftHand", "LeftWrist", "hand.L"),
    16: ("RightHand", "RightWrist", "hand.R"),
    23: ("LeftUpLeg", "LeftHip", "thigh.L"),
    24: ("RightUpLeg", "RightHip", "thigh.R"),
}


class BvhError(ValueError):
    """The text is not a BVH file this reader understands; the message says where."""


class Motion:
    """Parsed BVH: joint names, parents, offsets, channels and the (frames, channels) values."""

    def __init__(self, names, parents, offsets, channels, values, frame_time):
        self.names = names
        self.parents = parents
        self.offsets = offsets
        self.channels = channels
        self.values = values
        self.frame_time = frame_time

    @property
    def frames(self):
        return len(self.values)


def parse(text):
    """BVH text -> Motion. Raises BvhError naming the line for a malformed file."""
    tokens = text.split()
    pos = 0
    names, parents, offsets, channels = [], [], [], []
    stack = []

    def take():
        nonlocal pos
        if pos >= len(tokens):
            raise BvhError("BVH file ends inside its HIERARCHY: the file is cut short")
        pos += 1
        return tokens[pos - 1]

    if not tokens or tokens[0] != "HIERARCHY":
        raise BvhError("not a BVH file: it must start with HIERARCHY")
    pos = 1
    current = None
    while True:
        tok = take()
        if tok in ("ROOT", "JOINT"):
            name = take()
            names.append(name)
            parents.append(stack[-1] if stack else -1)
            offsets.append((0.0, 0.0, 0.0))
            channels.append(())
            current = len(names) - 1
        elif tok == "End":
            take()  # "Site"
            names.append(names[stack[-1]] + "_end")
            parents.append(stack[-1])
            offsets.append((0.0, 0.0, 0.0))
            channels.append(())
            current = len(names) - 1
        elif tok == "{":
            if current is None:
                raise BvhError("BVH HIERARCHY has a '{' without a joint before it")
            stack.append(current)
            current = None
        elif tok == "}":
            if not stack:
                raise BvhError("BVH HIERARCHY has an unmatched '}'")
            stack.pop()
            if not stack:
                break
        elif tok in ("OFFSET", "CHANNELS") and not stack:
            raise BvhError(f"BVH {tok} outside a joint's braces")
        elif tok == "OFFSET":
            try:
                offsets[stack[-1]] = tuple(float(take()) for _ in range(3))
            except ValueError as exc:
                raise BvhError(f"BVH OFFSET of {names[stack[-1]]} is not three numbers") from exc
        elif tok == "CHANNELS":
            count = take()
            if not count.isdigit():
                raise BvhError(f"BVH CHANNELS of {names[stack[-1]]} must start with a count")
            n = int(count)
            chans = tuple(take() for _ in range(n))
            for c in chans:
                if len(c) != 9 or c[0] not in "XYZ" or c[1:] not in ("position", "rotation"):
                    raise BvhError(f"BVH channel {c!r} of {names[stack[-1]]} is not known")
            channels[stack[-1]] = chans
        else:
            raise BvhError(f"unexpected {tok!r} in the BVH HIERARCHY")
    if tokens[pos:pos + 1] != ["MOTION"]:
        raise BvhError("BVH file has no MOTION section after its HIERARCHY")
    try:
        n_frames = int(tokens[pos + 2])
        frame_time = float(tokens[pos + 5])
    except (IndexError, ValueError) as exc:
        raise BvhError("BVH MOTION must give 'Frames: N' and 'Frame Time: T'") from exc
    width = sum(len(c) for c in channels)
    data = tokens[pos + 6:]
    if len(data) < n_frames * width:
        n_frames = len(data) // width  # a cut-off last frame is dropped, not guessed
    values = np.array(data[:n_frames * width], dtype=float).reshape(n_frames, width)
    return Motion(names, parents, np.array(offsets), channels, values, frame_time)


def _axis_rotation(axis, deg):
    a = np.radians(deg)
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    if axis == "X":
        rows = ((o, z, z), (z, c, -s), (z, s, c))
    elif axis == "Y":
        rows = ((c, z, s), (z, o, z), (-s, z, c))
    else:
        rows = ((c, -s, z), (s, c, z), (z, z, o))
    return np.stack([np.stack(r, -1) for r in rows], -2)


def joint_positions(motion):
    """(frames, joints, 3) global joint positions, in the order of `motion.names`."""
    n = motion.frames
    rots = [None] * len(motion.names)
    pos = np.zeros((n, len(motion.names), 3))
    col = 0
    for j, (parent, chans) in enumerate(zip(motion.parents, motion.channels)):
        local_t = np.broadcast_to(motion.offsets[j], (n, 3)).copy()
        local_r = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
        for c in chans:
            v = motion.values[:, col]
            col += 1
            if c.endswith("position"):
                local_t[:, "XYZ".index(c[0])] += v
            else:
                local_r = local_r @ _axis_rotation(c[0], v)
        if parent < 0:
            rots[j], pos[:, j] = local_r, local_t
        else:
            pos[:, j] = pos[:, parent] + np.einsum("nij,nj->ni", rots[parent], local_t)
            rots[j] = rots[parent] @ local_r
    return pos


def to_landmarks(motion, positions=None):
    """(frames, 33, 3) MediaPipe-like landmarks (shoulders, elbows, wrists, hips; NaN elsewhere).

    Only directions matter to the retargeting, so units and axes stay the file's.
    """
    positions = joint_positions(motion) if positions is None else positions
    out = np.full((len(positions), 33, 3), math.nan)
    for row, candidates in LANDMARK_JOINTS.items():
        for name in candidates:
            if name in motion.names:
                out[:, row] = positions[:, motion.names.index(name)]
                break
        else:
            raise BvhError(f"BVH skeleton has no joint for landmark {row} (tried "
                           f"{', '.join(candidates)}): joints are {', '.join(motion.names)}")
    return out
