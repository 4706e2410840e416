"""One frame in, one command per tracked part out: the skeletal model's pipeline without ROS.

MediaPipe -> 3D landmarks (aligned depth and intrinsics: "depth" mode; MediaPipe's own
world landmarks when there is no depth: "world" mode) -> per part (core.imitation: each arm
on its own, the head, the hands) retargeting -> filter -> safety.
The ROS node, the offline command and the benchmark all run this same function, so what the
benchmark times and what the offline command writes is what the robot gets.
"""
import time
from collections import namedtuple

import numpy as np

from peppertrace.core.depth import depth_problem, lift_landmarks
from peppertrace.core.imitation import ImitationPipeline, mediapipe_arms_visible
from peppertrace.core.landmarks import REQUIRED_LANDMARKS
from peppertrace.io.pose import PoseEstimator

FrameResult = namedtuple("FrameResult", "pose points mode step problem")
FrameResult.__doc__ = """pose: PoseResult or None (nobody); points: (33, 3) or None; mode:
'depth' or 'world'; step: core.imitation.ImitationStep; problem: why this frame's depth was
unusable (text, or None). ``FrameResult.command`` is the 14-vector (IMITATED_JOINTS) to
publish or None, ``groups`` the tracked flag of each JOINT_GROUPS part, ``tracked`` True
when any part is."""
FrameResult.command = property(lambda self: self.step.command)
FrameResult.groups = property(lambda self: self.step.tracked)
FrameResult.tracked = property(lambda self: self.step.command is not None)


def visible_arms(result, min_visibility):
    """MediaPipe's own per-arm visibility in a FrameResult (what imitation is measured
    against): {"left_arm": bool, "right_arm": bool}."""
    pose = result.pose
    return mediapipe_arms_visible(None if pose is None else pose.visibility, min_visibility)


