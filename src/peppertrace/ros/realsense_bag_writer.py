"""Write a ROS 1 RealSense recording (.bag) the way librealsense 2.45-2.55 does, with rosbag.

librealsense 2.56+ (pyrealsense2 2.59 here) records only ``.db3``, and no RGB-D recording of a
person exists in any package, so tests and the benchmark make the old kind themselves from
real colour frames and a depth they choose. The layout (topics, types, md5sums, the Image
"version" header and appended depth units, static info at TIME_MIN, extrinsics from the depth
reference to each stream) is peppertrace.ros.realsense_bag_layout's. Device and sensor names
are a D400's ("Stereo Module", "RGB Camera"); the device says it is a PepperTrace test
recording, not a camera.
"""
import rosbag
from genpy import Time
from geometry_msgs.msg import Transform
from sensor_msgs.msg import CameraInfo, Image
from std_msgs.msg import Float32, String, UInt32

from . import realsense_bag_layout as L

DEPTH_SENSOR, COLOR_SENSOR = 0, 1


def write_realsense_bag(path, frames, depths, fps=30, color_intrinsics=None,
                        depth_intrinsics=None, depth_scale=0.001, depth_to_color=None,
                        start_stamp=1.7e9, depth_units_name="Depth_Units", color_encoding="rgb8",
                        compression="none", frame_depth_units=True):
    """Record BGR uint8 ``frames`` and uint16 ``depths`` (units of ``depth_scale`` m).

    Intrinsics are (fx, fy, cx, cy) for each stream's own size (default fx = fy = 0.7 x width,
    centred); depth may have another size than colour. ``depth_to_color``: (R 3x3, t metres),
    the depth camera's points in the colour camera's frame, default identity.
    ``start_stamp``: the first frame's camera timestamp (s). ``depth_units_name``: "Depth Units"
    writes the option topic as librealsense before 2.25 did; ``frame_depth_units=False`` writes
    plain sensor_msgs/Image frames as before 2.45 (no "version" header, no appended units);
    ``compression``: rosbag's "none", "lz4" or "bz2" (what ``rosbag compress`` makes).
    Returns the frames written.
    """
    StreamInfo, KeyValue = L.message_classes()
    ch, cw = frames[0].shape[:2]
    dh, dw = depths[0].shape[:2] if len(depths) else (ch, cw)
    cintr = color_intrinsics or (0.7 * cw, 0.7 * cw, cw / 2, ch / 2)
    dintr = depth_intrinsics or (0.7 * dw, 0.7 * dw, dw / 2, dh / 2)
    static = Time(*L.STATIC_TIME)
    bag = rosbag.Bag(str(path), "w", compression=compression)
    try:
        bag.write(L.FILE_VERSION_TOPIC, UInt32(4), static)
        for key, value in (("Name", "PepperTrace test recording (D400 layout)"),
                           ("Serial Number", "0"), ("Product Line", "D400")):
            bag.write(f"{L.DEVICE}/info", KeyValue(key=key, value=value), static)
        streams = [(COLOR_SENSOR, "Color", "RGB Camera", (cw, ch), cintr, color_encoding)]
        if len(depths):
            streams.insert(0, (DEPTH_SENSOR, "Depth", "Stereo Module", (dw, dh), dintr, "mono16"))
        for sensor, stream, name, (w, h), (fx, fy, cx, cy), enc in streams:
            bag.write(f"{L.DEVICE}/sensor_{sensor}/info", KeyValue(key="Name", value=name), static)
            bag.write(L.stream_info_topic(sensor, stream),
                      StreamInfo(fps=int(fps), encoding=enc, is_recommended=True), static)
            info = CameraInfo(width=w, height=h, distortion_model="Brown Conrady")
            info.K = [fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0]
            info.D = [0.0] * 5
            bag.write(L.camera_info_topic(sensor, stream), info, static)
        if len(depths):
            bag.write(L.option_topic(DEPTH_SENSOR, depth_units_name), Float32(depth_scale), static)
            bag.write(L.option_topic(DEPTH_SENSOR, depth_units_name, "description"),
                      String("Number of meters represented by a single depth unit"), static)
            bag.write(L.tf_topic(DEPTH_SENSOR, "Depth"), _transform(None), static)
            bag.write(L.tf_topic(COLOR_SENSOR, "Color"), _transform(depth_to_color), static)
        else:
            bag.write(L.tf_topic(COLOR_SENSOR, "Color"), _transform(None), static)
        n = 0
        for i, img in enumerate(frames):
            t = Time.from_sec((i + 1) / fps)      # bag time: since the start of the recording
            stamp = start_stamp + i / fps
            if len(depths):
                _write_image(bag, DEPTH_SENSOR, "Depth", depths[i], "mono16", i, stamp, t,
                             depth_scale if frame_depth_units else None, KeyValue)
            rgb = img[..., ::-1] if color_encoding == "rgb8" else img
            _write_image(bag, COLOR_SENSOR, "Color", rgb, color_encoding, i, stamp, t,
                         0.0 if frame_depth_units else None, KeyValue)
            n += 1
    finally:
        bag.close()
    return n


def _transform(rt):
    import numpy as np
    r, t = rt if rt is not None else (np.eye(3), (0.0, 0.0, 0.0))
    msg = Transform()
    msg.translation.x, msg.translation.y, msg.translation.z = (float(v) for v in t)
    (msg.rotation.x, msg.rotation.y, msg.rotation.z,
     msg.rotation.w) = L.rotation_to_quaternion(r)
    return msg


def _write_image(bag, sensor, stream, pixels, encoding, seq, stamp, t, depth_units, KeyValue):
    import numpy as np
    data = np.ascontiguousarray(pixels)
    msg = Image(height=data.shape[0], width=data.shape[1], encoding=encoding, is_bigendian=0,
                step=data.shape[1] * data.itemsize * (data.shape[2] if data.ndim == 3 else 1))
    msg.header.seq = seq
    msg.header.stamp = Time.from_sec(stamp)
    msg.data = data.astype("<u2" if data.dtype == np.uint16 else np.uint8).tobytes()
    if depth_units is None:
        bag.write(L.image_topic(sensor, stream), msg, t)
    else:
        bag.write(L.image_topic(sensor, stream),
                  (L.IMAGE_TYPE, L.image_bytes(msg, depth_units), Image._md5sum, Image), t,
                  raw=True)
    for key, value in (("system_time", f"{stamp * 1000:.6f}"), ("timestamp_domain", "System Time"),
                       ("Frame Counter", str(seq)), ("Frame Timestamp", str(int(stamp * 1e6)))):
        bag.write(L.metadata_topic(sensor, stream), KeyValue(key=key, value=value), t)
