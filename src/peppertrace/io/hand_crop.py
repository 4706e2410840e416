"""MediaPipe's hand landmark model on a crop around each hand Pose found (the wrist-crop stage).

Full-frame MediaPipe Hands runs a palm detector on the whole image before its landmark model,
and on a whole person the hands are too small for it (about 30% of the hands Pose sees on the
Pose2Sim views). Pose has already found the hands (core.hand_crop: a square around each, turned
fingers-up), so this stage skips the palm detector: it cuts that square at the landmark model's
input size and runs only the landmark model, through MediaPipe's own `HandLandmarkCpu`
subgraph (mediapipe 0.10.21's legacy graph runtime, as io.pose uses for Pose; its
hand_landmark_{lite,full}.tflite ship in the wheel, so nothing is downloaded). The subgraph
gates on the model's hand-presence score: no hand in the crop, no landmarks.

`HandLandmarker.landmarks(rgb)` reads one hand image (any size: a square of its long side
around its centre), `HandCropStage.process(image, order, pose)` a frame's hands. With `every`
N > 1 each hand is read once in N frames, the two hands taking turns (the openness holds
between: core.hands.HandOpenness), so the cost per frame falls to about 2/N of a hand.
`make bench` (bench/hands.py) measures the share of hands found and the cost against Pose.
"""
import os
import time

import cv2
import numpy as np

from peppertrace.core.hand_crop import (CROP_SIDE, CROP_VARIANTS, HAND_GROUPS, crop_matrix,
                                        hand_square)

HAND_MODELS = {"lite": 0, "full": 1}
_GRAPH = """
input_stream: "image"
input_stream: "roi"
output_stream: "world_landmarks"
node {
  calculator: "HandLandmarkCpu"
  input_stream: "IMAGE:image"
  input_stream: "ROI:roi"
  input_side_packet: "MODEL_COMPLEXITY:complexity"
  output_stream: "WORLD_LANDMARKS:world_landmarks"
}
"""


class HandLandmarker:
    """MediaPipe's hand landmark model alone: an image of one hand -> its (21, 3) world
    landmarks (metres, MediaPipe Hands' order), or None when the model finds no hand."""

    def __init__(self, model="full"):
        if model not in HAND_MODELS:
            raise ValueError(f"unknown hand model {model!r}: use one of {', '.join(HAND_MODELS)}")
        import mediapipe as mp
        from google.protobuf import text_format
        from mediapipe.framework import calculator_pb2
        from mediapipe.python import packet_creator
        from mediapipe.python._framework_bindings import calculator_graph, resource_util
        # The subgraph finds its .tflite files under mediapipe/modules/ of the installed wheel.
        resource_util.set_resource_dir(os.path.dirname(os.path.dirname(mp.__file__)))
        config = text_format.Parse(_GRAPH, calculator_pb2.CalculatorGraphConfig())
        self._graph = calculator_graph.CalculatorGraph(graph_config=config)
        self._out = []
        self._graph.observe_output_stream("world_landmarks",
                                          lambda _name, packet: self._out.append(packet))
        self._graph.start_run(input_side_packets={
            "complexity": packet_creator.create_int(HAND_MODELS[model])})
        self._t = 0
        self.model = model

    def landmarks(self, rgb):
        """(21, 3) world landmarks of the hand in a uint8 RGB image, or None."""
        from mediapipe.framework.formats import rect_pb2
        from mediapipe.python import packet_creator, packet_getter
        from mediapipe.python._framework_bindings import image_frame
        if rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] != 3:
            raise ValueError(f"expected an RGB uint8 image (H, W, 3), got {rgb.dtype} {rgb.shape}")
        h, w = rgb.shape[:2]
        side = max(h, w)
        roi = rect_pb2.NormalizedRect(x_center=0.5, y_center=0.5, width=side / w,
                                      height=side / h, rotation=0.0)
        self._out.clear()
        t = self._t
        self._t += 1
        frame = packet_creator.create_image_frame(image_format=image_frame.ImageFormat.SRGB,
                                                  data=np.ascontiguousarray(rgb))
        self._graph.add_packet_to_input_stream("image", frame.at(t))
        self._graph.add_packet_to_input_stream("roi", packet_creator.create_proto(roi).at(t))
        self._graph.wait_until_idle()
        if not self._out:
            return None
        lm = packet_getter.get_proto(self._out[-1]).landmark
        return np.array([(p.x, p.y, p.z) for p in lm], dtype=float)

    def close(self):
        if self._graph is not None:
            self._graph.close()
            self._graph = None


