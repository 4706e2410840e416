"""sensor_msgs/Image as the skeletal model receives it: pixels left in rospy's buffer.

genpy's Image.deserialize copies the pixels out of the bytes rospy read (``data =
buff[start:end]``): 2.7 MB a 1280x720 colour frame and 1.8 MB its depth, 30 times a second,
on a machine whose cores the inference wants. ``ReceivedImage`` is the same message type
(same md5, so publishers connect as to Image) whose ``data`` is a memoryview of that buffer:
ros/images.image_view makes numpy views of it, so the pixels are not copied until MediaPipe
takes them.

``receive_s`` (the node's "receive" stage) is the CPU time the receiving thread spent since
its previous message: reading the socket into rospy's buffers (which copy each message
twice more, in rospy itself), the synchroniser and callbacks of that message, and this
deserialisation: all the work a frame costs before the worker sees it.
"""
import socket
import struct
import threading
import time

import numpy as np
from rospy import AnyMsg
from sensor_msgs.msg import Image

_HEAD = struct.Struct("<3II")      # seq, secs, nsecs, frame_id length
_SIZE = struct.Struct("<2II")      # height, width, encoding length
_TAIL = struct.Struct("<BII")      # is_bigendian, step, data length
_LENGTH = struct.Struct("<I")      # TCPROS: each message's length before it


_thread = threading.local()   # one rospy receiving thread per connection


class ReceivedImage(Image):
    __slots__ = ("receive_s",)

    def deserialize(self, buff):
        try:
            view = memoryview(buff)
            h = self.header
            h.seq, h.stamp.secs, h.stamp.nsecs, n = _HEAD.unpack_from(view, 0)
            end = _HEAD.size + n
            h.frame_id = bytes(view[_HEAD.size:end]).decode("utf-8", "replace")
            self.height, self.width, n = _SIZE.unpack_from(view, end)
            start = end + _SIZE.size
            end = start + n
            self.encoding = bytes(view[start:end]).decode("utf-8", "replace")
            self.is_bigendian, self.step, n = _TAIL.unpack_from(view, end)
            start = end + _TAIL.size
            if start + n > len(view):
                raise struct.error(f"data of {n} bytes past the message's end")
            self.data = view[start:start + n]
            h.stamp.canon()
        except struct.error as exc:
            import genpy
            raise genpy.DeserializationError(exc) from exc
        now = time.thread_time()
        last = getattr(_thread, "cpu_s", None)
        _thread.cpu_s = now
        self.receive_s = 0.0 if last is None else now - last
        return self


class DirectRead:
    """A subscriber connection's reading, one image message into its own buffer.

    rospy reads a message in recv calls of ``buff_size`` bytes (each a new bytes object),
    appends them to a BytesIO and copies the message out of it again (rospy/msg.py
    deserialize_messages): two copies of every frame in Python and many small reads. Its
    protocol object may read the rest of a message from the socket itself
    (``read_messages(b, msg_queue, sock)``), and this does: once the 4-byte length is in, the
    message's bytes go straight from the socket into one new array (one ``recv_into``), which
    ReceivedImage keeps as the pixels. The first recv is kept small so little passes
    through rospy's buffer. Anything unusual (a whole message already buffered) goes
    rospy's way.
    """

    FIRST_READ = 4096

    def __init__(self, protocol):
        self.protocol = protocol
        self.fallback = protocol.read_messages
        self.direct = 0      # messages read this way (the rest went rospy's)
        protocol.buff_size = self.FIRST_READ

    def __call__(self, b, msg_queue, sock):
        have = b.tell()
        if have < _LENGTH.size:
            return
        view = b.getbuffer()
        try:
            (size,) = _LENGTH.unpack_from(view, 0)
            if have >= _LENGTH.size + size:   # all there already: nothing to save
                view.release()
                return self.fallback(b, msg_queue, sock)
            dst = self._buffer(size)
            n = have - _LENGTH.size
            dst[:n] = view[_LENGTH.size:have]
        finally:
            view.release()
        b.seek(0)
        b.truncate(0)
        while n < size:
            # MSG_WAITALL: one call (one wake-up) for the rest of the frame, not one per
            # segment that arrived; it returns less only at a signal or the connection's end.
            got = sock.recv_into(dst[n:], size - n, socket.MSG_WAITALL)
            if not got:
                from rospy.exceptions import TransportTerminated
                raise TransportTerminated("unable to receive data from sender, check "
                                          "sender's logs for details")
            n += got
        msg_queue.append(self._message(dst))
        self.direct += 1

    def _buffer(self, size):
        """Where a message of `size` bytes goes: its own array, which its pixels view."""
        return memoryview(np.empty(size, np.uint8))

    def _message(self, data):
        return self.protocol.recv_data_class().deserialize(data)


class ArrivalRead(DirectRead):
    """DirectRead for a subscriber that only needs to know that a message came (an AnyMsg
    callback, as the recorder's "frames arrive" guard): every message is read into one
    buffer that is used again, and the callback gets an empty AnyMsg. rospy's own reading
    of a 0.7 MB frame 30 times a second (a buffer of buff_size bytes a recv, then two
    copies) was nearly all of the idle recorder's CPU."""

    def __init__(self, protocol):
        super().__init__(protocol)
        self._reused = np.empty(0, np.uint8)

    def _buffer(self, size):
        if len(self._reused) < size:
            self._reused = np.empty(size, np.uint8)
        return memoryview(self._reused)[:size]

    def _message(self, data):
        return AnyMsg()


def read_directly(subscriber, reader=DirectRead):
    """`reader` (DirectRead, or ArrivalRead for an AnyMsg subscriber that only counts
    arrivals) on each connection of a rospy Subscriber not yet reading so (call it now and
    then: connections come and go); returns how many were new."""
    impl = getattr(subscriber, "impl", None)
    new = 0
    for conn in list(getattr(impl, "connections", None) or ()):
        protocol = getattr(conn, "protocol", None)
        if protocol is not None and not isinstance(protocol.read_messages, DirectRead):
            protocol.read_messages = reader(protocol)
            new += 1
    return new
