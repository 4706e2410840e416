"""Sample data for the window, made by the real parts: for the screenshot and its tests.

- state and log lines: the real statechart (`DemonstrationModel`) with the in-memory
  components, driven to Connected / Demonstrating (Tracking) / Recording;
- the demo library: real bags written with rosbag and listed by the recorder's own
  `RosRecordingsLibrary` (the /peppertrace/demos format);
- the camera feed: real MediaPipe Pose on a real photo, drawn like the skeletal model does;
- the joint angles: the benchmark's waving gesture, measured 0.15 s behind the commands.

`OfflineBridge` is the window's bridge without a master (same signals and buffers), so
`python -m peppertrace.apps.screenshot` needs no roscore.
"""
import json
import os
import time
from pathlib import Path

import numpy as np

from peppertrace.core.synthetic import gesture
from peppertrace.core.pepper import ARM_JOINTS
from peppertrace.gui.bridge import Bridge

PHOTO = Path("/usr/share/doc/opencv-doc/examples/data/messi5.jpg")
LAG_S = 0.15

# The session the screenshot shows: connect, demonstrate, a person found, record.
SESSION = [("connect", {"ip": "sim", "port": 9559}), ("list_demos", {}),
           ("start_demonstrate", {}), ("person_found", {}),
           ("record", {"selection": ["estimated_angles", "measured_angles"]}),
           ("start_record", {"name": "wave_hello"})]


def chart_session(steps=SESSION, camera="ok", earlier_recordings=2):
    """(state JSON text, log lines) of the real chart after `steps` (trigger, kwargs).

    `camera` is the recorder's "camera" key ("ok" / "no frames"; None leaves it out);
    `earlier_recordings` numbers the new recording after those (as write_demo_bags has).
    """
    from peppertrace.core.demonstration import DemonstrationModel
    from peppertrace.paths import demonstration_chart
    from peppertrace.core.memory import (MemoryDisplay, MemoryLibrary, MemoryLogger,
                                         MemoryPlayer, MemoryRobot, MemorySkeletalModel)

    display = MemoryDisplay()
    logger = MemoryLogger()
    logger.recordings = [[f"earlier_{k}.bag"] for k in range(earlier_recordings)]
    chart = DemonstrationModel.start(MemoryRobot(), logger, MemoryPlayer(),
                                     MemorySkeletalModel(), display,
                                     library=MemoryLibrary({"wave_hello": [], "point_left": []}),
                                     path=demonstration_chart())
    for trigger, kwargs in steps:
        chart.fire(trigger, **kwargs)
        chart.drain()
    snapshot = chart.snapshot()
    if camera is not None:
        snapshot["camera"] = camera
    lines = [f"[{level}] [{component}] {text}" for level, component, text in display.messages]
    return json.dumps(snapshot, sort_keys=True), lines


def write_demo_bags(data_dir, start=1736154720.0):
    """A small library under `data_dir`: two demos, their arm and joint-state bags, and the
    recording now being written; returns the /peppertrace/demos JSON the recorder sends."""
    import rosbag
    import rospy
    from sensor_msgs.msg import JointState
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    from peppertrace.core.pepper import LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS
    from peppertrace.core.recordings import bag_paths
    from peppertrace.core.record_topics import DEFAULT_TOPICS, KINDS
    from peppertrace.ros.recordings import RosRecordingsLibrary

    topics = [DEFAULT_TOPICS[r] for k in ("estimated_angles", "measured_angles")
              for r in KINDS[k]]
    # The arm command topics hold what the skeletal model publishes: JointTrajectory.
    arms = {DEFAULT_TOPICS["left_arm_command"]: (LEFT_ARM_JOINTS, slice(0, 5)),
            DEFAULT_TOPICS["right_arm_command"]: (RIGHT_ARM_JOINTS, slice(5, 10))}
    root = Path(data_dir)
    t0 = start
    for demo, index, seconds in (("point_left", 1, 8.4), ("wave_hello", 1, 12.5),
                                 ("wave_hello", 2, 75.2)):
        directory = root / demo
        directory.mkdir(parents=True, exist_ok=True)
        for path, topic in zip(bag_paths(directory, index, topics), topics):
            with rosbag.Bag(str(path), "w") as bag:
                for k in range(int(seconds * 5) + 1):
                    t = rospy.Time.from_sec(t0 + k * 0.2)
                    q = gesture(k * 0.2)
                    if topic in arms:
                        names, part = arms[topic]
                        point = JointTrajectoryPoint(positions=q[part].tolist(),
                                                     time_from_start=rospy.Duration(0.2))
                        msg = JointTrajectory(joint_names=list(names), points=[point])
                    else:
                        msg = JointState(name=list(ARM_JOINTS), position=q.tolist())
                    bag.write(topic, msg, t)
        t0 += seconds + 300.0
    for path in bag_paths(root / "wave_hello", 3, topics):
        active = Path(str(path) + ".active")
        active.write_bytes(b"")
        os.utime(active, (t0, t0))
    return json.dumps(RosRecordingsLibrary(root).list(), sort_keys=True, default=str)


def feed_image(photo=PHOTO):
    """The photo with the skeleton MediaPipe finds drawn on it, as on /mediapipe/image_feed."""
    import cv2

    from peppertrace.io.pose import PoseEstimator, draw_skeleton

    img = cv2.imread(str(photo))
    if img is None:
        raise FileNotFoundError(f"{photo} missing: install Debian's opencv-doc "
                                "(scripts/setup.sh)")
    with PoseEstimator("full", static_image_mode=True) as pose:
        result = pose.process(img)
    if result is None:
        raise RuntimeError(f"MediaPipe found nobody in {photo}")
    return draw_skeleton(img, result)


def commanded(t):
    return gesture(t)


def measured(t):
    return gesture(max(0.0, t - LAG_S))


def parts(t):
    """HeadYaw, HeadPitch, LHand, RHand of the sample: the head turning and nodding a little
    toward the waving hand, which opens and closes."""
    return np.array([0.35 * np.sin(0.8 * t), -0.1 + 0.08 * np.sin(1.3 * t),
                     0.5 + 0.45 * np.sin(2.0 * t), 0.6])


# What the skeletal model reports: the filter and which parts are imitated (the right arm
# is out of view).
STATUS = json.dumps({"filter": "one_euro", "enabled": True,
                     "tracked": {"left_arm": True, "right_arm": False, "head": True,
                                 "left_hand": True, "right_hand": False}})


def fill_history(bridge, seconds, now=None):
    """`seconds` of commanded (30 Hz) and measured (50 Hz) angles ending now, at once."""
    now = time.monotonic() if now is None else now
    for rate, buffer, angles in ((30.0, bridge.commanded, commanded),
                                 (50.0, bridge.measured, measured),
                                 (30.0, bridge.parts_commanded, parts),
                                 (50.0, bridge.parts_measured,
                                  lambda t: parts(max(0.0, t - LAG_S)))):
        n = int(seconds * rate)
        for k in range(n + 1):
            t = seconds * k / n
            buffer.append(now - seconds + t, angles(t))


class OfflineBridge(Bridge):
    """RosBridge's signals and buffers without ROS; published commands are kept in `sent`."""

    def __init__(self, config, parent=None):
        super().__init__(config, parent)
        self.sent = []
        self.closed = False

    def publish(self, command):
        if self.closed:
            return False
        self.sent.append(command)
        self._notify_listeners(command)
        return True

    def has_subscribers(self):
        return not self.closed

    def put_frame(self, bgr):
        self.frame.put(np.ascontiguousarray(bgr))

    def close(self):
        self.closed = True
