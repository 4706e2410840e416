"""sensor_msgs/Image pixels as numpy arrays without cv_bridge (used by every node and the GUI)."""
import sys

import numpy as np
from sensor_msgs.msg import Image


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
