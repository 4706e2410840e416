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
import struct
import threading
import time

from sensor_msgs.msg import Image

_HEAD = struct.Struct("<3II")      # seq, secs, nsecs, frame_id length
_SIZE = struct.Struct("<2II")      # height, width, encoding length
_TAIL = struct.Struct("<BII")      # is_bigendian, step, data length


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
