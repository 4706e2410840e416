"""Frame sources without ROS: RealSense recordings, plain videos, image folders.

The video driver node and the offline command both read through ``open_source``, so a
recording plays the same way live and offline. A frame is colour (BGR uint8), optionally
depth aligned to the colour image (raw units + metres per unit), the colour intrinsics when
the file knows them, and ``t``: seconds since the first frame.

- RealSense recordings (``.bag``; librealsense 2.56+ also writes ``.db3``) play through
  pyrealsense2 without a camera, not in real time (every frame is read, the caller paces),
  with depth aligned to colour by ``rs.align``. ROS 1 ``.bag`` files go to ``bag_opener``
  when one is given: peppertrace.ros.realsense_bag.open_recording passes the one that reads
  them with rosbag (every frame exactly, and bz2 bags, which crash pyrealsense2); the offline
  command and the video driver open inputs that way.
- ``.mp4/.avi/.mov/.mkv`` and folders of ``.png/.jpg`` have no depth: callers use MediaPipe's
  world landmarks ("world" mode).
"""
import os
from collections import namedtuple
from pathlib import Path

import cv2
import numpy as np

from peppertrace.core.depth import Intrinsics

Frame = namedtuple("Frame", "t bgr depth depth_scale intrinsics")
VIDEO_EXTENSIONS = (".mp4", ".avi", ".mov", ".mkv", ".m4v", ".webm")
IMAGE_EXTENSIONS = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff")
REALSENSE_EXTENSIONS = (".bag", ".db3")


class SourceError(Exception):
    """A source that cannot be played; the message says why and what to do."""


def open_source(path, fps=None, max_frames=None, bag_opener=None):
    """Open a recording, video, image folder or single image; raises SourceError.

    ``bag_opener(path, max_frames)``: what opens a ROS 1 ``.bag`` (default: pyrealsense2).
    """
    p = Path(path)
    if not p.exists():
        raise SourceError(f"{path}: no such file or folder: check the path (a RealSense .bag, "
                          f"a video file or a folder of images)")
    if p.is_dir():
        return ImageFolderSource(p, fps or 15.0, max_frames)
    ext = p.suffix.lower()
    if not os.access(p, os.R_OK):
        raise SourceError(f"{path}: not readable: check its permissions")
    if ext == ".bag" and bag_opener is not None:
        return bag_opener(p, max_frames)
    if ext in REALSENSE_EXTENSIONS:
        return RealSenseSource(p, max_frames)
    if ext in VIDEO_EXTENSIONS:
        return VideoSource(p, fps, max_frames)
    if ext in IMAGE_EXTENSIONS:
        return ImageFolderSource(p, fps or 15.0, max_frames)
    raise SourceError(f"{path}: unknown kind of file {ext!r}: use a RealSense .bag, a video "
                      f"({', '.join(VIDEO_EXTENSIONS)}) or a folder of images")


class _Source:
    kind = "?"
    has_depth = False
    fps = 15.0
    intrinsics = None

    def __init__(self, max_frames):
        self.max_frames = max_frames
        self.frame_count = None  # known in advance for videos and folders

    def __iter__(self):
        n = 0
        for frame in self._frames():
            yield frame
            n += 1
            if self.max_frames is not None and n >= self.max_frames:
                break

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def describe(self):
        return (f"{self.kind} {self.path} at {self.fps:.3g} fps, "
                f"{'with' if self.has_depth else 'without'} depth")


class VideoSource(_Source):
    kind = "video"

    def __init__(self, path, fps=None, max_frames=None):
        super().__init__(max_frames)
        self.path = path
        self.cap = cv2.VideoCapture(str(path))
        ok, first = self.cap.read() if self.cap.isOpened() else (False, None)
        if not ok:
            self.cap.release()
            raise SourceError(f"{path}: cannot decode this video (damaged, or a codec OpenCV "
                              f"lacks): convert it, e.g. 'ffmpeg -i {path.name} out.mp4'")
        self._first = first
        recorded = self.cap.get(cv2.CAP_PROP_FPS)
        self.fps = float(fps or (recorded if recorded and recorded > 0 else 30.0))
        count = int(self.cap.get(cv2.CAP_PROP_FRAME_COUNT))
        self.frame_count = count if count > 0 else None
        self.width, self.height = first.shape[1], first.shape[0]

    def _frames(self):
        i = 0
        frame = self._first
        while frame is not None:
            yield Frame(i / self.fps, frame, None, None, None)
            i += 1
            ok, frame = self.cap.read()
            if not ok:
                frame = None

    def close(self):
        self.cap.release()


