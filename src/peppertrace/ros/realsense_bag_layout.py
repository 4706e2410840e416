"""librealsense's ROS 1 recording layout (rosbag 2.0, file versions 2-4), as its own sources
define it (src/media/ros/ros_file_format.h, ros_writer.cpp, third-party/realsense-file/rosbag/msgs).

One place for the topic names, message types, definitions and md5sums, shared by the reader
(peppertrace.ros.realsense_bag) and the test recording writer (realsense_bag_writer), so both
follow the same layout. Topics (device 0, sensor <i>, stream <Stream>_<j>, e.g. Depth_0):

- /file_version                                  std_msgs/UInt32 (4 since librealsense 2.2x)
- /device_0/info, /device_0/sensor_<i>/info      diagnostic_msgs/KeyValue ("Name": "Stereo Module")
- /device_0/sensor_<i>/<Stream>_<j>/info          realsense_msgs/StreamInfo (fps, encoding)
- .../<Stream>_<j>/info/camera_info               sensor_msgs/CameraInfo (size, K, D, model name)
- .../<Stream>_<j>/image/data                      sensor_msgs/Image, frames at bag time = time
  since the start of the recording; librealsense 2.45+ writes "1" where frame_id goes (its
  header "version") and appends the depth units (float32) after the pixels
- .../<Stream>_<j>/image/metadata                  diagnostic_msgs/KeyValue, several per frame
- .../<Stream>_<j>/tf/<group>                      geometry_msgs/Transform: reference -> stream
- /device_0/sensor_<i>/option/<Name>/value         std_msgs/Float32 ("Depth_Units"; written
  "Depth Units", with a space, before librealsense 2.25) and .../description std_msgs/String
Static information is stamped at ros::TIME_MIN (0 s, 1 ns).
"""
import re
import struct

import numpy as np

FILE_VERSION_TOPIC = "/file_version"
LEGACY_FILE_VERSION_TOPIC = "/FILE_VERSION"   # file version 1 (librealsense 2.0 betas, 2017)
DEVICE = "/device_0"
STATIC_TIME = (0, 1)   # ros::TIME_MIN: librealsense's "static file info" time

STREAM_INFO_TYPE = "realsense_msgs/StreamInfo"
STREAM_INFO_MD5 = "311d7e24eac31bb87271d041bf70ff7d"
STREAM_INFO_TEXT = ("# This message defines meta information for a stream\n"
                    "# The stream type is expressed in the topic name\n\n"
                    "uint32 fps        # The nominal streaming rate, defined in Hz\n"
                    "string encoding   # Stream's data format\n"
                    "bool is_recommended # Is this stream recommended by RealSense SDK\n")
KEY_VALUE_TYPE = "diagnostic_msgs/KeyValue"
KEY_VALUE_MD5 = "cf57fdc6617a881a88c16e768132149c"
KEY_VALUE_TEXT = ("string key # what to label this value when viewing\n"
                  "string value # a value to track over time\n")
IMAGE_TYPE = "sensor_msgs/Image"
CAMERA_INFO_TYPE = "sensor_msgs/CameraInfo"

# /device_0/sensor_1/Color_0/image/data -> sensor 1, stream "Color", index 0
IMAGE_TOPIC = re.compile(r"^/device_(\d+)/sensor_(\d+)/([A-Za-z]+)_(\d+)/image/data$")
DEPTH_UNITS_TOPIC = re.compile(r"^/device_\d+/sensor_(\d+)/option/Depth[ _]Units/value$")
TF_TOPIC = re.compile(r"^/device_\d+/sensor_(\d+)/([A-Za-z]+)_(\d+)/tf/(\d+)$")

# librealsense's names for the encodings it writes (ros_file_format.h convert()).
COLOR_ENCODINGS = ("rgb8", "bgr8", "rgba8", "bgra8", "yuv422", "mono8", "8UC1")
DEPTH_ENCODINGS = ("mono16", "16UC1")


def stream_prefix(sensor, stream, index=0):
    return f"{DEVICE}/sensor_{sensor}/{stream}_{index}"


def image_topic(sensor, stream, index=0):
    return f"{stream_prefix(sensor, stream, index)}/image/data"


def metadata_topic(sensor, stream, index=0):
    return f"{stream_prefix(sensor, stream, index)}/image/metadata"


def stream_info_topic(sensor, stream, index=0):
    return f"{stream_prefix(sensor, stream, index)}/info"


def camera_info_topic(sensor, stream, index=0):
    return f"{stream_prefix(sensor, stream, index)}/info/camera_info"


