"""The skeletal_model node: camera frames in, Pepper arm commands out.

Threads: rospy's callbacks only queue each frame (a short queue, core/frame_queue.py: the
oldest dropped when it is full, and counted); one worker thread runs the pipeline
(peppertrace.io.skeletal) on the queued frames, oldest first
(ros/skeletal_frames.py); the main loop publishes the image feed at its own rate
(ros/skeletal_feed.py) and watches for the camera going silent. Nothing is published when a needed landmark is
missing, so Pepper's controllers hold the last command.

The rules (depth or world mode, camera lost and back, stale frames, person events, counts
and timings) are core.camera_session's; images are decoded by ros/images.py and the
output messages built by ros/messages.py (shared with `peppertrace offline`). This class
keeps the ROS wiring: publishers, subscriptions, service, callbacks, status and main loop.

Idle (subscribed, no inference, no output) until enabled through the std_srvs/SetBool
service (the statechart's Demonstrating state calls it), or from start with
``start_enabled``. Private ROS parameters named like config keys override the file.
"""
import json
import threading
import time

import rospy
from sensor_msgs.msg import CameraInfo, Image, JointState
from std_msgs.msg import String
from std_srvs.srv import SetBool, SetBoolResponse
from trajectory_msgs.msg import JointTrajectory

from ..core import commands
from ..core.camera_session import CameraWatch, DepthModeChooser, FrameStats
from ..core.depth import intrinsics_from_matrix
from ..core.frame_queue import FrameQueue
from ..core.stage_timing import StageTimes
from .image_receive import ReceivedImage, read_directly
from .messages import ArmCommandMessages
from .skeletal_feed import SkeletalFeed
from .skeletal_frames import FrameWorker

COMPONENT = "Skeletal Model"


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


def thread_choice(chooser):
    """The thread chooser's state for the status (None with a fixed thread count)."""
    if chooser is None:
        return None
    return {"kept": chooser.kept, "measuring": chooser.measuring, "checks": chooser.checks,
            "measured_ms": {str(n): round(1000.0 * s, 2) for n, s in chooser.measured.items()
                            if s != float("inf")}}