class ImageFolderSource(_Source):
    kind = "images"

    def __init__(self, path, fps=15.0, max_frames=None):
        super().__init__(max_frames)
        self.path = path
        if path.is_dir():
            self.files = sorted(f for f in path.iterdir() if f.suffix.lower() in IMAGE_EXTENSIONS)
        else:
            self.files = [path]
        if not self.files:
            raise SourceError(f"{path}: folder holds no images ({', '.join(IMAGE_EXTENSIONS)}): "
                              f"put the frames there, named so that they sort in order")
        self.fps = float(fps)
        self.frame_count = len(self.files)
        self.skipped = []
        first = cv2.imread(str(self.files[0]))
        if first is None and len(self.files) == 1:
            raise SourceError(f"{self.files[0]}: cannot read this image: is it damaged?")

    def _frames(self):
        i = 0
        for f in self.files:
            img = cv2.imread(str(f))
            if img is None:
                self.skipped.append(f)
                continue
            yield Frame(i / self.fps, img, None, None, None)
            i += 1


class RealSenseSource(_Source):
    kind = "realsense"

    def __init__(self, path, max_frames=None):
        super().__init__(max_frames)
        import pyrealsense2 as rs
        self.rs = rs
        self.path = path
        cfg = rs.config()
        try:
            cfg.enable_device_from_file(str(path), repeat_playback=False)
            self.pipe = rs.pipeline()
            # Every frame, as fast as we read (the caller paces to the recorded times), from
            # the first: a playback started in real time drops the frames it is late for,
            # and on a loaded machine the moment between start() and set_real_time(False)
            # cost the first frames. The resolved device is the one start() plays.
            cfg.resolve(self.pipe).get_device().as_playback().set_real_time(False)
            self.profile = self.pipe.start(cfg)
        except RuntimeError as exc:
            raise SourceError(f"{path}: not a readable RealSense recording ({exc}): record one "
                              f"with 'peppertrace camera record OUT.db3' or realsense-viewer"
                              ) from exc
        self.playback = self.profile.get_device().as_playback()
        streams = {s.stream_type(): s for s in self.profile.get_streams()}
        if rs.stream.color not in streams:
            self.pipe.stop()
            raise SourceError(f"{path}: the recording has no colour stream (it has "
                              f"{', '.join(s.stream_name() for s in streams.values())}): record "
                              f"with colour enabled")
        color = streams[rs.stream.color].as_video_stream_profile()
        self.fps = float(color.fps())
        ci = color.get_intrinsics()
        self.intrinsics = Intrinsics(ci.fx, ci.fy, ci.ppx, ci.ppy)
        self.width, self.height = ci.width, ci.height
        self.has_depth = rs.stream.depth in streams
        self.depth_scale = None
        self.align = None
        if self.has_depth:
            try:
                self.depth_scale = float(
                    self.profile.get_device().first_depth_sensor().get_depth_scale())
            except RuntimeError:
                self.depth_scale = None   # no depth sensor recorded: the frames' own units
            self.align = rs.align(rs.stream.color)

    def describe(self):
        text = super().describe() + f", read by pyrealsense2 {self.rs.__version__}"
        if not self.has_depth:
            text += " (no depth stream in this recording: using MediaPipe world landmarks)"
        return text

    def _frames(self):
        rs = self.rs
        t0 = None
        misses = stopped_misses = 0
        while True:
            ok, frames = self.pipe.try_wait_for_frames(200)
            if not ok:
                # The end of the file, or a slow disk: only the playback status tells. The
                # playback stops when it has read the last frame, which can still sit in the
                # pipeline's syncer on a loaded machine: drain it before calling it the end.
                misses += 1
                if self.playback.current_status() == rs.playback_status.stopped:
                    stopped_misses += 1
                if stopped_misses >= 3 or misses >= 25:
                    return
                continue
            misses = stopped_misses = 0
            if self.align is not None:
                frames = self.align.process(frames)
            c = frames.get_color_frame()
            if not c:
                continue
            img = np.asanyarray(c.get_data())
            fmt = c.get_profile().format()
            if fmt == rs.format.rgb8:
                img = cv2.cvtColor(img, cv2.COLOR_RGB2BGR)
            elif fmt == rs.format.bgr8:
                img = img.copy()
            elif fmt == rs.format.yuyv:
                img = cv2.cvtColor(img, cv2.COLOR_YUV2BGR_YUYV)
            else:
                raise SourceError(f"{self.path}: colour format {fmt} not supported: record rgb8, "
                                  f"bgr8 or yuyv")
            depth = scale = None
            if self.has_depth:
                d = frames.get_depth_frame()
                depth = np.asanyarray(d.get_data()).copy() if d else None
                # Each frame's own units where it has them (librealsense 2.45+ records
                # them in every frame; without a Depth Units option the sensor's is a guess).
                units = d.get_units() if d else 0.0
                scale = float(units) if units else self.depth_scale
            ts = c.get_timestamp() / 1000.0
            t0 = ts if t0 is None else t0
            yield Frame(ts - t0, img, depth, scale if depth is not None else None,
                        self.intrinsics)

    def close(self):
        try:
            self.pipe.stop()
        except RuntimeError:
            pass
