"""MediaPipe Pose (legacy solutions API of mediapipe 0.10.21) with a thread count, and drawing.

MediaPipe runs its TFLite inference on one XNNPACK thread unless told otherwise, and neither
of its Python APIs takes a thread count. The legacy solution builds its graph config in
``SolutionBase.__init__`` and hands it to ``_modify_calculator_options`` before starting the
graph; ``_Pose`` extends that hook to set ``delegate.xnnpack.num_threads`` on every
InferenceCalculator (pose detection and landmarks). The landmarks are bit-identical to the
single-threaded ones; only the time changes. We never ask for more threads than the cores
this process may run on: oversubscribing a core made the heavy model 30x slower.

The thread count is fixed when a graph starts (the tasks API's PoseLandmarker takes none
either: another count means another graph or landmarker). So the live node builds one graph
per count at start (building one mid-stream stalls a frame by ~1 s) and sends the first
frame through each; a switch changes the graph in use, which resumes its own tracking
(PoseEstimator.process says why not a restart); core.thread_choice decides from measured
frame times which count runs.

Colour conversion uses ``cv2.cvtColor``: a reversed view (``bgr[..., ::-1]``) is accepted
by MediaPipe but costs a hidden ~9 ms copy a frame at 1280x720.
"""
import os
import time
from collections import namedtuple
from pathlib import Path

import cv2
import numpy as np

from peppertrace.core.landmarks import REQUIRED_LANDMARKS
from peppertrace.core.thread_choice import ThreadChooser

MODEL_COMPLEXITY = {"lite": 0, "full": 1, "heavy": 2}
_MODEL_FILES = {"lite": "pose_landmark_lite.tflite", "full": "pose_landmark_full.tflite",
                "heavy": "pose_landmark_heavy.tflite"}

PoseResult = namedtuple("PoseResult", "pixels visibility world width height")
PoseResult.__doc__ = """One person's landmarks in one frame.

pixels: (33, 2) float image coordinates (x right, y down; may fall outside the image);
visibility: (33,) in [0, 1]; world: (33, 3) MediaPipe world landmarks in metres (origin
between the hips, x right, y down, z away from the camera: the camera optical frame's axes);
width, height: the image size.
"""


def _model_dir():
    import mediapipe
    return Path(mediapipe.__file__).parent / "modules" / "pose_landmark"


def available_models():
    """Model names whose landmark files are installed (``make setup`` adds lite and heavy)."""
    return [name for name, f in _MODEL_FILES.items() if (_model_dir() / f).exists()]


def usable_cores():
    return len(os.sched_getaffinity(0))


def _make_pose_class():
    import mediapipe as mp
    from mediapipe.calculators.tensor import inference_calculator_pb2

    class _Pose(mp.solutions.pose.Pose):
        """mp.solutions.pose.Pose whose inference calculators use ``num_threads`` threads."""

        def __init__(self, num_threads, **kwargs):
            self._num_threads = num_threads
            self.inference_nodes = []
            super().__init__(**kwargs)

        def _modify_calculator_options(self, config, calculator_params):
            super()._modify_calculator_options(config, calculator_params)
            ext = inference_calculator_pb2.InferenceCalculatorOptions.ext
            for node in config.node:
                if node.calculator.startswith("InferenceCalculator"):
                    opts = node.options.Extensions[ext]
                    opts.delegate.xnnpack.num_threads = self._num_threads
                    self.inference_nodes.append(node.name)

    return _Pose


