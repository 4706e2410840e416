"""A node that does pepper_sim's ROS work and nothing else, for `bench stack`: the floor under
the simulator's CPU share.

It subscribes to the five controller topics as pepper_sim does (the same message class and
queue) with callbacks that do nothing, and publishes one fixed JointState of pepper_sim's
joints at its rate the way pepper_sim does (one synchronous publisher, one sleep a tick). What
pepper_sim uses above this node is the simulation; the rest is rospy's (its threads,
sockets and wake-ups) and would stay with any Python node on these topics.

    python -m peppertrace.bench.ros_floor __name:=ros_floor
"""
import sys
import time

from peppertrace.core.robot_config import pepper_sim_config


def main(argv=None):
    import rospy

    from peppertrace.ros.pepper_sim import TOPIC_KEYS, synchronous_publisher
    from peppertrace.ros.sim_wire import FixedNamesJointState, TrajectoryCommand
    from peppertrace.core.pepper import OTHER_JOINTS_AT_REST
    from peppertrace.core.sim_controller import JOINTS, START
    from sensor_msgs.msg import JointState

    rospy.init_node("ros_floor", argv=sys.argv if argv is None else argv)
    cfg = pepper_sim_config({}, where="ros_floor")
    subs = [rospy.Subscriber(cfg[key], TrajectoryCommand, lambda _msg: None, queue_size=20)
            for key in TOPIC_KEYS.values()]
    names = list(JOINTS) + [n for n in OTHER_JOINTS_AT_REST if n not in JOINTS]
    msg = FixedNamesJointState(names)
    msg.position = [START.get(n, OTHER_JOINTS_AT_REST.get(n, 0.0)) for n in names]
    msg.velocity = [0.0] * len(names)
    pub = synchronous_publisher(cfg["joint_states_topic"], JointState)
    period = 1.0 / cfg["rate_hz"]
    due = time.monotonic()
    while not rospy.is_shutdown():
        now = time.time()
        msg.header.stamp.secs = int(now)
        msg.header.stamp.nsecs = int((now - int(now)) * 1e9)
        pub.publish(msg)
        due = max(due + period, time.monotonic() - period)
        time.sleep(max(0.0, due - time.monotonic()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