class HandCropStage:
    """Per frame, each visible hand's MediaPipe landmarks from a crop around it.

    `process(image, order, pose)` -> {"left_hand": (21, 3) or None, "right_hand": ...}: None
    where the hand was not read this frame (not visible in Pose, not its turn, or no hand
    found in its crop). A hand missed is cut the next of core.hand_crop.CROP_VARIANTS' ways at
    its next read; a hand found keeps its way. `last_s`: seconds the last frame spent here;
    `read_s`: what one hand's read costs lately (None before the first); `counts`: hands read
    (tried) and found since the start.
    """

    READ_S_WEIGHT = 0.25   # of the newest read in `read_s`: a change of load shows in ~4
    RELAX = 0.1            # off `read_s` at each refusal (refused)

    def __init__(self, model="full", every=1, min_visibility=0.5, landmarker=None):
        self.every = max(1, int(every))
        self.min_visibility = float(min_visibility)
        self.landmarker = landmarker or HandLandmarker(model)
        self.frame = 0
        self.last_s = 0.0
        self.read_s = None
        self.counts = {"tried": 0, "found": 0}
        self.variant = dict.fromkeys(HAND_GROUPS, 0)

    def _due(self, i):
        # The two hands take turns, half a period apart.
        return (self.frame + i * (self.every // 2)) % self.every == 0

    def due_s(self):
        """What this frame's reads would cost (`read_s` for each hand whose turn it is): 0.0
        when it is no hand's turn, None when no read has been timed yet."""
        due = sum(self._due(i) for i in range(len(HAND_GROUPS)))
        if not due:
            return 0.0
        return None if self.read_s is None else due * self.read_s

    def process(self, image, order, pose):
        t0 = time.perf_counter()
        out = dict.fromkeys(HAND_GROUPS)
        if pose is not None:
            for i, group in enumerate(HAND_GROUPS):
                if not self._due(i):
                    continue
                square = hand_square(pose.pixels, pose.visibility, group, self.min_visibility,
                                     CROP_VARIANTS[self.variant[group]])
                if square is None:
                    continue
                t_read = time.perf_counter()
                crop = cv2.warpAffine(image, crop_matrix(square), (CROP_SIDE, CROP_SIDE),
                                      flags=cv2.WARP_INVERSE_MAP | cv2.INTER_LINEAR,
                                      borderMode=cv2.BORDER_CONSTANT)
                if order == "bgr":
                    crop = cv2.cvtColor(crop, cv2.COLOR_BGR2RGB)
                out[group] = self.landmarker.landmarks(crop)
                self._timed(time.perf_counter() - t_read)
                self.counts["tried"] += 1
                if out[group] is not None:
                    self.counts["found"] += 1
                else:
                    self.variant[group] = (self.variant[group] + 1) % len(CROP_VARIANTS)
        self.frame += 1
        self.last_s = time.perf_counter() - t0
        return out

    def _timed(self, seconds):
        w = self.READ_S_WEIGHT
        self.read_s = seconds if self.read_s is None else (1 - w) * self.read_s + w * seconds

    def refused(self):
        """The live gate refused this frame's reads: the cost is relaxed as by a free read.
        Only a read times it again, so one slow read (or a busy minute) must not keep the
        estimate, and with it every read, out for good; a too-low estimate costs one read."""
        if self.read_s is not None:
            self.read_s *= 1 - self.RELAX

    def reset(self):
        self.frame = 0
        self.variant = dict.fromkeys(HAND_GROUPS, 0)

    def close(self):
        self.landmarker.close()
