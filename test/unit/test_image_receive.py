"""ros.image_receive.ReceivedImage: an Image deserialised without copying its pixels."""
import io
import time

import genpy
import numpy as np
import pytest
from sensor_msgs.msg import Image

from peppertrace.ros.image_receive import ReceivedImage
from peppertrace.ros.images import color_pixels


def serialised(msg):
    buff = io.BytesIO()
    msg.serialize(buff)
    return buff.getvalue()


def test_fields_match_genpys_and_pixels_are_not_copied():
    bgr = np.random.default_rng(3).integers(0, 255, (6, 7, 3), dtype=np.uint8)
    sent = Image(height=6, width=7, encoding="bgr8", is_bigendian=0, step=21,
                 data=bgr.tobytes())
    sent.header.seq, sent.header.frame_id = 41, "camera_color_optical_frame"
    sent.header.stamp = genpy.Time(1700000000, 123456789)
    raw = serialised(sent)
    ours, theirs = ReceivedImage().deserialize(raw), Image().deserialize(raw)
    for field in ("height", "width", "encoding", "is_bigendian", "step"):
        assert getattr(ours, field) == getattr(theirs, field), field
    assert ours.header == theirs.header
    assert bytes(ours.data) == theirs.data and ours.receive_s >= 0
    img, order = color_pixels(ours)
    assert order == "bgr" and np.array_equal(img, bgr)
    assert np.shares_memory(img, np.frombuffer(raw, np.uint8)), "the pixels were copied"
    assert ReceivedImage._md5sum == Image._md5sum and ReceivedImage._type == Image._type


def test_a_truncated_message_is_a_deserialisation_error():
    raw = serialised(Image(height=2, width=2, encoding="mono8", step=2, data=bytes(4)))
    with pytest.raises(genpy.DeserializationError):
        ReceivedImage().deserialize(raw[:-1])
    with pytest.raises(genpy.DeserializationError):
        ReceivedImage().deserialize(raw[:10])


def test_receive_time_is_the_receiving_threads_cpu_since_its_previous_message():
    import threading
    raw = serialised(Image(height=2, width=2, encoding="mono8", step=2, data=bytes(4)))
    got = []

    def receiver():   # a fresh thread, as rospy has one per connection
        ReceivedImage().deserialize(raw)
        t = time.thread_time()
        while time.thread_time() - t < 0.05:   # work between two messages (CPU, not sleep)
            pass
        time.sleep(0.1)                         # waiting for the socket costs nothing
        got.append(ReceivedImage().deserialize(raw).receive_s)

    th = threading.Thread(target=receiver)
    th.start()
    th.join()
    assert 0.05 <= got[0] < 0.1
