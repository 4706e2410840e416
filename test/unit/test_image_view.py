"""ros.images.image_view: a sensor_msgs/Image's pixels without cv_bridge's copy."""
import numpy as np
import pytest
from sensor_msgs.msg import Image

from peppertrace.ros.images import image_view


def msg(arr, encoding, step=None, big=False, pad=0):
    h, w = arr.shape[:2]
    raw = arr.astype(arr.dtype.newbyteorder(">" if big else "<")).tobytes()
    row = len(raw) // h
    rows = [raw[i * row:(i + 1) * row] + b"\0" * pad for i in range(h)]
    return Image(height=h, width=w, encoding=encoding, is_bigendian=int(big),
                 step=step if step is not None else row + pad, data=b"".join(rows))


def test_colour_is_a_view_of_the_message_data():
    bgr = np.random.default_rng(1).integers(0, 255, (4, 5, 3), dtype=np.uint8)
    m = msg(bgr, "bgr8")
    view = image_view(m, np.uint8, 3)
    assert np.array_equal(view, bgr) and not view.flags.owndata


@pytest.mark.parametrize("big", [False, True])
def test_depth_either_byte_order_and_padded_rows(big):
    depth = np.arange(20, dtype=np.uint16).reshape(4, 5) * 300
    assert np.array_equal(image_view(msg(depth, "16UC1", big=big, pad=6), np.uint16, 1), depth)
    metres = depth.astype(np.float32) / 1000
    assert np.array_equal(image_view(msg(metres, "32FC1", big=big), np.float32, 1), metres)


def test_short_data_names_the_sizes():
    m = msg(np.zeros((4, 5, 3), np.uint8), "bgr8")
    m.data = m.data[:-1]
    with pytest.raises(ValueError, match="5x4 with step 15 needs 60 bytes, message has 59"):
        image_view(m, np.uint8, 3)
