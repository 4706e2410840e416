"""The skeletal model as a guarded service of the demonstration statechart.

Demonstrating's entry and exit call the skeletal model's std_srvs/SetBool service. The
guard "frames arrive" watches the color topic here, so it holds even when the skeletal
model node is not running yet; the model node's person events become triggers.
"""
import threading
import time

import rospy
from std_msgs.msg import String
from std_srvs.srv import SetBool

from peppertrace.core import interfaces
from peppertrace.core.interfaces import InterfaceError
from peppertrace.ros.image_receive import ArrivalRead, read_directly

EVENTS = {"person_found", "person_lost", "camera_lost", "camera_ok"}


class RosSkeletalModelSwitch(interfaces.SkeletalModelSwitch):
    def __init__(self, enable_service, color_topic, events_topic, frame_timeout_s=1.0,
                 call_timeout_s=3.0):
        self.enable_service = enable_service
        self.color_topic = color_topic
        self.events_topic = events_topic
        self.frame_timeout_s = frame_timeout_s
        self.call_timeout_s = call_timeout_s
        self._last_frame = None
        self._lock = threading.Lock()
        self._camera_ok = None
        self._subs = []
        self._timer = None

    def setup(self, post):
        super().setup(post)
        self._subs = [
            # Only the arrival counts: AnyMsg leaves the pixels undecoded (an Image would
            # build a 0.7 MB message 30 times a second in an otherwise idle node), and
            # ArrivalRead (taken on by _watch) reads them into one buffer used again.
            rospy.Subscriber(self.color_topic, rospy.AnyMsg, self._on_frame, queue_size=1,
                             buff_size=2 ** 24),
            rospy.Subscriber(self.events_topic, String, self._on_event, queue_size=10),
        ]
        self._timer = rospy.Timer(rospy.Duration(0.2), self._watch)

    def shutdown(self):
        if self._timer:
            self._timer.shutdown()
        for sub in self._subs:
            sub.unregister()

    def _on_frame(self, _msg):
        with self._lock:
            self._last_frame = time.monotonic()

    def _on_event(self, msg):
        if msg.data in EVENTS:
            self.post(msg.data)

    def _watch(self, _event):
        if self._subs:
            read_directly(self._subs[0], ArrivalRead)   # new camera connections
        ok = self.frames_arriving()
        if ok != self._camera_ok:
            if self._camera_ok is not None:
                self.post("camera_ok" if ok else "camera_lost")
            self._camera_ok = ok

    def frames_arriving(self):
        with self._lock:
            last = self._last_frame
        return last is not None and time.monotonic() - last < self.frame_timeout_s

    def _wait_for_events(self, timeout):
        """The node's person events are edges, each sent once: person_found from the first
        frame after enabling was lost when this subscription had not yet connected to the
        node (a demonstration started within a second of the node: the statechart then waited
        in PersonLost while the arms were imitated). Up to `timeout` s; the call goes on after
        it either way."""
        deadline = time.monotonic() + timeout
        while (len(self._subs) > 1 and self._subs[1].get_num_connections() == 0
               and time.monotonic() < deadline):
            time.sleep(0.02)

    def enable(self, on):
        try:
            rospy.wait_for_service(self.enable_service, timeout=self.call_timeout_s)
            if on:
                self._wait_for_events(self.call_timeout_s)
            answer = rospy.ServiceProxy(self.enable_service, SetBool)(on)
        except (rospy.ROSException, rospy.ServiceException) as exc:
            raise InterfaceError(
                f"the skeletal model does not answer on {self.enable_service} ({exc}): start it "
                "with roslaunch peppertrace skeletal_model.launch") from None
        if not answer.success:
            raise InterfaceError(f"the skeletal model refused: {answer.message}")
