"""sensor_msgs/Image pixels as numpy arrays without cv_bridge (used by every node and the GUI)."""
import sys

import cv2
import numpy as np
from sensor_msgs.msg import Image

from peppertrace.core.depth import depth_scale_for_encoding

# Colour encodings taken: channels, and how to reach an order MediaPipe or OpenCV reads
# without a copy where there is one (rgb8 is what a RealSense publishes, MediaPipe's own).
COLOR_ENCODINGS = {"bgr8": (3, None, "bgr"), "rgb8": (3, None, "rgb"),
                   "bgra8": (4, cv2.COLOR_BGRA2BGR, "bgr"), "rgba8": (4, cv2.COLOR_RGBA2RGB, "rgb"),
                   "mono8": (1, cv2.COLOR_GRAY2RGB, "rgb")}
DEPTH_DTYPES = {"16UC1": np.uint16, "mono16": np.uint16, "32FC1": np.float32}


class ImageProblem(ValueError):
    """A frame that cannot be used; `kind` groups them (each kind is reported once)."""

    def __init__(self, kind, text):
        super().__init__(text)
        self.kind = kind


def image_view(msg, dtype, channels):
    """The pixels of a sensor_msgs/Image as a numpy view of ``msg.data`` (no copy).

    cv_bridge would copy (and convert) every frame; a view costs nothing, and the pixels
    are copied once, by whoever needs them in another form. Rows padded past the width
    (``step``) stay a strided view. ValueError names a message whose fields disagree.
    """
    dtype = np.dtype(dtype)
    h, w = int(msg.height), int(msg.width)
    row = w * channels * dtype.itemsize
    step = int(msg.step) or row
    data = msg.data
    if isinstance(data, str):
        data = data.encode("latin-1")
    elif not isinstance(data, (bytes, bytearray, memoryview)):
        data = np.asarray(data, np.uint8).tobytes()
    if h <= 0 or w <= 0 or step < row or len(data) < step * h:
        raise ValueError(f"{msg.encoding} image {w}x{h} with step {msg.step} needs "
                         f"{max(step, row) * h} bytes, message has {len(data)}")
    rows = np.frombuffer(data, np.uint8, count=step * h).reshape(h, step)[:, :row]
    big = bool(msg.is_bigendian)
    arr = rows.view(dtype.newbyteorder(">" if big else "<"))
    if dtype.itemsize > 1 and big != (sys.byteorder == "big"):
        arr = arr.astype(dtype)
    return arr.reshape((h, w, channels) if channels > 1 else (h, w))


def bgr_message(img, header):
    """A bgr8 sensor_msgs/Image from an (h, w, 3) uint8 array, with the given header."""
    h, w = img.shape[:2]
    return Image(header=header, height=h, width=w, encoding="bgr8", is_bigendian=0,
                 step=w * 3, data=np.ascontiguousarray(img, dtype=np.uint8).tobytes())


def color_pixels(msg):
    """(H, W, 3) uint8 pixels of a colour image and their order ("bgr" or "rgb").

    ImageProblem for an encoding not taken; ValueError (image_view) for inconsistent fields.
    """
    if msg.encoding not in COLOR_ENCODINGS:
        raise ImageProblem("color_encoding", f"colour image encoding {msg.encoding!r} is not "
                                             "supported: publish bgr8 or rgb8")
    channels, code, order = COLOR_ENCODINGS[msg.encoding]
    img = image_view(msg, np.uint8, channels)
    return (img if code is None else cv2.cvtColor(img, code)), order


def depth_pixels(msg, shape):
    """(depth array, metres per unit) of a depth image aligned to a colour frame of `shape`."""
    scale = depth_scale_for_encoding(msg.encoding)
    if scale is None or msg.encoding not in DEPTH_DTYPES:
        raise ImageProblem("depth_encoding", f"depth image encoding {msg.encoding!r} is not "
                                             "supported: publish 16UC1 (mm) or 32FC1 (m)")
    depth = image_view(msg, DEPTH_DTYPES[msg.encoding], 1)
    if depth.shape[:2] != shape[:2]:
        raise ImageProblem("depth_size", f"depth {depth.shape[1]}x{depth.shape[0]} and colour "
                                         f"{shape[1]}x{shape[0]} differ: align depth to colour "
                                         "(align_depth:=true)")
    return depth, scale
