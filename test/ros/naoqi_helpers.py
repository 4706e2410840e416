"""Shared by the naoqi robot handler's tests (test_naoqi_robot, test_naoqi_head_hands): the
handler's config, /joint_states as heard, a command JointTrajectory, and a wait for the
handler to subscribe (what it posts: helpers.Posted)."""
import threading
import time

CFG = {"naoqi": {"connect_timeout_s": 2.0, "call_timeout_s": 5.0, "lost_timeout_s": 1.0}}


class States:
    """/joint_states as heard: `wait(predicate)` for the latest to satisfy it."""

    def __init__(self, rospy):
        from sensor_msgs.msg import JointState
        self.lock = threading.Lock()
        self.msgs = []
        self.sub = rospy.Subscriber("/joint_states", JointState, self.on, queue_size=100)

    def on(self, msg):
        with self.lock:
            self.msgs.append((time.monotonic(), dict(zip(msg.name, msg.position))))

    def wait(self, predicate, timeout=10.0, what="a /joint_states message"):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.lock:
                if self.msgs and predicate(self.msgs[-1][1]):
                    return self.msgs[-1][1]
            time.sleep(0.02)
        raise AssertionError(f"no {what}; last: {self.msgs[-1][1] if self.msgs else None}")


def trajectory(names, points):
    import rospy
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
    return JointTrajectory(joint_names=list(names), points=[
        JointTrajectoryPoint(positions=list(p), time_from_start=rospy.Duration.from_sec(t))
        for p, t in points])


def wait_subscribed(pub, timeout=10.0):
    deadline = time.monotonic() + timeout
    while pub.get_num_connections() == 0:
        assert time.monotonic() < deadline, "the handler never subscribed to the arm commands"
        time.sleep(0.05)
