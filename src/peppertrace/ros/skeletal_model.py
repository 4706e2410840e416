"""The skeletal_model node: camera frames in, Pepper arm commands out.

Threads: rospy's callbacks only store the newest frame (and count what they replace); one
worker thread runs the pipeline (peppertrace.io.skeletal) on the newest frame; the main loop
draws and publishes the image feed at its own rate (the latest frame is shared under a lock)
and watches for the camera going silent. Nothing is published when a needed landmark is
missing, so Pepper's controllers hold the last command.

Idle (subscribed, no inference, no output) until enabled through the std_srvs/SetBool
service (the statechart's Demonstrating state calls it), or from start with
``start_enabled``. Private ROS parameters named like config keys override the file.
"""
import json
import threading
import time
from collections import deque
from pathlib import Path

import cv2
import numpy as np
import rospy
from sensor_msgs.msg import CameraInfo, Image, JointState
from std_msgs.msg import String
from std_srvs.srv import SetBool, SetBoolResponse
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from ..core import commands, skeletal_config
from ..core.config import ConfigError, check_config
from ..core.depth import (depth_scale_for_encoding, intrinsics_from_matrix, scale_intrinsics)
from ..core.pepper import ARM_JOINTS, LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS
from ..core.safety import step_duration
from .images import bgr_message, image_view

COMPONENT = "Skeletal Model"
# Colour encodings taken: channels, and how to reach an order MediaPipe or OpenCV reads
# without a copy where there is one (rgb8 is what a RealSense publishes, MediaPipe's own).
COLOR_ENCODINGS = {"bgr8": (3, None, "bgr"), "rgb8": (3, None, "rgb"),
                   "bgra8": (4, cv2.COLOR_BGRA2BGR, "bgr"), "rgba8": (4, cv2.COLOR_RGBA2RGB, "rgb"),
                   "mono8": (1, cv2.COLOR_GRAY2RGB, "rgb")}
DEPTH_DTYPES = {"16UC1": np.uint16, "mono16": np.uint16, "32FC1": np.float32}
TIMING_STAGES = ("transport", "wait", "convert", "inference", "rest", "publish", "frame")
DEFAULT_CONFIG = Path(__file__).resolve().parents[3] / "config" / "skeletal_model.yaml"


def load_node_config(path, overrides):
    """The file's config with private-parameter overrides, checked as one."""
    cfg = skeletal_config.load(path)
    if overrides:
        cfg = check_config({**cfg, **overrides}, skeletal_config.SCHEMA,
                           source=f"{path} with ROS parameters {sorted(overrides)}")
        cfg = skeletal_config.from_dict(cfg, source=str(path))
    return cfg


def parse_filter_command(text):
    """'FILTER,<name>' -> name; None for any other command (not ours).

    One grammar for every node (core.commands): a command that does not parse is the
    recorder's to report, so it is not reported twice.
    """
    try:
        cmd = commands.parse(text)
    except commands.CommandError:
        return None
    return cmd.args["name"] if cmd.name == "FILTER" else None


