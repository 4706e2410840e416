"""sensor_msgs/Image as the skeletal model receives it: pixels left in rospy's buffer.

genpy's Image.deserialize copies the pixels out of the bytes rospy read (``data =
buff[start:end]``): 2.7 MB a 1280x720 colour frame and 1.8 MB its depth, 30 times a second,
on a machine whose cores the inference wants. ``ReceivedImage`` is the same message type
(same md5, so publishers connect as to Image) whose ``data`` is a memoryview of that buffer:
ros/images.image_view makes numpy views of it, so the pixels are not copied until MediaPipe
takes them. ``receive_s`` is the time deserialising took (the node's "receive" stage).
"""
import struct
import time

from sensor_msgs.msg import Image

_HEAD = struct.Struct("<3II")      # seq, secs, nsecs, frame_id length
_SIZE = struct.Struct("<2II")      # height, width, encoding length
_TAIL = struct.Struct("<BII")      # is_bigendian, step, data length


class ReceivedImage(Image):
    __slots__ = ("receive_s",)

    def deserialize(self, buff):
        t0 = time.perf_counter()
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
        self.receive_s = time.perf_counter() - t0
        return self
