"""ROS 1 ``.bag`` recordings as frame sources: RealSense recordings and plain camera bags.

``open_recording`` is ``peppertrace.io.sources.open_source`` with ``.bag`` files read here, with
rosbag, rather than through pyrealsense2's playback:

- a RealSense recording (``/file_version`` and librealsense's ``/device_0/...`` topics, see
  realsense_bag_layout), uncompressed, LZ4 or bz2, plays through ``RosbagRealSense``: colour,
  depth aligned to colour with the recorded intrinsics, extrinsics and depth units
  (peppertrace.core.align, pixel for pixel what ``rs.align`` gives), and the cameras'
  timestamps. rosbag reads every frame, in order, on any machine; pyrealsense2's playback
  pipeline can drop the first frameset when the machine is busy as it starts, and it kills
  the process (segmentation fault) on a bz2-compressed bag (``rosbag compress``'s default).
  Only a version 1 recording (librealsense 2.0 betas), whose layout rosbag cannot map, goes
  to pyrealsense2. The reader is named in ``source.describe()`` (which the video driver and
  ``peppertrace offline`` print);
- another ROS 1 bag plays when its colour and aligned depth ``sensor_msgs/Image`` topics are
  named (``color_topic``/``depth_topic``), with a CameraInfo from the colour topic's namespace;
  without them the message lists the bag's Image topics;
- a truncated or unclosed bag, or a file that is no bag, gets a message saying so.
"""
import functools

import numpy as np

from ..core.align import align_depth_to_color, is_aligned
from ..core.depth import Intrinsics
from ..io.sources import Frame, SourceError, _Source, open_source
from . import realsense_bag_layout as L

PYREALSENSE_COMPRESSIONS = ("none", "lz4")


def open_bag(path, max_frames=None, color_topic=None, depth_topic=None):
    """The source for one ``.bag`` file (see the module's description); raises SourceError."""
    bag = _open_index(path)
    topics = bag.get_type_and_topic_info().topics
    if color_topic or depth_topic:
        return ImageTopicsBag(path, bag, topics, color_topic, depth_topic, max_frames)
    legacy = L.LEGACY_FILE_VERSION_TOPIC in topics
    if not legacy and (L.FILE_VERSION_TOPIC not in topics or not _streams(topics, "Color")):
        bag.close()
        raise SourceError(_not_realsense(path, topics))
    if not legacy:
        return RosbagRealSense(path, bag, topics, max_frames)
    # Version 1 (librealsense 2.0 betas, realsense_legacy_msgs) is a layout only
    # pyrealsense2 reads.
    compression = bag.get_compression_info().compression
    if compression not in PYREALSENSE_COMPRESSIONS:
        reason = f"pyrealsense2 cannot read {compression}-compressed bags"
    else:
        try:
            from ..io.sources import RealSenseSource
            source = RealSenseSource(path, max_frames)
            bag.close()
            return source
        except ImportError:
            reason = "pyrealsense2 is not installed"
        except SourceError as exc:
            reason = f"pyrealsense2 refused it: {exc.__cause__ or exc}"
    bag.close()
    raise SourceError(f"{path}: a RealSense recording of file version 1 (librealsense 2.0 "
                      f"betas) that only pyrealsense2 reads, and {reason}: "
                      + ("'rosbag decompress' it, then try again"
                         if compression not in PYREALSENSE_COMPRESSIONS else
                         "open it in realsense-viewer and record it again"))


def open_recording(path, fps=None, max_frames=None, color_topic=None, depth_topic=None):
    """``open_source`` for every kind of input, with ``.bag`` files read as described above."""
    opener = functools.partial(open_bag, color_topic=color_topic, depth_topic=depth_topic)
    if (color_topic or depth_topic) and not str(path).lower().endswith(".bag"):
        raise SourceError(f"{path}: --color-topic/--depth-topic name topics of a ROS 1 .bag; "
                          f"leave them out for other inputs")
    return open_source(path, fps=fps, max_frames=max_frames, bag_opener=opener)


def is_realsense_recording(topic_names):
    """Whether a bag with these topics is a RealSense recording (version and a colour stream)."""
    names = set(topic_names)
    return L.FILE_VERSION_TOPIC in names and any(
        (m := L.IMAGE_TOPIC.match(t)) and m.group(3) == "Color" for t in names)


def _open_index(path):
    import rosbag
    try:
        return rosbag.Bag(str(path))
    except rosbag.ROSBagUnindexedException:
        raise SourceError(f"{path}: the bag has no index (the recording was cut short or not "
                          f"closed): run 'rosbag reindex {path}' to rebuild it from what is "
                          f"there, then try again") from None
    except (rosbag.ROSBagException, OSError, ValueError) as exc:
        raise SourceError(f"{path}: not a readable ROS 1 bag ({exc}): is it a RealSense .bag "
                          f"recording, and complete?") from None


def _streams(topics, stream):
    found = []
    for name, info in topics.items():
        m = L.IMAGE_TOPIC.match(name)
        if m and m.group(3) == stream and info.msg_type == L.IMAGE_TYPE:
            found.append((int(m.group(2)), int(m.group(4)), name))
    return [name for *_, name in sorted(found)]


