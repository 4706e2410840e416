"""The skeletal_model node's image feed: the latest processed frame with its skeleton drawn.

The worker hands every processed frame over (``offer``: a reference, no copy); the node's
main loop publishes the newest one at the feed's own rate (``publish``, ``feed_rate_hz``),
so drawing and encoding never delay inference and cost nothing without a viewer. The frame
is scaled down to ``feed_width`` first (a GUI shows it small): the resize makes the one copy
that drawing needs, and the skeleton is drawn, converted and encoded at that size (a
1280x720 frame at 640 px wide: a quarter of the pixels, a quarter of the bytes sent).
"""
import threading
import time

import cv2

from .images import bgr_message


class SkeletalFeed:
    def __init__(self, publisher, min_visibility, width=0, spent=None):
        self.pub = publisher
        self.min_visibility = min_visibility
        self.width = int(width)
        self.spent = spent          # called with each feed image's seconds (stage timing)
        self._lock = threading.Lock()
        self._latest = None
        self._seq = 0
        self._sent = 0

    def offer(self, img, order, pose, tracked, header):
        """The worker's newest frame (its pixels are not written to afterwards)."""
        with self._lock:
            self._latest = (img, order, pose, tracked, header)
            self._seq += 1

    def publish(self, enabled):
        """Draw and publish the newest frame not yet sent; nothing while idle or unwatched."""
        with self._lock:
            if self._latest is None or self._seq == self._sent:
                return
            img, order, pose, tracked, header = self._latest
            self._sent = self._seq
        if not enabled or self.pub.get_num_connections() == 0:
            return
        # CPU time of this thread, not wall time: the feed is off the worker's path, so what
        # it costs is the CPU it takes from inference (as the receive stage is measured);
        # wall time on a busy machine would count the time other threads held the core.
        t0 = time.thread_time()
        # The camera's header: a feed image and the command made from it share the stamp, so
        # a recording can show each command beside the frame it came from.
        self.pub.publish(bgr_message(self.draw(img, order, pose, tracked), header))
        if self.spent is not None:
            self.spent(time.thread_time() - t0)

    def draw(self, img, order, pose, tracked):
        """A new BGR image of the frame (scaled down to ``width``) with the skeleton drawn."""
        from peppertrace.io.pose import draw_skeleton
        h, w = img.shape[:2]
        if 0 < self.width < w:
            scale = self.width / w
            out = cv2.resize(img, (self.width, max(1, round(h * scale))),
                             interpolation=cv2.INTER_AREA)
            if pose is not None:
                pose = pose._replace(pixels=pose.pixels * scale, width=out.shape[1],
                                     height=out.shape[0])
        else:   # the one copy drawing needs
            out = img.copy() if order == "bgr" else cv2.cvtColor(img, cv2.COLOR_RGB2BGR)
            order = "bgr"
        if order == "rgb":
            cv2.cvtColor(out, cv2.COLOR_RGB2BGR, dst=out)
        return draw_skeleton(out, pose, self.min_visibility, tracked, copy=False)
