"""Sample traffic for the GUI: a waving gesture as commanded and measured angles.

`python -m peppertrace.bench.gui_feed --duration 20` publishes /peppertrace/joint_angles at
30 Hz (every imitated joint), the head's and hands' controller commands (JointTrajectory, as the skeletal model sends
them) at the same rate, /joint_states at 50 Hz (every joint, a 0.15 s lag behind the commands,
like a real robot) and the skeletal model's feed at 15 fps (360x640 bgr8, the demo's portrait
frames: a moving test pattern), for the GUI benchmark. The left elbow straightens to its limit
now and then, so the limit highlight shows. `--arms-only`: no head or hand commands.
"""
import argparse
import sys
import time

import numpy as np

from peppertrace.core.pepper import ARM_JOINTS, JOINT_GROUPS, OTHER_JOINTS_AT_REST
from peppertrace.core.synthetic import gesture
from peppertrace.core import topics

PARTS = ("head", "left_hand", "right_hand")
PART_JOINTS = tuple(j for p in PARTS for j in JOINT_GROUPS[p][0])


def part_angles(t):
    """The head turning and nodding a little, the hands opening and closing: name -> rad."""
    return {"HeadYaw": 0.4 * np.sin(0.7 * t), "HeadPitch": -0.2 + 0.1 * np.sin(0.9 * t),
            "LHand": 0.5 + 0.3 * np.sin(1.1 * t), "RHand": 0.5 + 0.3 * np.cos(1.1 * t)}


def _feed_frames(width, height, count=15):
    """Feed messages to cycle through: a bar that moves, so every frame differs."""
    from sensor_msgs.msg import Image
    out = []
    for i in range(count):
        img = np.full((height, width, 3), 40, np.uint8)
        y = (i * height) // count
        img[y:y + height // 10, :, 1] = 200
        out.append(Image(height=height, width=width, encoding="bgr8", is_bigendian=0,
                         step=3 * width, data=img.tobytes()))
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="seconds (0: forever)")
    parser.add_argument("--angles-hz", type=float, default=30.0)
    parser.add_argument("--states-hz", type=float, default=50.0)
    parser.add_argument("--feed-hz", type=float, default=15.0, help="0: no feed images")
    parser.add_argument("--feed-size", default="360x640", help="WIDTHxHEIGHT")
    parser.add_argument("--feed-topic", default=topics.SKELETON_FEED)
    parser.add_argument("--arms-only", action="store_true",
                        help="no head or hand commands (the head and hands stay at rest)")
    parser.add_argument("--angles-topic", default=topics.JOINT_ANGLES)
    parser.add_argument("--states-topic", default=topics.JOINT_STATES)
    args = parser.parse_args(argv)

    import rospy
    from sensor_msgs.msg import Image, JointState
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    rospy.init_node("gui_feed", anonymous=True, disable_signals=True)
    cmd_pub = rospy.Publisher(args.angles_topic, JointState, queue_size=10)
    meas_pub = rospy.Publisher(args.states_topic, JointState, queue_size=10)
    feed_pub = rospy.Publisher(args.feed_topic, Image, queue_size=1)
    part_pubs = [] if args.arms_only else [
        (JOINT_GROUPS[p][0], rospy.Publisher(JOINT_GROUPS[p][1], JointTrajectory, queue_size=10))
        for p in PARTS]
    frames = _feed_frames(*(int(v) for v in args.feed_size.split("x")))
    never = float("inf")
    others = list(OTHER_JOINTS_AT_REST)
    rng = np.random.default_rng(0)
    start = time.monotonic()
    next_cmd = next_meas = next_feed = start
    if not args.feed_hz:
        next_feed = never
    n_feed = 0
    while not rospy.is_shutdown():
        now = time.monotonic()
        t = now - start
        if args.duration and t > args.duration:
            break
        if now >= next_cmd:
            next_cmd += 1.0 / args.angles_hz
            parts = part_angles(t)
            # The skeletal model's angles message carries every imitated joint.
            names = ARM_JOINTS + (() if args.arms_only else PART_JOINTS)
            cmd_pub.publish(JointState(name=list(names), position=gesture(t).tolist()
                                       + [parts[j] for j in names[len(ARM_JOINTS):]]))
            for joints, pub in part_pubs:
                point = JointTrajectoryPoint(positions=[parts[j] for j in joints],
                                             time_from_start=rospy.Duration(0.1))
                pub.publish(JointTrajectory(joint_names=list(joints), points=[point]))
        if now >= next_meas:
            next_meas += 1.0 / args.states_hz
            lagged = max(0.0, t - 0.15)
            q = gesture(lagged) + rng.normal(0.0, 0.01, len(ARM_JOINTS))
            rest = dict(OTHER_JOINTS_AT_REST)
            if part_pubs:
                rest.update(part_angles(lagged))
            msg = JointState(name=others + list(ARM_JOINTS),
                             position=[rest[j] for j in others] + q.tolist())
            msg.header.stamp = rospy.Time.now()
            meas_pub.publish(msg)
        if now >= next_feed:
            next_feed += 1.0 / args.feed_hz
            msg = frames[n_feed % len(frames)]
            msg.header.stamp = rospy.Time.now()
            feed_pub.publish(msg)
            n_feed += 1
        time.sleep(max(0.0, min(next_cmd, next_meas, next_feed) - time.monotonic()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