class SkeletalModelNode(FrameWorker):
    def __init__(self, cfg, pipeline=None):
        from peppertrace.io.skeletal import SkeletalPipeline  # MediaPipe: slow import, after config checks
        self.cfg = cfg
        self.pipeline = pipeline or SkeletalPipeline(cfg, adaptive_threads=True,
                                                     warn=lambda text: self.log("WARN", text))
        self.valid_filters = self.pipeline.filter_names()
        self._cond = threading.Condition()
        self._queue = FrameQueue(cfg["frame_queue"])
        self._stop = False
        self._enabled = bool(cfg["start_enabled"])
        self._pending_reset = True
        self._pending_filter = None
        self.modes = DepthModeChooser(cfg["depth_wait_s"])
        self.watch = CameraWatch(cfg["camera_timeout_s"], cfg["color_image_topic"])
        self._camera_lock = threading.Lock()
        self.frames = FrameStats()
        self.stats = self.frames.counts
        self.stages = StageTimes()
        self._info_intrinsics = None
        self._info_size = None
        self.output = ArmCommandMessages(cfg, live=True)
        self._started = time.monotonic()

        c = cfg
        # One controller topic per part (arms, head, hands: ros/messages.py) and the angles.
        self.publishers = {t: rospy.Publisher(t, JointTrajectory, queue_size=1)
                           for t in self.output.group_topics.values()}
        self.publishers[c["joint_angles_topic"]] = rospy.Publisher(
            c["joint_angles_topic"], JointState, queue_size=10)
        self.tracked = {g: False for g in self.output.group_topics}
        self.pub_feed = rospy.Publisher(c["skeletal_model_feed_topic"], Image, queue_size=1)
        self.feed = SkeletalFeed(self.pub_feed, c["min_visibility"], c["feed_width"],
                                 self.stages.feed)
        self.pub_events = rospy.Publisher(c["events_topic"], String, queue_size=10)
        self.pub_logs = rospy.Publisher(c["system_logs_topic"], String, queue_size=20)
        self.pub_status = rospy.Publisher(c["status_topic"], String, queue_size=1, latch=True)

        import message_filters
        # buff_size above one frame: rospy reads a message in fewer, larger recv calls.
        # tcp_nodelay: without it Nagle's algorithm can hold a frame's last segment until
        # the previous one is acknowledged (a delayed ACK: tens of ms of latency).
        # ReceivedImage: the pixels stay in the buffer rospy read (no copy; ros/image_receive.py).
        image_opts = {"queue_size": 2, "buff_size": 2 ** 24, "tcp_nodelay": True}
        self.sub_color = message_filters.Subscriber(c["color_image_topic"], ReceivedImage,
                                                    **image_opts)
        self.sub_depth = message_filters.Subscriber(c["depth_image_topic"], ReceivedImage,
                                                    **image_opts)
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
        est = self.pipeline.estimator
        measured = " (or one, whichever is measured faster)"
        threads = f"{est.max_threads}{measured}" if est.chooser else est.threads
        self.log("INFO", f"ready: model {est.model} on {threads} inference thread(s), filter "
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
        if self.frames.bad_frame(kind):
            self.log("WARN", f"{text} (such frames are skipped; this is reported once)")

    # --- callbacks: store, count, never compute ---------------------------------------------
    def _on_color(self, msg):
        now = time.monotonic()
        self.stats["received"] += 1
        self.frames.stamp(msg.header.stamp.to_sec())
        if self.modes.color(now):
            self._offer(("world", msg, None, now))

    def _on_depth(self, msg):
        self.modes.depth(time.monotonic())

    def _on_pair(self, color, depth):
        self._offer(("depth", color, depth, time.monotonic()))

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
        with self._camera_lock, self._cond:   # atomic with the worker's check and publish
            changed = self._enabled != bool(req.data)
            self._enabled = bool(req.data)
            self._queue.clear()
            if self._enabled and changed:
                self._pending_reset = True
        if changed:
            self.log("INFO", "enabled: imitating" if req.data else "disabled: idle")
        return SetBoolResponse(success=True, message="enabled" if req.data else "disabled")

    # --- main loop: feed, watchdog, status ----------------------------------------------------
    def status(self):
        counts = self.pipeline.counts
        est, crops = self.pipeline.estimator, self.pipeline.hand_crops
        p50, p95 = self.frames.latency_percentiles()
        return {**self.stats, "enabled": self._enabled, "mode": self.modes.mode,
                "filter": self.pipeline.filter_name, "filtered_frames": counts["tracked"],
                "clamped": counts["clamped"], "speed_limited": counts["speed_limited"],
                "refused": counts["refused"], "person": self.watch.person,
                "tracked": dict(self.tracked),
                "camera_ok": self.watch.camera_ok, "frame_rate": self.frame_rate(),
                "processing_fps": self.processing_rate(),
                "latency_p50_s": p50, "latency_p95_s": p95,
                "timing_ms": self.stages.timing_ms(), "inference_threads": est.threads,
                "thread_switches": est.chooser.switches if est.chooser else 0,
                "reported": sorted(self.frames.reported),
                "bad_frame_kinds": dict(self.frames.bad_kinds),
                # Work outside inference, per stage (core.stage_timing: target < 10%), and
                # the stage totals since start for a benchmark's before/after difference.
                "overhead": self.stages.overhead(),
                "stage_totals_s": {**self.stages.totals, "frames": self.stages.frames},
                "thread_choice": thread_choice(est.chooser),
                # Hands the crop stage read (tried) and found since start: how often the
                # hands follow the hand model (it reads only in the time the camera leaves).
                "hand_reads": dict(crops.counts) if crops else None}

    def spin_once(self):
        self.feed.publish(self._enabled)
        self._watch_camera()
        # New image connections read each frame straight into its buffer (image_receive).
        for sub in (self.sub_color, self.sub_depth):
            read_directly(sub.sub)

    def _watch_camera(self):
        now = time.monotonic()
        ok = self.watch.silent(self.modes.last_color, now)
        if ok is None:
            if now - self._started > 5.0 and self.frames.first_time("no_frames"):
                self.log("WARN", f"no images on {self.cfg['color_image_topic']} yet: is the "
                                 f"camera or video driver running?")
            return
        self._set_camera(ok)

    def _set_camera(self, ok):
        """camera_lost / camera_ok once per change, from the main loop or the worker.

        Published under the lock so that the worker's person event for the first frame after
        a gap always follows camera_ok: the statechart leaves CameraLost for PersonLost on
        camera_ok and would miss a person_found that came first.
        """
        with self._camera_lock:
            change = self.watch.camera(ok)
            if change:
                self.event(*change)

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
