"""ros.image_receive.read_directly: image messages read from the socket straight into their
own buffer, over a real master and real TCPROS connections, arrive whole and unchanged."""
import threading

import numpy as np
from sensor_msgs.msg import Image

from peppertrace.ros.image_receive import DirectRead, ReceivedImage, read_directly
from peppertrace.ros.images import color_pixels
from helpers import wait_until

TOPIC = "/test_direct_read/image"


def _frames():
    """A large frame (many reads), a tiny one (within the first read) and one in between."""
    rng = np.random.default_rng(7)
    return [rng.integers(0, 255, (h, w, 3), dtype=np.uint8)
            for h, w in ((720, 1280), (2, 3), (240, 320), (720, 1280))]


def test_images_arrive_whole_through_the_direct_read(rospy_node):
    rospy = rospy_node
    got, lock = [], threading.Lock()

    def on_image(msg):
        img, _ = color_pixels(msg)
        with lock:
            got.append((msg.header.seq, img.copy(), msg.receive_s))

    sub = rospy.Subscriber(TOPIC, ReceivedImage, on_image, queue_size=10, buff_size=2 ** 24,
                           tcp_nodelay=True)
    pub = rospy.Publisher(TOPIC, Image, queue_size=10)
    try:
        wait_until(lambda: pub.get_num_connections() and sub.get_num_connections(), 10,
                   "the subscriber to connect")
        assert read_directly(sub) == 1
        assert read_directly(sub) == 0, "a connection is taken over once"
        conn = sub.impl.connections[0]
        assert isinstance(conn.protocol.read_messages, DirectRead)
        frames = _frames()
        for seq, f in enumerate(frames * 3):
            pub.publish(Image(height=f.shape[0], width=f.shape[1], encoding="bgr8",
                              is_bigendian=0, step=3 * f.shape[1], data=f.tobytes()))
            rospy.sleep(0.02)
        wait_until(lambda: len(got) >= 3 * len(frames), 15, "every image to arrive")
        with lock:
            for i, (_seq, img, receive_s) in enumerate(got):
                want = frames[i % len(frames)]
                assert img.shape == want.shape and np.array_equal(img, want), i
                assert receive_s >= 0
        # The large frames were read directly, the tiny one (inside the first read) rospy's way.
        assert conn.protocol.read_messages.direct >= 2 * 3
    finally:
        sub.unregister()
        pub.unregister()


def test_the_pixels_are_the_arrays_own_buffer_not_rospys(rospy_node):
    """Two messages read one after the other keep their own pixels (no shared buffer)."""
    rospy = rospy_node
    got = []
    sub = rospy.Subscriber(TOPIC + "2", ReceivedImage, got.append, queue_size=10,
                           buff_size=2 ** 24)
    pub = rospy.Publisher(TOPIC + "2", Image, queue_size=10)
    try:
        wait_until(lambda: pub.get_num_connections() and sub.get_num_connections(), 10,
                   "the subscriber to connect")
        read_directly(sub)
        for value in (1, 2):
            pub.publish(Image(height=480, width=640, encoding="mono8", step=640,
                              data=bytes([value]) * (480 * 640)))
            rospy.sleep(0.05)
        wait_until(lambda: len(got) == 2, 10, "both images")
        first, second = (np.frombuffer(m.data, np.uint8) for m in got)
        assert (first == 1).all() and (second == 2).all()
        assert not np.shares_memory(first, second)
    finally:
        sub.unregister()
        pub.unregister()


def test_arrivals_are_counted_without_keeping_the_frames(rospy_node):
    """ArrivalRead (the recorder's "frames arrive" guard): every frame, large or tiny, calls
    the AnyMsg callback once, in order with the rest of the stream, and all large ones go
    through the one reused buffer."""
    from peppertrace.ros.image_receive import ArrivalRead
    rospy = rospy_node
    heard = []
    sub = rospy.Subscriber(TOPIC + "3", rospy.AnyMsg, heard.append, queue_size=10,
                           buff_size=2 ** 24)
    pub = rospy.Publisher(TOPIC + "3", Image, queue_size=10)
    try:
        wait_until(lambda: pub.get_num_connections() and sub.get_num_connections(), 10,
                   "the subscriber to connect")
        assert read_directly(sub, ArrivalRead) == 1
        reader = sub.impl.connections[0].protocol.read_messages
        frames = _frames()
        for f in frames * 2:
            pub.publish(Image(height=f.shape[0], width=f.shape[1], encoding="bgr8",
                              step=3 * f.shape[1], data=f.tobytes()))
            rospy.sleep(0.02)
        wait_until(lambda: len(heard) >= 2 * len(frames), 15, "every frame to be heard")
        rospy.sleep(0.2)
        assert len(heard) == 2 * len(frames)
        assert all(isinstance(m, rospy.AnyMsg) for m in heard)
        assert reader.direct >= 2 * 3
        # One buffer, grown to the largest message (its pixels plus the header).
        assert max(f.nbytes for f in frames) < len(reader._reused) < max(
            f.nbytes for f in frames) + 1024
    finally:
        sub.unregister()
        pub.unregister()
