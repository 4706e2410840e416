"""The skeletal_model node's image feed: the latest processed frame with its skeleton drawn.

The worker hands every processed frame over (``offer``: a reference, no copy); the node's
main loop publishes the newest one at the feed's own rate (``publish``), so drawing and
encoding never delay inference and cost nothing without a viewer.
"""
import threading

import cv2

from .images import bgr_message


class SkeletalFeed:
    def __init__(self, publisher, min_visibility):
        self.pub = publisher
        self.min_visibility = min_visibility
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
        from peppertrace.io.pose import draw_skeleton
        with self._lock:
            if self._latest is None or self._seq == self._sent:
                return
            img, order, pose, tracked, header = self._latest
            self._sent = self._seq
        if not enabled or self.pub.get_num_connections() == 0:
            return
        # Only here, at the feed's rate and only with a viewer, is the frame copied for drawing.
        if order == "bgr":
            bgr = draw_skeleton(img, pose, self.min_visibility, tracked)
        else:
            bgr = draw_skeleton(cv2.cvtColor(img, cv2.COLOR_RGB2BGR), pose,
                                self.min_visibility, tracked, copy=False)
        # The camera's header: a feed image and the command made from it share the stamp, so
        # a recording can show each command beside the frame it came from.
        self.pub.publish(bgr_message(bgr, header))