class SkeletalModelNode:
    def __init__(self, cfg, pipeline=None):
        from peppertrace.io.skeletal import SkeletalPipeline  # MediaPipe: slow import, after config checks
        self.cfg = cfg
        self.pipeline = pipeline or SkeletalPipeline(cfg, adaptive_threads=True)
        self.valid_filters = self.pipeline.filter_names()
        self._cond = threading.Condition()
        self._slot = None
        self._stop = False
        self._enabled = bool(cfg["start_enabled"])
        self._pending_reset = True
        self._pending_filter = None
        self._feed_lock = threading.Lock()
        self._feed = None
        self._feed_seq = 0
        self._feed_sent = 0
        self._stamps = deque(maxlen=30)
        self._last_color_wall = None
        self._first_color_wall = None
        self._last_depth_wall = None
        self._colors_since_depth = 0
        self._camera_ok = None
        self._camera_lock = threading.Lock()
        self._person = None
        self._mode = None
        self._reported = set()
        self._bad_kinds = {}           # kind of bad frame -> how many (status: bad_frame_kinds)
        self._info_intrinsics = None
        self._info_size = None
        self.stats = {"received": 0, "processed": 0, "dropped": 0, "published": 0,
                      "untracked": 0, "bad_frames": 0, "stale": 0, "work_s": 0.0,
                      "inference_s": 0.0}
        self._latency = deque(maxlen=300)
        self._timing = deque(maxlen=300)
        self._done_at = deque(maxlen=30)     # monotonic end times of the latest inferences
        self._last_command = None           # the latest command published
        self._started = time.monotonic()

        c = cfg
        self.pub_left = rospy.Publisher(c["left_arm_command_topic"], JointTrajectory, queue_size=1)
        self.pub_right = rospy.Publisher(c["right_arm_command_topic"], JointTrajectory, queue_size=1)
        self.pub_angles = rospy.Publisher(c["joint_angles_topic"], JointState, queue_size=10)
        self.pub_feed = rospy.Publisher(c["skeletal_model_feed_topic"], Image, queue_size=1)
        self.pub_events = rospy.Publisher(c["events_topic"], String, queue_size=10)
        self.pub_logs = rospy.Publisher(c["system_logs_topic"], String, queue_size=20)
        self.pub_status = rospy.Publisher(c["status_topic"], String, queue_size=1, latch=True)

        import message_filters
        # buff_size above one frame: rospy reads a message in fewer, larger recv calls.
        # tcp_nodelay: without it Nagle's algorithm can hold a frame's last segment until
        # the previous one is acknowledged (a delayed ACK: tens of ms of latency).
        image_opts = {"queue_size": 2, "buff_size": 2 ** 24, "tcp_nodelay": True}
        self.sub_color = message_filters.Subscriber(c["color_image_topic"], Image, **image_opts)
        self.sub_depth = message_filters.Subscriber(c["depth_image_topic"], Image, **image_opts)
        self.sync = message_filters.ApproximateTimeSynchronizer(
            [self.sub_color, self.sub_depth], queue_size=5, slop=c["sync_slop"])
        self.sync.registerCallback(self._on_pair)
        self.sub_color.registerCallback(self._on_color)
        self.sub_depth.registerCallback(self._on_depth)
        self.sub_info = rospy.Subscriber(c["camera_info_topic"], CameraInfo, self._on_info,
                                         queue_size=1, tcp_nodelay=True)
        self.sub_cmd = rospy.Subscriber(c["gui_commands_topic"], String, self._on_command,
                                        queue_size=10)
        self.srv = rospy.Service(c["enable_service"], SetBool, self._on_enable)
        self.worker = threading.Thread(target=self._work, name="skeletal_inference", daemon=True)
        self.worker.start()
        busy = " (one while the cores are busy)"
        self.log("INFO", f"ready: model {self.pipeline.estimator.model} on "
                         f"{self.pipeline.estimator.threads} inference thread(s)"
                         f"{busy if self.pipeline.estimator.chooser else ''}, filter "
                         f"{self.pipeline.filter_name}, "
                         f"{'enabled' if self._enabled else 'idle until enabled'}")

    # --- reporting -------------------------------------------------------------------------
    def log(self, level, text):
        {"INFO": rospy.loginfo, "WARN": rospy.logwarn, "ERROR": rospy.logerr}[level](text)
        self.pub_logs.publish(String(data=f"[{level}] [{COMPONENT}] {text}"))

    def event(self, name, text, level="INFO"):
        self.pub_events.publish(String(data=name))
        self.log(level, text)

    def report_once(self, kind, text):
        self.stats["bad_frames"] += 1
        self._bad_kinds[kind] = self._bad_kinds.get(kind, 0) + 1
        if kind not in self._reported:
            self._reported.add(kind)
            self.log("WARN", f"{text} (such frames are skipped; this is reported once)")

    # --- callbacks: store, count, never compute ---------------------------------------------
    def _on_color(self, msg):
        now = time.monotonic()
        self.stats["received"] += 1
        wait = self.cfg["depth_wait_s"]
        if self._first_color_wall is None or now - self._last_color_wall > wait:
            # A new stream (or the same camera after a gap): its depth gets depth_wait_s to
            # arrive, as at the start; the gap itself is no sign of a plain video.
            self._first_color_wall = now
            self._colors_since_depth = 0
        self._last_color_wall = now
        stamp = msg.header.stamp.to_sec()
        if stamp > 0:
            self._stamps.append(stamp)
        self._colors_since_depth += 1
        depth_fresh = self._last_depth_wall is not None and now - self._last_depth_wall < wait
        # A source that never sent depth is a plain video after a few frames; one whose depth
        # stopped gets depth_wait_s to come back before the mode changes.
        since = max(self._last_depth_wall or 0.0, self._first_color_wall)
        no_depth_yet = (self._last_depth_wall is None
                        or self._last_depth_wall < self._first_color_wall)
        waited = now - since >= wait or (no_depth_yet and self._colors_since_depth > 5)
        if not depth_fresh and waited:
            self._offer(("world", msg, None, now))

    def _on_depth(self, msg):
        self._last_depth_wall = time.monotonic()
        self._colors_since_depth = 0

    def _on_pair(self, color, depth):
        self._offer(("depth", color, depth, time.monotonic()))

    def _offer(self, item):
        with self._cond:
            if not self._enabled:
                return
            if self._slot is not None:
                self.stats["dropped"] += 1
            self._slot = item   # (mode, color, depth, monotonic receive time)
            self._cond.notify()

    def _on_info(self, msg):
        try:
            intr = intrinsics_from_matrix(list(msg.K))
        except ValueError as exc:
            self.report_once("camera_info", f"CameraInfo on {self.cfg['camera_info_topic']} "
                                            f"unusable ({exc}); using camera_intrinsics")
            return
        if self._info_intrinsics is None:
            self.log("INFO", f"intrinsics from CameraInfo ({msg.width}x{msg.height}, "
                             f"fx {intr.fx:.1f}, fy {intr.fy:.1f})")
        self._info_intrinsics = intr
        self._info_size = (msg.width, msg.height)

    def _on_command(self, msg):
        name = parse_filter_command(msg.data)
        if name is None:
            return
        if name not in self.valid_filters:
            self.log("ERROR", f"unknown filter {name!r} refused: valid filters are "
                              f"{', '.join(self.valid_filters)}")
            return
        with self._cond:
            self._pending_filter = name

    def _on_enable(self, req):
        with self._cond:
            changed = self._enabled != bool(req.data)
            self._enabled = bool(req.data)
            self._slot = None
            if self._enabled and changed:
                self._pending_reset = True
        if changed:
            self.log("INFO", "enabled: imitating" if req.data else "disabled: idle")
        return SetBoolResponse(success=True, message="enabled" if req.data else "disabled")

    # --- worker ------------------------------------------------------------------------------
    def processing_rate(self):
        """Frames through the pipeline per second, over the latest ones (None while idle)."""
        done = list(self._done_at)
        if len(done) < 3 or not self._enabled or time.monotonic() - done[-1] > 1.0:
            return None
        return float((len(done) - 1) / (done[-1] - done[0])) if done[-1] > done[0] else None

    def frame_rate(self):
        if len(self._stamps) < 3:
            return None
        d = np.diff(np.array(self._stamps))
        d = d[d > 0]
        return float(1.0 / np.median(d)) if len(d) else None

    def _work(self):
        while True:
            with self._cond:
                while self._slot is None and not self._stop:
                    self._cond.wait(0.5)
                if self._stop:
                    return
                item, self._slot = self._slot, None
                reset, self._pending_reset = self._pending_reset, False
                new_filter, self._pending_filter = self._pending_filter, None
            if reset:
                self.pipeline.reset(self.frame_rate() or 15.0)
                self._person = None
            if new_filter:
                try:
                    self.pipeline.set_filter(new_filter)
                    self.log("INFO", f"filter set to {new_filter}")
                except ValueError as exc:
                    self.log("ERROR", f"{exc}")
            try:
                self._process(*item)
            except Exception as exc:  # one bad frame must never stop the node
                self.report_once(f"error:{type(exc).__name__}", f"frame failed: {exc!r}")

    def _intrinsics(self, width, height):
        if self._info_intrinsics is not None:
            if self._info_size and self._info_size != (width, height) and all(self._info_size):
                return scale_intrinsics(self._info_intrinsics, self._info_size, (width, height))
            return self._info_intrinsics
        base = intrinsics_from_matrix(self.cfg["camera_intrinsics"])
        size = (self.cfg["image_width"], self.cfg["image_height"])
        if size != (width, height):
            if "scaled_intrinsics" not in self._reported:
                self._reported.add("scaled_intrinsics")
                self.log("WARN", f"frames are {width}x{height} but camera_intrinsics are for "
                                 f"{size[0]}x{size[1]}: scaling them; publish CameraInfo or set "
                                 f"image_width/image_height")
            return scale_intrinsics(base, size, (width, height))
        return base

    def _to_color(self, msg):
        """(H, W, 3) uint8 pixels and their order ("bgr" or "rgb"), or (None, None)."""
        if msg.encoding not in COLOR_ENCODINGS:
            self.report_once("color_encoding", f"colour image encoding {msg.encoding!r} is not "
                                               f"supported: publish bgr8 or rgb8")
            return None, None
        channels, code, order = COLOR_ENCODINGS[msg.encoding]
        img = image_view(msg, np.uint8, channels)
        return (img if code is None else cv2.cvtColor(img, code)), order

    def _to_depth(self, msg, shape):
        scale = depth_scale_for_encoding(msg.encoding)
        if scale is None or msg.encoding not in DEPTH_DTYPES:
            self.report_once("depth_encoding", f"depth image encoding {msg.encoding!r} is not "
                                               f"supported: publish 16UC1 (mm) or 32FC1 (m)")
            return None, None
        depth = image_view(msg, DEPTH_DTYPES[msg.encoding], 1)
        if depth.shape[:2] != shape[:2]:
            self.report_once("depth_size", f"depth {depth.shape[1]}x{depth.shape[0]} and colour "
                                           f"{shape[1]}x{shape[0]} differ: align depth to colour "
                                           f"(align_depth:=true)")
            return None, None
        return depth, scale

    def _set_mode(self, mode):
        if mode != self._mode:
            self._mode = mode
            if mode == "depth":
                self.log("INFO", f"mode depth: 3D landmarks from {self.cfg['depth_image_topic']}")
            else:
                self.log("INFO", f"mode world: no depth on {self.cfg['depth_image_topic']} for "
                                 f"{self.cfg['depth_wait_s']} s, using MediaPipe world landmarks")

    def _stale(self, arrived):
        """A frame from before the camera was declared lost (it waited behind a slow
        inference): a command from it would move the arms after the statechart said hold,
        and it must not declare the camera back. Call with _camera_lock held."""
        if (self._camera_ok is not False
                or time.monotonic() - arrived <= self.cfg["camera_timeout_s"]):
            return False
        self.stats["stale"] += 1
        return True

    def _process(self, mode, color, depth_msg, received):
        t_start = time.monotonic()
        with self._camera_lock:
            if self._stale(received):
                return
        self._set_camera(True)
        try:
            img, order = self._to_color(color)
            if img is None:
                return
            depth = scale = None
            if depth_msg is not None:
                depth, scale = self._to_depth(depth_msg, img.shape)
                if depth is None:
                    return
        except ValueError as exc:
            self.report_once("image_size", f"image could not be read ({exc})")
            return
        t_converted = time.monotonic()
        self._set_mode(mode)
        stamp = color.header.stamp.to_sec() or rospy.get_time()
        intr = self._intrinsics(img.shape[1], img.shape[0]) if depth is not None else None
        res = self.pipeline.process(img, stamp, depth, scale, intr, order=order)
        t_processed = time.monotonic()
        self.stats["processed"] += 1
        self._done_at.append(time.monotonic())
        with self._feed_lock:
            self._feed = (img, order, res.pose, res.tracked, color.header)
            self._feed_seq += 1
        self._handle_result(res, color.header.stamp, received)
        t_end = time.monotonic()
        # Seconds per stage; "transport" is camera stamp -> our callback (same clock only).
        transport = rospy.get_time() - (t_end - received) - stamp
        inference = self.pipeline.last_inference_s
        # Running totals: a benchmark divides their change by the change of "processed".
        self.stats["work_s"] += t_end - t_start
        self.stats["inference_s"] += inference
        self._timing.append((transport, t_start - received, t_converted - t_start, inference,
                             t_processed - t_converted - inference, t_end - t_processed,
                             t_end - received))

    def _handle_result(self, res, stamp, received):
        if res.problem:
            self.report_once(f"depth:{res.problem.split(':')[0]}", res.problem)
        if res.command is None:
            self.stats["untracked"] += 1
            if self._person is not False:
                self._person = False
                why = "nobody in view" if res.pose is None else "an arm or hip landmark is missing"
                self.event("person_lost", f"person lost ({why}): holding the last command")
            return
        with self._camera_lock:   # atomic with camera_lost: no command after it
            if self._stale(received):
                return
            self.publish_command(res.command, stamp)
        if self._person is not True:
            self._person = True
            self.event("person_found", "person found: imitating")

    def publish_command(self, command, stamp):
        if not np.all(np.isfinite(command)):
            return
        rate = self.frame_rate() or 15.0
        # Never less than the move needs at the configured speed (see safety.step_duration).
        tfs = rospy.Duration.from_sec(step_duration(
            self._last_command, command, self.cfg["speed_fraction"],
            self.cfg["command_time_s"] or 1.0 / rate))
        self._last_command = np.array(command, dtype=float)
        for pub, names, values in ((self.pub_left, LEFT_ARM_JOINTS, command[:5]),
                                   (self.pub_right, RIGHT_ARM_JOINTS, command[5:])):
            msg = JointTrajectory()
            msg.joint_names = list(names)
            msg.points = [JointTrajectoryPoint(positions=[float(v) for v in values],
                                               time_from_start=tfs)]
            pub.publish(msg)
        js = JointState()
        js.header.stamp = stamp
        js.name = list(ARM_JOINTS)
        js.position = [float(v) for v in command]
        self.pub_angles.publish(js)
        self.stats["published"] += 1
        self._latency.append(rospy.get_time() - stamp.to_sec())

    # --- main loop: feed, watchdog, status ----------------------------------------------------
    def timing(self):
        """Per stage {p50, p95, mean} in ms over the last frames (TIMING_STAGES), or None."""
        if not self._timing:
            return None
        t = np.array(self._timing) * 1000.0
        p = np.percentile(t, [50, 95], axis=0)
        m = t.mean(axis=0)
        return {name: {"p50": round(float(p[0, i]), 2), "p95": round(float(p[1, i]), 2),
                       "mean": round(float(m[i]), 2)} for i, name in enumerate(TIMING_STAGES)}

    def status(self):
        lat = np.array(self._latency) if self._latency else None
        counts = self.pipeline.counts
        est = self.pipeline.estimator
        return {**self.stats, "enabled": self._enabled, "mode": self._mode,
                "filter": self.pipeline.filter_name, "filtered_frames": counts["tracked"],
                "clamped": counts["clamped"], "speed_limited": counts["speed_limited"],
                "refused": counts["refused"], "person": self._person,
                "camera_ok": self._camera_ok, "frame_rate": self.frame_rate(),
                "processing_fps": self.processing_rate(),
                "latency_p50_s": float(np.percentile(lat, 50)) if lat is not None else None,
                "latency_p95_s": float(np.percentile(lat, 95)) if lat is not None else None,
                "timing_ms": self.timing(), "inference_threads": est.threads,
                "thread_switches": est.chooser.switches if est.chooser else 0,
                "reported": sorted(self._reported), "bad_frame_kinds": dict(self._bad_kinds)}

    def spin_once(self):
        self._publish_feed()
        self._watch_camera()

    def _publish_feed(self):
        from peppertrace.io.pose import draw_skeleton
        with self._feed_lock:
            if self._feed is None or self._feed_seq == self._feed_sent:
                return
            img, order, pose, tracked, header = self._feed
            self._feed_sent = self._feed_seq
        if not self._enabled or self.pub_feed.get_num_connections() == 0:
            return
        # Only here, at the feed's rate and only with a viewer, is the frame copied for drawing.
        if order == "bgr":
            bgr = draw_skeleton(img, pose, self.cfg["min_visibility"], tracked)
        else:
            bgr = draw_skeleton(cv2.cvtColor(img, cv2.COLOR_RGB2BGR), pose,
                                self.cfg["min_visibility"], tracked, copy=False)
        # The camera's header: a feed image and the command made from it share the stamp, so
        # a recording can show each command beside the frame it came from.
        self.pub_feed.publish(bgr_message(bgr, header))

    def _watch_camera(self):
        last = self._last_color_wall
        if last is None:
            if "no_frames" not in self._reported and time.monotonic() - self._started > 5.0:
                self._reported.add("no_frames")
                self.log("WARN", f"no images on {self.cfg['color_image_topic']} yet: is the "
                                 f"camera or video driver running?")
            return
        self._set_camera(time.monotonic() - last <= self.cfg["camera_timeout_s"])

    def _set_camera(self, ok):
        """camera_lost / camera_ok once per change, from the main loop or the worker.

        Published under the lock so that the worker's person event for the first frame after
        a gap always follows camera_ok: the statechart leaves CameraLost for PersonLost on
        camera_ok and would miss a person_found that came first.
        """
        with self._camera_lock:
            was = self._camera_ok
            if ok == was:
                return
            self._camera_ok = ok
            if not ok:
                # Whoever is in view when the frames return is news for the statechart.
                self._person = None
                self.event("camera_lost", f"camera lost: no images on "
                                          f"{self.cfg['color_image_topic']} for "
                                          f"{self.cfg['camera_timeout_s']} s", "WARN")
            elif was is False:
                self.event("camera_ok", "camera back: images arriving again")

    def run(self):
        rate = rospy.Rate(self.cfg["feed_rate_hz"])
        next_status = 0.0
        while not rospy.is_shutdown():
            self.spin_once()
            now = time.monotonic()
            if now >= next_status:
                self.pub_status.publish(String(data=json.dumps(self.status())))
                next_status = now + 1.0
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break
        self.shutdown()

    def shutdown(self):
        with self._cond:
            self._stop = True
            self._cond.notify()
        self.worker.join(2.0)
        s = self.stats
        rospy.loginfo(f"skeletal model stopping: {s['processed']} frames processed, "
                      f"{s['dropped']} dropped (inference slower than the camera), "
                      f"{s['published']} commands, {s['bad_frames']} bad frames")
        self.pipeline.close()
