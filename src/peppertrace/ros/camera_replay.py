"""The player's replay of a camera recording (a RealSense .bag) on the camera topics, and its
guard: no live camera may publish there (two sources of frames would interleave)."""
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


def play_camera_recording(path, camera, stopped, wait_for_subscribers, say):
    """Publish the recording's frames through ``camera`` (a CameraPublisher on the camera
    roles' topics) at their pace (until ``stopped()``), as the video driver does; returns the
    frames played.

    The caller keeps ``camera`` for its next replay rather than unregistering it here: rospy
    drops what a publisher's sending thread has not written yet when it is unregistered, and
    a replay's last colour image (published last) was lost that way on a loaded machine.
    """
    from peppertrace.ros.realsense_bag import open_recording
    from peppertrace.ros.video_driver import play, publish_frame
    with open_recording(path) as source:
        say(f"playing the camera recording {source.describe()} on {camera.color.resolved_name}")
        wait_for_subscribers(camera.publishers)
        return play(source, lambda f: publish_frame(camera, f), stop=stopped)
