"""The skeletal model's rules about its camera, without ROS: which frames go through without
depth (the depth/world mode choice), when the camera counts as lost and back, which frames
are stale, when a person is found or lost, and the node's counts and timings.

The node (ros/skeletal_model.py) feeds these the monotonic times of its callbacks and
publishes the events they return; that keeps every rule testable in milliseconds.
"""
from collections import deque

import numpy as np

from .depth import intrinsics_from_matrix, scale_intrinsics

def resolve_intrinsics(width, height, camera_matrix, camera_size, own=None, own_size=None):
    """The intrinsics of a width x height frame, and where they came from.

    The camera's own (`own`: CameraInfo or the recording's) come first, scaled when they were
    given for another size (`own_size`); else the configured `camera_matrix` for `camera_size`
    (width, height), scaled likewise. Returns (Intrinsics, "camera" | "config" | "config
    scaled"); the node warns once on "config scaled". The node and `peppertrace offline`
    both resolve through here.
    """
    size = (width, height)
    if own is not None:
        if own_size and tuple(own_size) != size and all(own_size):
            return scale_intrinsics(own, tuple(own_size), size), "camera"
        return own, "camera"
    base = intrinsics_from_matrix(camera_matrix)
    if tuple(camera_size) != size:
        return scale_intrinsics(base, tuple(camera_size), size), "config scaled"
    return base, "config"


class DepthModeChooser:
    """Depth mode while aligned depth arrives; world mode (MediaPipe's own 3D) without it.

    A source that never sent depth is a plain video after a few frames; one whose depth
    stopped gets `wait_s` to come back before the mode changes. A new stream (or the same
    camera after a gap longer than `wait_s`) starts over, as at the start.
    """

    def __init__(self, wait_s):
        self.wait_s = wait_s
        self.first_color = None
        self.last_color = None
        self.last_depth = None
        self.colors_since_depth = 0
        self.mode = None

    def color(self, now):
        """A colour frame arrived at `now`; True when it goes through alone (world mode)."""
        wait = self.wait_s
        if self.first_color is None or now - self.last_color > wait:
            self.first_color = now
            self.colors_since_depth = 0
        self.last_color = now
        self.colors_since_depth += 1
        depth_fresh = self.last_depth is not None and now - self.last_depth < wait
        since = max(self.last_depth or 0.0, self.first_color)
        no_depth_yet = self.last_depth is None or self.last_depth < self.first_color
        waited = now - since >= wait or (no_depth_yet and self.colors_since_depth > 5)
        return not depth_fresh and waited

    def depth(self, now):
        self.last_depth = now
        self.colors_since_depth = 0

    def use(self, mode):
        """The mode of the frame being processed; True when it differs from the last one."""
        changed = mode != self.mode
        self.mode = mode
        return changed


ARM_WORDS = {"left_arm": "left arm", "right_arm": "right arm"}


