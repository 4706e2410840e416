"""Small ROS-side helpers of the replay (ros/player.py): waiting for subscribers, reading a
recorded trajectory's first pose."""
import math
import time


def wait_for_subscribers(pubs, connect_wait_s, stop):
    """Give subscribers that exist now the time to connect (as `rosbag play` waits).

    `pubs` {key: rospy.Publisher}; `stop` a threading.Event that ends the wait early.
    """
    deadline = time.monotonic() + connect_wait_s
    try:
        _, subscribers, _ = _system_state()
    except Exception:  # noqa: BLE001 -- no answer: fall back to a plain short wait
        stop.wait(0.2)
        return
    subscribers = dict(subscribers)
    for pub in pubs.values():
        want = len(subscribers.get(pub.resolved_name, []))
        while pub.get_num_connections() < want and time.monotonic() < deadline:
            if stop.wait(0.01):
                return


def trajectory_first(msg, joints):
    """The first point of a JointTrajectory as the positions of `joints`, or None when it
    lacks one of them or holds a non-finite value."""
    index = {n: i for i, n in enumerate(msg.joint_names)}
    if not msg.points or not all(j in index for j in joints):
        return None
    positions = msg.points[0].positions
    if len(positions) < len(msg.joint_names):
        return None
    q = [positions[index[j]] for j in joints]
    return q if all(math.isfinite(v) for v in q) else None


def _system_state():
    from peppertrace.ros.data_logger import _master_call
    return _master_call("getSystemState")