def tf_topic(sensor, stream, index=0, group=0):
    return f"{stream_prefix(sensor, stream, index)}/tf/{group}"


def option_topic(sensor, name, part="value"):
    """``name`` as written: "Depth_Units" (librealsense 2.25+) or "Depth Units" (older)."""
    return f"{DEVICE}/sensor_{sensor}/option/{name}/{part}"


def message_classes():
    """genpy classes for the two types ROS here lacks, built from librealsense's definitions."""
    import genpy.dynamic
    classes = genpy.dynamic.generate_dynamic(STREAM_INFO_TYPE, STREAM_INFO_TEXT)
    classes.update(genpy.dynamic.generate_dynamic(KEY_VALUE_TYPE, KEY_VALUE_TEXT))
    return classes[STREAM_INFO_TYPE], classes[KEY_VALUE_TYPE]


class RawImage:
    """A sensor_msgs/Image read straight from its bytes (pixels as a numpy view, no copy),
    with the depth units librealsense 2.45+ appends (0.0 where absent)."""

    __slots__ = ("seq", "stamp", "frame_id", "height", "width", "encoding", "step", "pixels",
                 "depth_units")

    def __init__(self, buf):
        u32 = struct.Struct("<I")
        seq, secs, nsecs = struct.unpack_from("<3I", buf, 0)
        off = 12
        n = u32.unpack_from(buf, off)[0]
        self.frame_id = bytes(buf[off + 4:off + 4 + n]).decode("utf-8", "replace")
        off += 4 + n
        self.height, self.width = struct.unpack_from("<2I", buf, off)
        off += 8
        n = u32.unpack_from(buf, off)[0]
        self.encoding = bytes(buf[off + 4:off + 4 + n]).decode("ascii", "replace")
        off += 4 + n + 1   # is_bigendian: librealsense writes little-endian only
        self.step = u32.unpack_from(buf, off)[0]
        n = u32.unpack_from(buf, off + 4)[0]
        off += 8
        if off + n > len(buf) or self.step * self.height > n:
            raise ValueError(f"image message holds {len(buf) - off} bytes of pixels, its "
                             f"header says {self.step} x {self.height}: the bag is damaged")
        self.pixels = np.frombuffer(buf, np.uint8, n, off)
        self.depth_units = 0.0
        if self.frame_id == "1" and len(buf) >= off + n + 4:
            self.depth_units = struct.unpack_from("<f", buf, off + n)[0]
        self.seq, self.stamp = seq, secs + nsecs * 1e-9

    def array(self):
        """(height, width[, channels]) array of the pixels, uint8 or uint16."""
        rows = self.pixels[:self.step * self.height].reshape(self.height, self.step)
        if self.encoding in DEPTH_ENCODINGS:
            return rows.view("<u2")[:, :self.width]
        channels = max(1, self.step // max(self.width, 1))
        if self.encoding in ("yuv422",):
            return rows[:, :self.width * 2].reshape(self.height, self.width, 2)
        img = rows[:, :self.width * channels]
        return img.reshape(self.height, self.width, channels) if channels > 1 else img


def image_bytes(msg, depth_units=None):
    """A sensor_msgs/Image serialised as librealsense 2.45+ writes it (see RawImage)."""
    from io import BytesIO
    msg.header.frame_id = "1"
    buf = BytesIO()
    msg.serialize(buf)
    return buf.getvalue() + struct.pack("<f", float(depth_units or 0.0))


def rotation_to_quaternion(r):
    """(x, y, z, w) of a 3x3 rotation matrix (row-major nested lists or array)."""
    m = np.asarray(r, float).reshape(3, 3)
    w = np.sqrt(max(0.0, 1.0 + m[0, 0] + m[1, 1] + m[2, 2])) / 2
    x = np.sqrt(max(0.0, 1.0 + m[0, 0] - m[1, 1] - m[2, 2])) / 2
    y = np.sqrt(max(0.0, 1.0 - m[0, 0] + m[1, 1] - m[2, 2])) / 2
    z = np.sqrt(max(0.0, 1.0 - m[0, 0] - m[1, 1] + m[2, 2])) / 2
    x = np.copysign(x, m[2, 1] - m[1, 2])
    y = np.copysign(y, m[0, 2] - m[2, 0])
    z = np.copysign(z, m[1, 0] - m[0, 1])
    return float(x), float(y), float(z), float(w)


def quaternion_to_rotation(x, y, z, w):
    """Row-major 3x3 rotation of a unit quaternion (librealsense's quat2rot, transposed to rows)."""
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
