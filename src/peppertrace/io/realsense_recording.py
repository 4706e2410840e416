"""Write a RealSense recording from frames you have (tests, demos), with pyrealsense2 only.

No RGB-D recording of a person exists in any package, so tests make one: real colour frames
plus a depth image made for them, recorded through librealsense's own recorder from a
``software_device``. librealsense 2.56+ (pyrealsense2 2.59 here) records only the ROS 2
``.db3`` format; its playback reads that and the older ROS 1 ``.bag``, which
peppertrace.ros.realsense_bag_writer writes (with rosbag) in librealsense's layout.
"""
import time

import numpy as np


def write_realsense_recording(path, frames, depths, fps=30, intrinsics=None, depth_scale=0.001):
    """Record BGR uint8 ``frames`` with uint16 ``depths`` (units of ``depth_scale`` m).

    ``intrinsics``: (fx, fy, cx, cy), default fx = fy = 0.7 x width, centred. ``path`` must
    end in ``.db3``. Returns the number of frames written.
    """
    import pyrealsense2 as rs
    h, w = frames[0].shape[:2]
    fx, fy, cx, cy = intrinsics or (0.7 * w, 0.7 * w, w / 2, h / 2)
    intr = rs.intrinsics()
    intr.width, intr.height, intr.fx, intr.fy, intr.ppx, intr.ppy = w, h, fx, fy, cx, cy
    intr.model = rs.distortion.none
    intr.coeffs = [0.0] * 5
    dev = rs.software_device()
    sensors, profiles = [], []
    for uid, (name, kind, fmt, bpp) in enumerate((("Color", rs.stream.color, rs.format.bgr8, 3),
                                                  ("Depth", rs.stream.depth, rs.format.z16, 2))):
        sensor = dev.add_sensor(name)
        vs = rs.video_stream()
        vs.type, vs.index, vs.uid = kind, 0, uid
        vs.width, vs.height, vs.fps, vs.bpp, vs.fmt, vs.intrinsics = w, h, int(fps), bpp, fmt, intr
        profiles.append(sensor.add_video_stream(vs))
        sensors.append(sensor)
    sensors[1].add_read_only_option(rs.option.depth_units, depth_scale)
    # Depth and colour share one optical centre here: identity extrinsics (the default
    # rs.extrinsics() is all zeros, which rs.align maps every pixel to nowhere with).
    ext = rs.extrinsics()
    ext.rotation = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    ext.translation = [0.0, 0.0, 0.0]
    profiles[1].register_extrinsics_to(profiles[0], ext)
    recorder = rs.recorder(str(path), dev)
    queues = [rs.frame_queue(), rs.frame_queue()]
    for s, p, q in zip(sensors, profiles, queues):
        s.open(p)
        s.start(q)
    n = 0
    for i, (img, dep) in enumerate(zip(frames, depths)):
        for s, p, data, bpp in ((sensors[0], profiles[0], np.ascontiguousarray(img), 3),
                                (sensors[1], profiles[1], np.ascontiguousarray(dep, np.uint16), 2)):
            f = rs.software_video_frame()
            f.pixels, f.bpp, f.stride = data, bpp, w * bpp
            f.timestamp = i * 1000.0 / fps
            f.domain = rs.timestamp_domain.system_time
            f.frame_number = i
            f.profile = p.as_video_stream_profile()
            if bpp == 2:
                f.depth_units = depth_scale
            s.on_video_frame(f)
        n += 1
        time.sleep(0.005)  # the recorder writes from its own thread
    for s in sensors:
        s.stop()
        s.close()
    del recorder
    return n
