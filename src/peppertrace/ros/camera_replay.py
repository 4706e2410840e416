"""The player's replay of a camera recording (a RealSense .bag) on the camera topics, and its
guard: no live camera may publish there (two sources of frames would interleave)."""
import time
import xmlrpc.client

import rospy

from peppertrace.core.interfaces import InterfaceError
from peppertrace.ros.data_logger import _master_call


def check_no_live_camera(color_topic):
    """Raise InterfaceError naming the node when another live node publishes ``color_topic``."""
    try:
        publishers = dict(_master_call("getSystemState")[0])
    except Exception:  # noqa: BLE001 -- no answer from the master: nothing to compare
        return
    others = [n for n in publishers.get(color_topic, [])
              if n != rospy.get_name() and _alive(n)]
    if others:
        raise InterfaceError(f"{', '.join(others)} already publishes {color_topic}: a camera "
                             "recording would mix with its frames; stop that camera, or "
                             "launch with video:=<recording> instead")


class _Timeout(xmlrpc.client.Transport):
    def make_connection(self, host):
        conn = super().make_connection(host)
        conn.timeout = 2.0
        return conn


def _alive(node):
    """Whether a node the master lists answers (a killed camera stays registered)."""
    try:
        with xmlrpc.client.ServerProxy(_master_call("lookupNode", node),
                                       transport=_Timeout()) as proxy:
            return proxy.getPid(rospy.get_name())[0] == 1
    except Exception:  # noqa: BLE001 -- no answer of any kind: not a live camera
        return False


def play_camera_recording(path, roles, stopped, wait_for_subscribers, say):
    """Publish the recording's frames on the camera roles' topics at their pace (until
    ``stopped()``), as the video driver does; returns the frames played."""
    from peppertrace.ros.camera_publisher import CameraPublisher
    from peppertrace.ros.realsense_bag import open_recording
    from peppertrace.ros.video_driver import play, publish_frame
    with open_recording(path) as source:
        camera = CameraPublisher(roles["color"], roles["depth"], roles["color_info"])
        say(f"playing the camera recording {source.describe()} on {roles['color']}")
        pubs = {"color": camera.color, "depth": camera.depth, "info": camera.info}
        try:
            wait_for_subscribers(pubs)
            return play(source, lambda f: publish_frame(camera, f), stop=stopped)
        finally:
            let_queued_messages_out(pubs.values())
            for pub in pubs.values():
                pub.unregister()


def let_queued_messages_out(publishers, timeout_s=1.0, grace_s=0.05):
    """Wait (up to ``timeout_s``) until rospy's send queues of ``publishers`` are empty.

    Unregistering a publisher closes its connections with whatever their sending threads
    have not written yet: a replay's last frame (its colour image, published last) was lost
    on a loaded machine. rospy has no flush; its QueuedConnection keeps the unsent messages
    in ``_queue``, and ``grace_s`` covers the write its thread has just taken from there.
    """
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        queued = [c for pub in publishers for c in getattr(pub.impl, "connections", [])
                  if getattr(c, "_queue", None)]
        if not queued:
            break
        time.sleep(0.01)
    time.sleep(grace_s)