def _image_topics(topics):
    return sorted(t for t, i in topics.items() if i.msg_type == L.IMAGE_TYPE)


def _not_realsense(path, topics):
    images = _image_topics(topics)
    if L.FILE_VERSION_TOPIC in topics:
        streams = sorted({m.group(3) for t in topics if (m := L.IMAGE_TOPIC.match(t))})
        return (f"{path}: a RealSense recording without a colour stream (it has "
                f"{', '.join(streams) or 'no image stream'}): record with colour enabled")
    if not images:
        return (f"{path}: a ROS 1 bag but not a RealSense recording (no /file_version topic) "
                f"and it holds no sensor_msgs/Image topic: record the camera's colour and "
                f"aligned depth images")
    return (f"{path}: a ROS 1 bag but not a RealSense recording (no /file_version topic); its "
            f"sensor_msgs/Image topics are {', '.join(images)}: name the colour and aligned "
            f"depth ones with --color-topic and --depth-topic (video driver: "
            f"video_color_topic:=, video_depth_topic:=)")


def _first(bag, topic):
    for _, msg, _ in bag.read_messages(topics=[topic]):
        return msg
    return None


def _intrinsics(info):
    return None if info is None else Intrinsics(float(info.K[0]), float(info.K[4]),
                                                float(info.K[2]), float(info.K[5]))


def to_bgr(img, encoding, path):
    import cv2
    enc = encoding.lower()
    if enc == "bgr8":
        return img.copy()
    conversions = {"rgb8": cv2.COLOR_RGB2BGR, "rgba8": cv2.COLOR_RGBA2BGR,
                   "bgra8": cv2.COLOR_BGRA2BGR, "mono8": cv2.COLOR_GRAY2BGR,
                   "8uc1": cv2.COLOR_GRAY2BGR, "yuyv": cv2.COLOR_YUV2BGR_YUYV,
                   # librealsense writes its UYVY as "yuv422" (ros_file_format.h)
                   "yuv422": cv2.COLOR_YUV2BGR_UYVY, "uyvy": cv2.COLOR_YUV2BGR_UYVY}
    if enc not in conversions:
        raise SourceError(f"{path}: colour encoding {encoding!r} is not supported: record "
                          f"rgb8, bgr8, rgba8, bgra8, mono8, yuyv or uyvy")
    return cv2.cvtColor(np.ascontiguousarray(img), conversions[enc])


class _BagSource(_Source):
    """Colour frames paired with the depth frame nearest in time (within half a period)."""

    kind = "rosbag"

    def _pairs(self):
        tol = 0.5 / self.fps
        topics = [self.color_topic] + ([self.depth_topic] if self.depth_topic else [])
        pending, last_depth = None, None
        try:
            for topic, raw, _ in self.bag.read_messages(topics=topics, raw=True):
                img = L.RawImage(raw[1])
                if topic == self.depth_topic:
                    if pending is not None and abs(img.stamp - pending.stamp) <= tol:
                        yield pending, img
                        pending = None
                    else:
                        last_depth = img
                    continue
                if pending is not None:
                    yield pending, None
                    pending = None
                if last_depth is not None and abs(img.stamp - last_depth.stamp) <= tol:
                    yield img, last_depth
                    last_depth = None
                elif self.depth_topic:
                    pending = img
                else:
                    yield img, None
        except ValueError as exc:
            raise SourceError(f"{self.path}: {exc}") from None
        except Exception as exc:  # noqa: BLE001 -- rosbag's errors on a damaged chunk vary
            raise SourceError(f"{self.path}: cannot read a frame ({type(exc).__name__}: "
                              f"{exc}): the bag is damaged; try 'rosbag check' on it") from None
        if pending is not None:
            yield pending, None

    def _frames(self):
        t0 = None
        for color, depth in self._pairs():
            t0 = color.stamp if t0 is None else t0
            yield Frame(color.stamp - t0, to_bgr(color.array(), color.encoding, self.path),
                        *self._depth(depth, color), self.intrinsics)

    def close(self):
        self.bag.close()