class PoseEstimator:
    """One person's pose per frame, tracking between frames (video mode).

    ``model``: lite, full or heavy; ``threads``: XNNPACK threads (None = every usable core,
    capped at the usable cores). ``adaptive`` (live use only): with more than one thread,
    run whichever of one thread and ``threads`` is faster, measured on the frames
    themselves (core.thread_choice); the landmarks of either thread count are identical,
    but each graph tracks on its own, so results then depend on the machine's load (the
    offline command keeps it off to stay reproducible).
    Raises ValueError for an unknown or uninstalled model.
    """

    def __init__(self, model="full", threads=None, static_image_mode=False,
                 min_detection_confidence=0.5, min_tracking_confidence=0.5, adaptive=False):
        if model not in MODEL_COMPLEXITY:
            raise ValueError(f"unknown MediaPipe model {model!r}: use one of "
                             f"{', '.join(MODEL_COMPLEXITY)}")
        if not (_model_dir() / _MODEL_FILES[model]).exists():
            raise ValueError(f"MediaPipe model {model!r} is not installed "
                             f"({_model_dir() / _MODEL_FILES[model]} missing): run 'make setup' "
                             f"(it needs npm), or use model 'full'")
        usable = usable_cores()
        self.threads = usable if threads is None else max(1, min(int(threads), usable))
        self.model = model
        self.max_threads = self.threads
        self.last_s = 0.0            # seconds in MediaPipe, the last frame
        self.last_convert_s = 0.0    # seconds converting its colours for MediaPipe
        options = dict(static_image_mode=static_image_mode,
                       model_complexity=MODEL_COMPLEXITY[model], smooth_landmarks=True,
                       enable_segmentation=False,
                       min_detection_confidence=min_detection_confidence,
                       min_tracking_confidence=min_tracking_confidence)
        self.chooser = ThreadChooser((1, self.threads)) if adaptive and self.threads > 1 \
            else None
        # Every graph is built now: building one mid-stream would stall a frame by ~1 s.
        counts = self.chooser.candidates if self.chooser else (self.threads,)
        self._graphs = {n: _make_pose_class()(n, **options) for n in counts}
        # A graph's first frame also sets its models up (~0.4 s idle, seconds loaded): the
        # first frame goes through every graph, not the other one at the chooser's first
        # probe in the middle of the stream. (A blank frame would not do: after one, a
        # graph found nobody in the next eight frames of a person.)
        self._cold = len(self._graphs) > 1
        if self.chooser:
            self.threads = self.chooser.current
        self._pose = self._graphs[self.threads]
        if not self._pose.inference_nodes:
            raise RuntimeError("no InferenceCalculator in MediaPipe's pose graph: this wrapper "
                               "needs mediapipe 0.10.21 (requirements.txt)")

    def process(self, image, order="bgr"):
        """Landmarks of the person in a uint8 (H, W, 3) image, or None when nobody is found.

        ``order`` "bgr" (OpenCV's) or "rgb" (MediaPipe's own, and what a RealSense publishes:
        no conversion at all). The image may be a read-only view (of a ROS message's data).
        """
        if image.dtype != np.uint8 or image.ndim != 3 or image.shape[2] != 3:
            raise ValueError(f"expected a {order.upper()} uint8 image (H, W, 3), got "
                             f"{image.dtype} {image.shape}")
        t_in = time.perf_counter()
        if order == "bgr":
            rgb = cv2.cvtColor(image, cv2.COLOR_BGR2RGB)
        elif order == "rgb":
            # MediaPipe copies the pixels into its own frame; a strided view would make that
            # copy silently slow (module docstring), so only a contiguous array goes as is.
            rgb = np.ascontiguousarray(image)
        else:
            raise ValueError(f"colour order {order!r}: use 'bgr' or 'rgb'")
        t0 = time.perf_counter()
        res = self._pose.process(rgb)
        self.last_s = time.perf_counter() - t0
        self.last_convert_s = t0 - t_in
        if self._cold:
            self._cold = False
            for n, graph in self._graphs.items():
                if n != self.threads:
                    graph.process(rgb)
        if self.chooser is not None:
            threads = self.chooser.observe(self.last_s)
            if threads != self.threads:
                # The other graph resumes its own tracking, not restarted: measured on a
                # moving person after 40-180 frames away, its first landmarks were as close
                # to unbroken tracking as a restart's (arm landmarks within 9-12 px against
                # 11-15) and a restart once lost the person for four frames, besides costing
                # ~70 ms on a quiet machine and 300-900 ms on a loaded one (the graph and
                # its models start again): dropped frames at every probe.
                self.threads = threads
                self._pose = self._graphs[threads]
        if res.pose_landmarks is None:
            return None
        h, w = image.shape[:2]
        lm = res.pose_landmarks.landmark
        arr = np.array([(p.x, p.y, p.visibility) for p in lm], dtype=float)
        pixels = arr[:, :2] * (w, h)
        world = None
        if res.pose_world_landmarks is not None:
            world = np.array([(p.x, p.y, p.z) for p in res.pose_world_landmarks.landmark],
                             dtype=float)
        return PoseResult(pixels, arr[:, 2], world, w, h)

    def close(self):
        for graph in self._graphs.values():
            graph.close()
        self._graphs = {}
        self._pose = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _connections():
    import mediapipe as mp
    return sorted(tuple(c) for c in mp.solutions.pose.POSE_CONNECTIONS)


_CONNECTIONS = None


def draw_skeleton(bgr, result, min_visibility=0.5, tracked=True, text=None, copy=True):
    """A copy of the frame with the skeleton drawn; arm landmarks stand out.

    ``tracked`` False draws the skeleton grey (landmarks seen, but not all arm joints).
    ``copy`` False draws into ``bgr`` itself (a frame the caller made for drawing).
    """
    global _CONNECTIONS
    out = bgr.copy() if copy else bgr
    if result is not None:
        if _CONNECTIONS is None:
            _CONNECTIONS = _connections()
        scale = max(1, round(out.shape[1] / 640))
        # Whole arrays at once: a numpy call per landmark cost more than the drawing (the
        # node's feed draws ten times a second).
        pixels = np.asarray(result.pixels, dtype=float)
        finite = np.isfinite(pixels).all(axis=1)
        vis = ((result.visibility >= min_visibility) & finite).tolist()
        pts = [tuple(p) for p in np.where(finite[:, None], np.rint(pixels), 0).astype(int)
               .tolist()]
        line = (0, 220, 0) if tracked else (160, 160, 160)
        for a, b in _CONNECTIONS:
            if vis[a] and vis[b]:
                cv2.line(out, pts[a], pts[b], line, 2 * scale, cv2.LINE_AA)
        for i, p in enumerate(pts):
            if vis[i]:
                colour = (0, 0, 255) if i in REQUIRED_LANDMARKS else (255, 200, 0)
                cv2.circle(out, p, 3 * scale, colour, -1, cv2.LINE_AA)
    if text:
        cv2.putText(out, text, (10, 30), cv2.FONT_HERSHEY_SIMPLEX, 0.8, (0, 255, 255), 2,
                    cv2.LINE_AA)
    return out

