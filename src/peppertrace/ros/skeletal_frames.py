"""The skeletal_model node's worker thread: the queued frames through the pipeline to Pepper.

rospy's callbacks only queue each frame (``_offer``; core.frame_queue: ``frame_queue`` frames
at most, the oldest pushed out and counted as dropped); the worker thread takes the oldest,
decodes it (ros/images.py), runs the pipeline (peppertrace.io.skeletal), publishes the
commands (ros/messages.py), then hands the frame to the feed (ros/skeletal_feed.py) and
reads its hands for the next frame (SkeletalPipeline.read_hands). The rules on stale frames
and person events are core.camera_session's.

A mixin of SkeletalModelNode (ros/skeletal_model.py), which owns the publishers, the locks
and the counters this half uses.
"""
import time

import rospy

from ..core.camera_session import resolve_intrinsics
from ..core.frame_queue import ends_before_next_frame
from .images import ImageProblem, color_pixels, depth_pixels


class FrameWorker:
    """The worker half of SkeletalModelNode: slot, thread loop, one frame's processing."""

    def _offer(self, item):
        with self._cond:
            if not self._enabled:
                return
            # item: (mode, color, depth, monotonic receive time)
            if self._queue.put(item) is not None:
                self.stats["dropped"] += 1
            self._cond.notify()

    def _time_for_hands(self, cost_s):
        """The hand model (a second model, ~0.3x Pose's time) runs only in the time the
        camera leaves: not while a frame waits, and not if it would end after the next frame
        is due. Then that frame would wait for it: with the queue check alone, the full model
        at 1280x720 on the 2-core machine had latency p95 52-58 ms and 1-11 drops a minute
        where hand reads ran past the next frame, against 41-42 ms and 0-1 with this; where
        they fitted, both gave 41-43 ms and 0-1 (README, Speed of the live skeletal model)."""
        with self._cond:
            if len(self._queue):
                return False
        return ends_before_next_frame(time.monotonic(), self._arrived, self.frame_rate(), cost_s)

    def processing_rate(self):
        return self.frames.processing_rate(time.monotonic(), self._enabled)

    def frame_rate(self):
        return self.frames.frame_rate()

    def _work(self):
        while True:
            with self._cond:
                while not len(self._queue) and not self._stop:
                    self._cond.wait(0.5)
                if self._stop:
                    return
                # A frame that waited past its allowance while a newer one waits is
                # skipped: the queue absorbs a slow frame, not a worker slower than the
                # camera (core.frame_queue).
                rate = self.frame_rate()
                item, skipped = self._queue.take_fresh(time.monotonic(),
                                                       1.0 / rate if rate else None)
                self.stats["dropped"] += skipped
                reset, self._pending_reset = self._pending_reset, False
                new_filter, self._pending_filter = self._pending_filter, None
            try:   # nothing here may stop the worker: a reset or a frame that fails is told
                if reset:   # a new demonstration starts from where the arms are
                    self.pipeline.reset(self.frame_rate() or 15.0, pose=self.output.reset())
                    self.watch.forget_person()
                if new_filter:
                    try:
                        self.pipeline.set_filter(new_filter)
                        self.log("INFO", f"filter set to {new_filter}")
                    except ValueError as exc:
                        self.log("ERROR", f"{exc}")
                self._process(*item)
            except Exception as exc:  # one bad frame must never stop the node
                self.report_once(f"error:{type(exc).__name__}", f"frame failed: {exc!r}")

    def _intrinsics(self, width, height):
        c = self.cfg
        size = (c["image_width"], c["image_height"])
        intr, source = resolve_intrinsics(width, height, c["camera_intrinsics"], size,
                                          self._info_intrinsics, self._info_size)
        if source == "config scaled" and self.frames.first_time("scaled_intrinsics"):
            self.log("WARN", f"frames are {width}x{height} but camera_intrinsics are for "
                             f"{size[0]}x{size[1]}: scaling them; publish CameraInfo or set "
                             f"image_width/image_height")
        return intr

    def _set_mode(self, mode):
        if self.modes.use(mode):
            if mode == "depth":
                self.log("INFO", f"mode depth: 3D landmarks from {self.cfg['depth_image_topic']}")
            else:
                self.log("INFO", f"mode world: no depth on {self.cfg['depth_image_topic']} for "
                                 f"{self.cfg['depth_wait_s']} s, using MediaPipe world landmarks")

    def _stale(self, arrived):
        """CameraWatch.stale, counted; also a frame done after a disable. Hold _camera_lock."""
        if self._enabled and not self.watch.stale(arrived, time.monotonic()):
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
            img, order = color_pixels(color)
            depth = scale = None
            if depth_msg is not None:
                depth, scale = depth_pixels(depth_msg, img.shape)
        except ImageProblem as exc:
            self.report_once(exc.kind, str(exc))
            return
        except ValueError as exc:
            self.report_once("image_size", f"image could not be read ({exc})")
            return
        t_converted = time.monotonic()
        self._arrived = received
        self._set_mode(mode)
        stamp = color.header.stamp.to_sec() or rospy.get_time()
        intr = self._intrinsics(img.shape[1], img.shape[0]) if depth is not None else None
        res = self.pipeline.process(img, stamp, depth, scale, intr, order=order,
                                    defer_hands=True)
        t_processed = time.monotonic()
        c_processed = time.thread_time()
        self.stats["processed"] += 1
        self.frames.done_at.append(time.monotonic())
        # The command first: the feed image and the hand read (for the next frame) wait.
        self._handle_result(res, color.header.stamp, received)
        publish_cpu = time.thread_time() - c_processed
        self.feed.offer(img, order, res.pose, res.tracked, color.header)
        self.pipeline.read_hands(self._time_for_hands)
        t_end = time.monotonic()
        # Seconds per stage (core.stage_timing); "transport" is camera stamp -> our callback
        # (the same clock only). "publish" is this thread's CPU time, as receive and feed
        # are: its publishes hand the GIL to rospy's writer threads and wait to get it back,
        # and that wait (other threads' work, counted where they are) was most of its wall
        # time (1.5 ms wall, 0.5 ms CPU at 1280x720 on the busy 2-core machine).
        transport = rospy.get_time() - (t_end - received) - stamp
        parts = getattr(self.pipeline, "last_stages", None) or {}
        inference = self.pipeline.last_inference_s
        pipeline_s = t_processed - t_converted
        self.stages.frame(
            transport=transport, wait=t_start - received, decode=t_converted - t_start,
            receive=getattr(color, "receive_s", 0.0) + getattr(depth_msg, "receive_s", 0.0),
            rest=max(0.0, pipeline_s - sum(v for k, v in parts.items() if k != "hands")
                     - (0.0 if parts else inference)),
            publish=publish_cpu, frame=t_end - received,
            **{**parts, "inference": inference})
        with self._cond:   # what a frame costs when frames wait (no hand read then)
            self._queue.worked(t_end - t_start - parts.get("hands", 0.0))
        # Running totals: a benchmark divides their change by the change of "processed".
        self.stats["work_s"] += t_end - t_start
        self.stats["inference_s"] += inference

    def _handle_result(self, res, stamp, received):
        if res.problem:
            self.report_once(f"depth:{res.problem.split(':')[0]}", res.problem)
        self.tracked = dict(res.groups)
        if res.command is None:
            self.stats["untracked"] += 1
        else:
            with self._camera_lock:   # atomic with camera_lost: no command after it
                if self._stale(received):
                    return
                self.publish_command(res.command, stamp,
                                     [g for g, on in res.groups.items() if on])
        # Per arm, and person_found / person_lost for any arm / none (core.camera_session).
        for event in self.watch.arm_events(res.groups, res.pose is not None):
            self.event(*event)

    def publish_command(self, command, stamp, groups=None):
        """The tracked parts' commands and the joint angles (ros/messages.py, as `peppertrace
        offline` writes them); nothing for a command with a non-finite value."""
        messages = self.output.messages(command, stamp, self.frame_rate(), groups)
        for topic, msg in messages:
            self.publishers[topic].publish(msg)
        if messages:
            self.stats["published"] += 1
            self.frames.latency.append(rospy.get_time() - stamp.to_sec())