class SkeletalPipeline:
    """MediaPipe + lifting + ImitationPipeline, configured by a checked skeletal config dict."""

    # convert: colours for MediaPipe; inference: MediaPipe; hands: the hand landmark model on
    # the wrist crops (io.hand_crop; 0 when hand_crops is off); lift: its landmarks to 3D
    # points; arms: retargeting, filter and safety of every part (ImitationPipeline.step).
    STAGES = ("convert", "inference", "hands", "lift", "arms")

    def __init__(self, cfg, estimator=None, adaptive_threads=False, warn=None):
        self.cfg = cfg
        # Told once per demonstration when the filter falls back (ImitationPipeline.notice).
        self.warn = warn
        # adaptive_threads (the live node): with inference_threads null, run one thread or
        # every core, whichever is measured faster (core.thread_choice).
        self.estimator = estimator or PoseEstimator(
            cfg["model"], cfg["inference_threads"],
            min_detection_confidence=cfg["min_detection_confidence"],
            min_tracking_confidence=cfg["min_tracking_confidence"],
            adaptive=adaptive_threads and cfg["inference_threads"] is None)
        self.hand_crops = _hand_stage(cfg)
        self.filter_name = cfg["filter"]
        self.arms = None
        self.rate_hz = None
        self.pose = None
        # Seconds the last frame spent in MediaPipe (for the node's timing report), and in
        # each stage around it (STAGES).
        self.last_inference_s = 0.0
        self.last_stages = dict.fromkeys(self.STAGES, 0.0)
        self._frame = None    # (image, order, pose) of the latest frame, for read_hands
        self._hand21 = None   # the hands read on it, for the next frame
        # Check the filter name now, not at the first person in front of the camera.
        self._probe()

    def _new_arms(self, rate_hz):
        self.arms = self._make(rate_hz)
        self.arms.seed(self.pose)
        if self.arms.notice and self.warn is not None:
            self.warn(self.arms.notice)
        return self.arms

    def reset(self, rate_hz=None, pose=None):
        """A new stream: the filter is rebuilt for ``rate_hz`` at the next frame, and the
        safety stage starts from the robot's measured ``pose`` (if known)."""
        self.rate_hz = rate_hz
        self.pose = pose
        self.arms = None
        self._frame = self._hand21 = None
        if self.hand_crops is not None:
            self.hand_crops.reset()

    def filter_names(self):
        return (self.arms or self._probe()).filter_names()

    def _probe(self):
        return self._make(15.0)

    def _make(self, rate_hz):
        return ImitationPipeline(self.filter_name, rate_hz, self.cfg["filter_params"],
                                 self.cfg["speed_fraction"], self.cfg["imitate"])

    def set_filter(self, name):
        """Switch the filter at run time; ValueError naming the valid ones."""
        probe = self.arms or self._probe()
        probe.set_filter(name)
        self.filter_name = name

    @property
    def counts(self):
        return dict(self.arms.counts) if self.arms else {
            "frames": 0, "tracked": 0, "clamped": 0, "speed_limited": 0, "refused": 0}

    def process(self, bgr, t, depth=None, depth_scale=None, intrinsics=None, order="bgr",
                hands_now=None, defer_hands=False):
        """Run one frame taken at time ``t`` (s). ``depth`` None selects world mode.

        ``order`` "rgb" when ``bgr`` is really RGB (a ROS rgb8 image: no conversion needed).
        The hands' crop reading (when hand_crops is on) is taken after the frame's command and
        used from the next frame on: a hand read (~0.3x Pose's time, on one frame in two)
        must not delay the arms' command it does not change. ``hands_now``: see
        ``read_hands``; ``defer_hands`` True leaves the read to the caller's ``read_hands``
        once the command is sent (the live node).
        """
        arms = self.arms or self._new_arms(self.rate_hz or 15.0)
        mode = "world" if depth is None else "depth"
        problem = None
        if depth is not None:
            if depth.ndim != 2 or depth.shape[:2] != bgr.shape[:2]:
                problem = depth_problem(depth, bgr.shape)
        t0 = time.perf_counter()
        pose = None if problem else self.estimator.process(bgr, order)
        t1 = time.perf_counter()
        convert, inference = (0.0, 0.0) if problem else (self.estimator.last_convert_s,
                                                         self.estimator.last_s)
        self.last_inference_s = inference
        points = None
        if pose is not None:
            if depth is None:
                points = pose.world.copy() if pose.world is not None else None
                if points is not None:
                    points[~(pose.visibility >= self.cfg["min_visibility"])] = np.nan
            else:
                points = lift_landmarks(pose.pixels, pose.visibility, depth, intrinsics,
                                        depth_scale, self.cfg["depth_window"],
                                        self.cfg["min_depth_m"], self.cfg["max_depth_m"],
                                        self.cfg["min_visibility"])
                if not np.any(np.isfinite(points[list(REQUIRED_LANDMARKS), 2])):
                    # Only then is the whole-image check worth its time.
                    problem = depth_problem(depth, bgr.shape)
        t2 = time.perf_counter()
        hand21, self._hand21 = self._hand21, None
        step = arms.step(points, t, None if pose is None else pose.visibility, hand21)
        # lift: also MediaPipe's landmarks unpacked into arrays (PoseEstimator, outside last_s)
        self.last_stages = {"convert": convert, "inference": inference, "hands": 0.0,
                            "lift": t2 - t1 + max(0.0, t1 - t0 - convert - inference),
                            "arms": time.perf_counter() - t2}
        self._frame = (bgr, order, pose)
        if not defer_hands:
            self.read_hands(hands_now)
        return FrameResult(pose, points, mode, step, problem)

    def read_hands(self, hands_now=None):
        """The hand crops of the latest frame, for the next frame's hands (when it is a
        hand's turn and Pose found someone). ``hands_now(cost_s)`` is asked first whether
        the read may take ``cost_s`` (its recent cost; None before its first read): the live
        node allows it only if it ends before the next camera frame is due; None: always.
        Refused, the hands hold their last reading and the hand reads on a later frame."""
        frame, self._frame = self._frame, None
        if self.hand_crops is None or frame is None or frame[2] is None:
            return
        t0 = time.perf_counter()
        cost = self.hand_crops.due_s()
        if hands_now is None or cost == 0.0 or hands_now(cost):
            self._hand21 = self.hand_crops.process(*frame)
        else:
            self.hand_crops.refused()
        self.last_stages["hands"] = time.perf_counter() - t0

    def close(self):
        self.estimator.close()
        if self.hand_crops is not None:
            self.hand_crops.close()


def _hand_stage(cfg):
    """The wrist-crop hand stage the config asks for (io.hand_crop), or None: off, or the
    hands not imitated."""
    if not cfg.get("hand_crops") or not cfg["imitate"].get("hands", True):
        return None
    from peppertrace.io.hand_crop import HandCropStage
    return HandCropStage(cfg["hand_model"], cfg["hand_crop_every"], cfg["min_visibility"])
