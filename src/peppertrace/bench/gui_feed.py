"""Sample traffic for the GUI: a waving gesture as commanded and measured angles.

`python -m peppertrace.bench.gui_feed --duration 20` publishes /peppertrace/joint_angles at
30 Hz and /joint_states at 50 Hz (a 0.15 s lag behind the commands, like a real arm), for the
GUI benchmark and the screenshot. The left elbow straightens to its limit now and then, so the
limit highlight shows.
"""
import argparse
import sys
import time

import numpy as np

from peppertrace.core.pepper import ARM_JOINTS, OTHER_JOINTS_AT_REST
from peppertrace.core.synthetic import gesture
from peppertrace.core import topics

def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="seconds (0: forever)")
    parser.add_argument("--angles-hz", type=float, default=30.0)
    parser.add_argument("--states-hz", type=float, default=50.0)
    parser.add_argument("--angles-topic", default=topics.JOINT_ANGLES)
    parser.add_argument("--states-topic", default=topics.JOINT_STATES)
    args = parser.parse_args(argv)

    import rospy
    from sensor_msgs.msg import JointState

    rospy.init_node("gui_feed", anonymous=True, disable_signals=True)
    cmd_pub = rospy.Publisher(args.angles_topic, JointState, queue_size=10)
    meas_pub = rospy.Publisher(args.states_topic, JointState, queue_size=10)
    others = list(OTHER_JOINTS_AT_REST)
    rng = np.random.default_rng(0)
    start = time.monotonic()
    next_cmd = next_meas = start
    while not rospy.is_shutdown():
        now = time.monotonic()
        t = now - start
        if args.duration and t > args.duration:
            break
        if now >= next_cmd:
            next_cmd += 1.0 / args.angles_hz
            cmd_pub.publish(JointState(name=list(ARM_JOINTS), position=gesture(t).tolist()))
        if now >= next_meas:
            next_meas += 1.0 / args.states_hz
            q = gesture(max(0.0, t - 0.15)) + rng.normal(0.0, 0.01, len(ARM_JOINTS))
            msg = JointState(name=others + list(ARM_JOINTS),
                             position=list(OTHER_JOINTS_AT_REST.values()) + q.tolist())
            msg.header.stamp = rospy.Time.now()
            meas_pub.publish(msg)
        time.sleep(max(0.0, min(next_cmd, next_meas) - time.monotonic()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
