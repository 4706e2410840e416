"""The skeletal_model node: camera frames in, Pepper arm commands out.

Threads: rospy's callbacks only store the newest frame (and count what they replace); one
worker thread runs the pipeline (peppertrace.skeletal) on the newest frame; the main loop
draws and publishes the image feed at its own rate (the latest frame is shared under a lock)
and watches for the camera going silent. Nothing is published when a needed landmark is
missing, so Pepper's controllers hold the last command.

Idle (subscribed, no inference, no output) until enabled through the std_srvs/SetBool
service (the statechart's Demonstrating state calls it), or from start with
``start_enabled``. Private ROS parameters named like config keys override the file.
"""
import json
import os
import sys
import threading
import time
from collections import deque
from pathlib import Path

import numpy as np
import rospy
from cv_bridge import CvBridge, CvBridgeError
from sensor_msgs.msg import CameraInfo, Image, JointState
from std_msgs.msg import String
from std_srvs.srv import SetBool, SetBoolResponse
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from ..core import skeletal_config
from ..core.config import ConfigError, check_config
from ..core.depth import (depth_scale_for_encoding, intrinsics_from_matrix, scale_intrinsics)
from ..core.pepper import ARM_JOINTS, LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS
from ..core.safety import step_duration

COMPONENT = "Skeletal Model"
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
    """'FILTER,<name>' -> name; None for any other command (not ours)."""
    head, _, rest = text.strip().partition(",")
    if head.strip().upper() != "FILTER":
        return None
    return rest.strip()