class CameraWatch:
    """camera_lost / camera_ok once per change, stale frames, person_found / person_lost
    (any arm imitated / none), and per arm left_arm_found / left_arm_lost, right_arm_found /
    right_arm_lost.

    Events are (name, text, level) for the node to publish; None when nothing changed.
    """

    def __init__(self, timeout_s, color_topic):
        self.timeout_s = timeout_s
        self.color_topic = color_topic
        self.camera_ok = None
        self.person = None
        self.arms = {g: None for g in ARM_WORDS}

    def forget_person(self):
        """Whoever is in view next is news (a new demonstration, the camera back)."""
        self.person = None
        self.arms = {g: None for g in ARM_WORDS}

    def camera(self, ok):
        was = self.camera_ok
        if ok == was:
            return None
        self.camera_ok = ok
        if not ok:
            # Whoever is in view when the frames return is news for the statechart.
            self.forget_person()
            return ("camera_lost", f"camera lost: no images on {self.color_topic} for "
                                   f"{self.timeout_s} s", "WARN")
        if was is False:
            return ("camera_ok", "camera back: images arriving again", "INFO")
        return None

    def silent(self, last_color, now):
        """The camera's state from the last colour frame's time: None before any frame."""
        return None if last_color is None else now - last_color <= self.timeout_s

    def stale(self, arrived, now):
        """A frame from before the camera was declared lost (it waited behind a slow
        inference): a command from it would move the arms after the statechart said hold,
        and it must not declare the camera back."""
        return self.camera_ok is False and now - arrived > self.timeout_s

    def person_lost(self, pose_seen):
        if self.person is False:
            return None
        self.person = False
        why = "an arm or hip landmark is missing" if pose_seen else "nobody in view"
        return ("person_lost", f"person lost ({why}): holding the last command", "INFO")

    def person_found(self, arms=None):
        if self.person is True:
            return None
        self.person = True
        which = [ARM_WORDS[g] for g in ARM_WORDS if arms and arms.get(g)]
        return ("person_found", "person found: imitating" +
                (f" the {' and the '.join(which)}" if which else ""), "INFO")

    def arm_events(self, tracked, pose_seen):
        """Events for this frame's per-arm `tracked` flags ({"left_arm": bool, ...}): each
        arm's found/lost on a change, then person_found (the first arm) or person_lost (the
        last one gone), person_found before the arms' events and person_lost after them.
        `pose_seen`: MediaPipe found someone at all."""
        out = []
        for g, word in ARM_WORDS.items():
            now = bool(tracked.get(g))
            if self.arms[g] is now:
                continue
            first = self.arms[g] is None
            self.arms[g] = now
            if now:
                out.append((f"{g}_found", f"{word} found: imitating it", "INFO"))
            elif not first:
                out.append((f"{g}_lost", f"{word} lost (its shoulder, elbow or wrist is out "
                                         "of view): holding its last command", "INFO"))
        # The statechart's person_found comes first, its person_lost last.
        if any(tracked.get(g) for g in ARM_WORDS):
            event = self.person_found(tracked)
            return ([event] if event else []) + out
        event = self.person_lost(pose_seen)
        return out + ([event] if event else [])


class FrameStats:
    """What the node counts and times (stage times: core.stage_timing): its status topic and
    `make bench` read these."""

    def __init__(self):
        self.counts = {"received": 0, "processed": 0, "dropped": 0, "published": 0,
                       "untracked": 0, "bad_frames": 0, "stale": 0, "work_s": 0.0,
                       "inference_s": 0.0}
        self.reported = set()      # kinds of problem already reported (once each)
        self.bad_kinds = {}        # kind of bad frame -> how many
        self.stamps = deque(maxlen=30)      # camera stamps of the latest colour frames
        self.done_at = deque(maxlen=30)     # monotonic end times of the latest inferences
        self.latency = deque(maxlen=300)

    def first_time(self, kind):
        """True the first time `kind` is seen: report it then, never again."""
        if kind in self.reported:
            return False
        self.reported.add(kind)
        return True

    def bad_frame(self, kind):
        """Count a skipped frame of `kind`; True when it is the first of its kind."""
        self.counts["bad_frames"] += 1
        self.bad_kinds[kind] = self.bad_kinds.get(kind, 0) + 1
        return self.first_time(kind)

    def stamp(self, t):
        if t > 0:
            self.stamps.append(t)

    def frame_rate(self):
        """The camera's rate from its stamps (median gap), or None with fewer than three."""
        if len(self.stamps) < 3:
            return None
        d = np.diff(np.array(self.stamps))
        d = d[d > 0]
        return float(1.0 / np.median(d)) if len(d) else None

    def processing_rate(self, now, enabled):
        """Frames through the pipeline per second, over the latest ones (None while idle)."""
        done = list(self.done_at)
        if len(done) < 3 or not enabled or now - done[-1] > 1.0:
            return None
        return float((len(done) - 1) / (done[-1] - done[0])) if done[-1] > done[0] else None

    def latency_percentiles(self):
        if not self.latency:
            return None, None
        lat = np.array(self.latency)
        return float(np.percentile(lat, 50)), float(np.percentile(lat, 95))
