"""A connected RealSense camera through pyrealsense2 (no ROS): find it, stream it, record it."""


class NoCameraError(Exception):
    """No RealSense camera can be used; the message says what to check."""


def connected_devices():
    """Names and serial numbers of the RealSense devices pyrealsense2 sees."""
    import pyrealsense2 as rs
    out = []
    for dev in rs.context().query_devices():
        out.append((dev.get_info(rs.camera_info.name), dev.get_info(rs.camera_info.serial_number)))
    return out


def require_camera():
    devices = connected_devices()
    if not devices:
        raise NoCameraError("no RealSense camera connected: plug one into a USB 3 port (check "
                            "with 'rs-enumerate-devices' or realsense-viewer) and try again")
    return devices


def start_pipeline(width, height, fps, depth=True, record_to=None):
    """Start colour (bgr8) and depth (z16) at width x height; returns (pipeline, profile)."""
    import pyrealsense2 as rs
    require_camera()
    cfg = rs.config()
    cfg.enable_stream(rs.stream.color, width, height, rs.format.bgr8, fps)
    if depth:
        cfg.enable_stream(rs.stream.depth, width, height, rs.format.z16, fps)
    if record_to:
        cfg.enable_record_to_file(str(record_to))
    pipe = rs.pipeline()
    try:
        profile = pipe.start(cfg)
    except RuntimeError as exc:
        raise NoCameraError(f"the camera refused {width}x{height} at {fps} fps ({exc}): use a "
                            f"mode from the camera's table, e.g. 1280x720 at 15 or 30 fps") from exc
    return pipe, profile


def color_intrinsics(profile):
    from peppertrace.core.depth import Intrinsics
    import pyrealsense2 as rs
    i = profile.get_stream(rs.stream.color).as_video_stream_profile().get_intrinsics()
    return Intrinsics(i.fx, i.fy, i.ppx, i.ppy), (i.width, i.height)


class RealSenseStream:
    """Live colour and depth (aligned to colour when `align`) from the connected camera.

    `next_frame()` is (bgr, depth in uint16 mm, colour Intrinsics), or None when the camera
    gave nothing within a second. Use it as a context manager: leaving stops the pipeline.
    """

    def __init__(self, width, height, fps, align=True):
        import pyrealsense2 as rs
        self._rs = rs
        self.pipe, profile = start_pipeline(width, height, fps, depth=True)
        self.intrinsics, self.size = color_intrinsics(profile)
        self.scale = float(profile.get_device().first_depth_sensor().get_depth_scale())
        self.aligner = rs.align(rs.stream.color) if align else None

    def next_frame(self):
        import numpy as np

        from peppertrace.core.depth import depth_in_millimetres
        ok, frames = self.pipe.try_wait_for_frames(1000)
        if not ok:
            return None
        if self.aligner is not None:
            frames = self.aligner.process(frames)
        c, d = frames.get_color_frame(), frames.get_depth_frame()
        if not c or not d:
            return None
        return (np.asanyarray(c.get_data()),
                depth_in_millimetres(np.asanyarray(d.get_data()), self.scale), self.intrinsics)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.pipe.stop()