class RosbagRealSense(_BagSource):
    """A RealSense recording read with rosbag (librealsense's layout, no pyrealsense2)."""

    kind = "realsense"

    def __init__(self, path, bag, topics, max_frames=None):
        super().__init__(max_frames)
        self.path, self.bag = path, bag
        self.color_topic = _streams(topics, "Color")[0]
        depths = _streams(topics, "Depth")
        self.depth_topic = depths[0] if depths else None
        self.has_depth = self.depth_topic is not None
        self.frame_count = topics[self.color_topic].message_count
        cinfo = _first(bag, self.color_topic.replace("/image/data", "/info/camera_info"))
        sinfo = _first(bag, self.color_topic.replace("/image/data", "/info"))
        if cinfo is None:
            bag.close()
            raise SourceError(f"{path}: the colour stream has no info/camera_info: the "
                              f"recording is incomplete; record it again")
        self.intrinsics = _intrinsics(cinfo)
        self.width, self.height = cinfo.width, cinfo.height
        self.fps = float(getattr(sinfo, "fps", 0) or topics[self.color_topic].frequency or 30.0)
        self.depth_scale, self.notes = None, []
        if self.has_depth:
            self._depth_setup(bag, topics)

    def _depth_setup(self, bag, topics):
        prefix = self.depth_topic[:-len("/image/data")]
        dinfo = _first(bag, prefix + "/info/camera_info")
        self.depth_intrinsics = _intrinsics(dinfo) or self.intrinsics
        units = [t for t in topics if L.DEPTH_UNITS_TOPIC.match(t)
                 and t.startswith(prefix.rsplit("/", 1)[0] + "/")]
        msg = _first(bag, units[0]) if units else None
        self.depth_scale = float(msg.data) if msg is not None else None
        if self.depth_scale is None:
            self.notes.append("no Depth Units option recorded: using the frames' own units")
        self.rotation, self.translation = np.eye(3), np.zeros(3)
        ref_d = _tf(bag, topics, prefix)
        ref_c = _tf(bag, topics, self.color_topic[:-len("/image/data")])
        if ref_d is None or ref_c is None:
            self.notes.append("no extrinsics recorded: depth and colour taken as one camera")
        else:
            # Each tf is reference -> stream (librealsense's playback_device calc_extrinsic).
            (rd, td), (rc, tc) = ref_d, ref_c
            self.rotation = rc @ rd.T
            self.translation = tc - self.rotation @ td

    def _depth(self, depth, color):
        if depth is None:
            return None, None
        scale = depth.depth_units or self.depth_scale
        if not scale:
            raise SourceError(f"{self.path}: the recording says nothing of its depth units "
                              f"(no Depth Units option, none in the frames): record it again")
        d = depth.array()
        if not is_aligned(d.shape, self.depth_intrinsics, (color.height, color.width),
                          self.intrinsics, self.rotation, self.translation):
            d = align_depth_to_color(d, self.depth_intrinsics, self.intrinsics,
                                     (color.height, color.width), self.rotation,
                                     self.translation, scale)
        else:
            d = d.copy()
        return d, float(scale)

    def describe(self):
        text = super().describe() + ", read with rosbag"
        return text + "".join(f"; {n}" for n in self.notes)


def _tf(bag, topics, stream_prefix):
    for t in topics:
        if t.startswith(stream_prefix + "/tf/"):
            msg = _first(bag, t)
            q = msg.rotation
            return (L.quaternion_to_rotation(q.x, q.y, q.z, q.w),
                    np.array([msg.translation.x, msg.translation.y, msg.translation.z]))
    return None


class ImageTopicsBag(_BagSource):
    """A plain ROS 1 bag's colour and aligned depth sensor_msgs/Image topics, named by the user."""

    def __init__(self, path, bag, topics, color_topic, depth_topic, max_frames=None):
        super().__init__(max_frames)
        self.path, self.bag = path, bag
        images = _image_topics(topics)
        for option, topic in (("--color-topic", color_topic), ("--depth-topic", depth_topic)):
            if topic and topic not in images:
                bag.close()
                raise SourceError(f"{path}: {option} {topic} is not a sensor_msgs/Image topic "
                                  f"of this bag; it has {', '.join(images) or 'none'}")
        if not color_topic:
            bag.close()
            raise SourceError(f"{path}: --depth-topic needs --color-topic too (one of "
                              f"{', '.join(images) or 'none'})")
        self.color_topic, self.depth_topic = color_topic, depth_topic
        self.has_depth = depth_topic is not None
        info = topics[color_topic]
        self.frame_count = info.message_count
        self.fps = float(info.frequency or 30.0)
        base = color_topic.rsplit("/", 1)[0]
        cinfo = _first(bag, base + "/camera_info") if base + "/camera_info" in topics else None
        self.intrinsics = _intrinsics(cinfo)
        self.kind = "bag topics"

    def _depth(self, depth, color):
        if depth is None:
            return None, None
        if (depth.height, depth.width) != (color.height, color.width):
            raise SourceError(
                f"{self.path}: depth {self.depth_topic} is {depth.width}x{depth.height} but "
                f"colour is {color.width}x{color.height}: it is not aligned to colour. Name an "
                f"aligned depth topic (realsense2_camera with align_depth:=true records "
                f"/camera/aligned_depth_to_color/image_raw)")
        enc = depth.encoding
        if enc in L.DEPTH_ENCODINGS:
            return depth.array().copy(), 0.001
        if enc == "32FC1":
            rows = depth.pixels[:depth.step * depth.height].reshape(depth.height, depth.step)
            return rows.view("<f4")[:, :depth.width].copy(), 1.0
        raise SourceError(f"{self.path}: depth encoding {enc!r} of {self.depth_topic} is not "
                          f"supported: 16UC1 (millimetres) or 32FC1 (metres)")

    def describe(self):
        return (f"ROS bag {self.path} ({self.color_topic}"
                + (f" + {self.depth_topic}" if self.depth_topic else "")
                + f") at {self.fps:.3g} fps, {'with' if self.has_depth else 'without'} depth"
                + ("" if self.intrinsics else ", no CameraInfo next to the colour topic"))