class SkeletalModelNode:
    def __init__(self, cfg, pipeline=None):
        from ..skeletal import SkeletalPipeline  # MediaPipe: slow import, after config checks
        self.cfg = cfg
        self.bridge = CvBridge()
        self.pipeline = pipeline or SkeletalPipeline(cfg)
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
        self._person = None
        self._mode = None
        self._reported = set()
        self._info_intrinsics = None
        self._info_size = None
        self.stats = {"received": 0, "processed": 0, "dropped": 0, "published": 0,
                      "untracked": 0, "bad_frames": 0}
        self._latency = deque(maxlen=300)
        self._done_at = deque(maxlen=30)
        self._last_command = None           # the latest command published    # monotonic end times of the latest inferences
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
        self.sub_color = message_filters.Subscriber(c["color_image_topic"], Image, queue_size=2,
                                                    buff_size=2 ** 24)
        self.sub_depth = message_filters.Subscriber(c["depth_image_topic"], Image, queue_size=2,
                                                    buff_size=2 ** 24)
        self.sync = message_filters.ApproximateTimeSynchronizer(
            [self.sub_color, self.sub_depth], queue_size=5, slop=c["sync_slop"])
        self.sync.registerCallback(self._on_pair)
        self.sub_color.registerCallback(self._on_color)
        self.sub_depth.registerCallback(self._on_depth)
        self.sub_info = rospy.Subscriber(c["camera_info_topic"], CameraInfo, self._on_info,
                                         queue_size=1)
        self.sub_cmd = rospy.Subscriber(c["gui_commands_topic"], String, self._on_command,
                                        queue_size=10)
        self.srv = rospy.Service(c["enable_service"], SetBool, self._on_enable)
        self.worker = threading.Thread(target=self._work, name="skeletal_inference", daemon=True)
        self.worker.start()
        self.log("INFO", f"ready: model {self.pipeline.estimator.model} on "
                         f"{self.pipeline.estimator.threads} inference thread(s), filter "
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
        if kind not in self._reported:
            self._reported.add(kind)
            self.log("WARN", f"{text} (such frames are skipped; this is reported once)")

    # --- callbacks: store, count, never compute ---------------------------------------------
    def _on_color(self, msg):
        now = time.monotonic()
        self.stats["received"] += 1
        if self._first_color_wall is None:
            self._first_color_wall = now
        self._last_color_wall = now
        stamp = msg.header.stamp.to_sec()
        if stamp > 0:
            self._stamps.append(stamp)
        self._colors_since_depth += 1
        depth_fresh = (self._last_depth_wall is not None
                       and now - self._last_depth_wall < self.cfg["depth_wait_s"])
        # A source that never sent depth is a plain video after a few frames; one whose depth
        # stopped gets depth_wait_s to come back before the mode changes.
        waited = (now - (self._last_depth_wall or self._first_color_wall) >= self.cfg["depth_wait_s"]
                  or (self._last_depth_wall is None and self._colors_since_depth > 5))
        if not depth_fresh and waited:
            self._offer(("world", msg, None))

    def _on_depth(self, msg):
        self._last_depth_wall = time.monotonic()
        self._colors_since_depth = 0

    def _on_pair(self, color, depth):
        self._offer(("depth", color, depth))

    def _offer(self, item):
        with self._cond:
            if not self._enabled:
                return
            if self._slot is not None:
                self.stats["dropped"] += 1
            self._slot = item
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

    def _to_bgr(self, msg):
        if msg.encoding not in ("bgr8", "rgb8", "bgra8", "rgba8", "mono8"):
            self.report_once("color_encoding", f"colour image encoding {msg.encoding!r} is not "
                                               f"supported: publish bgr8 or rgb8")
            return None
        return self.bridge.imgmsg_to_cv2(msg, "bgr8")

    def _to_depth(self, msg, shape):
        scale = depth_scale_for_encoding(msg.encoding)
        if scale is None:
            self.report_once("depth_encoding", f"depth image encoding {msg.encoding!r} is not "
                                               f"supported: publish 16UC1 (mm) or 32FC1 (m)")
            return None, None
        depth = self.bridge.imgmsg_to_cv2(msg, "passthrough")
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

    def _process(self, mode, color, depth_msg):
        try:
            bgr = self._to_bgr(color)
            if bgr is None:
                return
            depth = scale = None
            if depth_msg is not None:
                depth, scale = self._to_depth(depth_msg, bgr.shape)
                if depth is None:
                    return
        except CvBridgeError as exc:
            self.report_once("bridge", f"image could not be converted ({exc})")
            return
        self._set_mode(mode)
        stamp = color.header.stamp.to_sec() or rospy.get_time()
        intr = self._intrinsics(bgr.shape[1], bgr.shape[0]) if depth is not None else None
        res = self.pipeline.process(bgr, stamp, depth, scale, intr)
        self.stats["processed"] += 1
        self._done_at.append(time.monotonic())
        with self._feed_lock:
            self._feed = (bgr, res.pose, res.tracked, color.header)
            self._feed_seq += 1
        if res.problem:
            self.report_once(f"depth:{res.problem.split(':')[0]}", res.problem)
        if res.command is None:
            self.stats["untracked"] += 1
            if self._person is not False:
                self._person = False
                why = "nobody in view" if res.pose is None else "an arm or hip landmark is missing"
                self.event("person_lost", f"person lost ({why}): holding the last command")
            return
        self.publish_command(res.command, color.header.stamp)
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
    def status(self):
        lat = np.array(self._latency) if self._latency else None
        counts = self.pipeline.counts
        return {**self.stats, "enabled": self._enabled, "mode": self._mode,
                "filter": self.pipeline.filter_name, "filtered_frames": counts["tracked"],
                "clamped": counts["clamped"], "speed_limited": counts["speed_limited"],
                "refused": counts["refused"], "person": self._person,
                "camera_ok": self._camera_ok, "frame_rate": self.frame_rate(),
                "processing_fps": self.processing_rate(),
                "latency_p50_s": float(np.percentile(lat, 50)) if lat is not None else None,
                "latency_p95_s": float(np.percentile(lat, 95)) if lat is not None else None,
                "reported": sorted(self._reported)}

    def spin_once(self):
        self._publish_feed()
        self._watch_camera()

    def _publish_feed(self):
        from ..pose import draw_skeleton
        with self._feed_lock:
            if self._feed is None or self._feed_seq == self._feed_sent:
                return
            bgr, pose, tracked, header = self._feed
            self._feed_sent = self._feed_seq
        if not self._enabled or self.pub_feed.get_num_connections() == 0:
            return
        img = draw_skeleton(bgr, pose, self.cfg["min_visibility"], tracked)
        msg = self.bridge.cv2_to_imgmsg(img, "bgr8")
        # The camera's stamp: a feed image and the command made from it share it, so a
        # recording can show each command beside the frame it came from.
        msg.header = header
        self.pub_feed.publish(msg)

    def _watch_camera(self):
        last = self._last_color_wall
        if last is None:
            if "no_frames" not in self._reported and time.monotonic() - self._started > 5.0:
                self._reported.add("no_frames")
                self.log("WARN", f"no images on {self.cfg['color_image_topic']} yet: is the "
                                 f"camera or video driver running?")
            return
        silent = time.monotonic() - last > self.cfg["camera_timeout_s"]
        if silent and self._camera_ok is not False:
            self._camera_ok = False
            self.event("camera_lost", f"camera lost: no images on {self.cfg['color_image_topic']} "
                                      f"for {self.cfg['camera_timeout_s']} s", "WARN")
        elif not silent and self._camera_ok is False:
            self._camera_ok = True
            self.event("camera_ok", "camera back: images arriving again")
        elif not silent and self._camera_ok is None:
            self._camera_ok = True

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


def private_overrides():
    out = {}
    for key in skeletal_config.SCHEMA:
        if rospy.has_param("~" + key):
            out[key] = rospy.get_param("~" + key)
    return out


def main(argv=None):
    rospy.init_node("skeletal_model")
    path = rospy.get_param("~config", str(DEFAULT_CONFIG))
    try:
        cfg = load_node_config(path, private_overrides())
    except ConfigError as exc:
        rospy.logfatal(str(exc))
        return 2
    try:
        node = SkeletalModelNode(cfg)
    except ValueError as exc:  # model not installed, unknown filter...
        rospy.logfatal(f"{path}: {exc}")
        return 2
    node.run()
    return 0


if __name__ == "__main__":
    sys.exit(main())
