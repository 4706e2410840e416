"""pepper_sim's wire classes (ros/sim_wire.py) on real topics of a real master: a
TrajectoryCommand subscriber reads what genpy reads, refuses other types at the handshake, and
FixedNamesJointState writes genpy's bytes."""
import io
import math
import signal
import subprocess
import threading
import time

import pytest

from helpers import wait_until

pytestmark = pytest.mark.ros


def _trajectories(rospy):
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
    out = []
    # The shapes the sim meets: a live command (one point, no stamp), a stamped multi-point
    # replay with velocities, accelerations and efforts, an empty stop, a frame_id, odd names.
    live = JointTrajectory(joint_names=["LHand"], points=[JointTrajectoryPoint(
        positions=[0.25], time_from_start=rospy.Duration.from_sec(1 / 30))])
    replay = JointTrajectory(joint_names=["HeadYaw", "HeadPitch"])
    replay.header.stamp = rospy.Time(1_797_000_000, 123_456_789)
    replay.header.frame_id = "torso"
    for k in range(4):
        replay.points.append(JointTrajectoryPoint(
            positions=[0.1 * k, -0.05 * k], velocities=[0.5, -0.25], accelerations=[1.0, 2.0],
            effort=[0.0, 3.5, 7.0], time_from_start=rospy.Duration(k, 250_000_000 * k)))
    stop = JointTrajectory(joint_names=[])
    odd = JointTrajectory(joint_names=["RShoulderPitch", "Épaule"], points=[JointTrajectoryPoint(
        positions=[math.pi, -1e-300], time_from_start=rospy.Duration(0, 1))])
    out += [live, replay, stop, odd]
    return out


def _genpy_view(msg):
    return (msg.header.stamp.to_sec(), list(msg.joint_names),
            [(p.time_from_start.to_sec(), tuple(p.positions)) for p in msg.points])


def test_trajectory_command_reads_what_genpy_reads_on_a_real_topic(rospy_node):
    rospy = rospy_node
    from trajectory_msgs.msg import JointTrajectory
    from peppertrace.ros.sim_wire import TrajectoryCommand
    topic = "/test_sim_wire/command"
    got, lock = [], threading.Lock()

    def on(msg):
        with lock:
            got.append((msg.stamp, msg.joint_names, msg.timed_points))
    sub = rospy.Subscriber(topic, TrajectoryCommand, on, queue_size=20)
    pub = rospy.Publisher(topic, JointTrajectory, queue_size=20)
    try:
        wait_until(lambda: pub.get_num_connections() > 0, 10, "the subscriber's connection")
        sent = _trajectories(rospy)
        for msg in sent:
            pub.publish(msg)
        wait_until(lambda: len(got) >= len(sent), 10, "every trajectory")
        assert got == [_genpy_view(m) for m in sent]
    finally:
        sub.unregister()
        pub.unregister()


def test_another_message_type_never_reaches_a_trajectory_command_subscriber(rospy_node, roscore):
    rospy = rospy_node
    import rosgraph
    from trajectory_msgs.msg import JointTrajectory
    from peppertrace.ros.sim_wire import TrajectoryCommand
    topic = "/test_sim_wire/mistyped"
    got = []
    sub = rospy.Subscriber(topic, TrajectoryCommand, got.append, queue_size=20)
    right = rospy.Publisher(topic, JointTrajectory, queue_size=20)
    # A MultiDOFJointTrajectory without points has a JointTrajectory's bytes: only the
    # handshake's type check keeps its joint name out.
    intruder = subprocess.Popen(
        ["rostopic", "pub", "-r", "20", topic, "trajectory_msgs/MultiDOFJointTrajectory",
         "{joint_names: [Intruder]}"], env=roscore, stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL, start_new_session=True)
    master = rosgraph.Master("/test_sim_wire")
    try:
        wait_until(lambda: len(dict(master.getSystemState()[0]).get(topic, ())) == 2, 20,
                   "both publishers at the master")
        wait_until(lambda: right.get_num_connections() > 0, 10, "the right type's connection")
        for _ in range(10):   # over a second: the intruder, at 20 Hz, had its chances
            right.publish(_trajectories(rospy)[0])
            time.sleep(0.1)
        wait_until(lambda: len(got) >= 10, 10, "the ten trajectories")
        assert [m.joint_names for m in got] == [["LHand"]] * 10
    finally:
        intruder.send_signal(signal.SIGINT)
        intruder.wait(10)
        sub.unregister()
        right.unregister()


def test_truncated_trajectory_bytes_raise_genpy_s_error(rospy_node):
    import genpy
    from peppertrace.ros.sim_wire import TrajectoryCommand
    msg = _trajectories(rospy_node)[1]
    buf = io.BytesIO()
    msg.serialize(buf)
    data = buf.getvalue()
    assert TrajectoryCommand().deserialize(data).joint_names == ["HeadYaw", "HeadPitch"]
    for cut in (3, 20, len(data) - 9):
        with pytest.raises(genpy.DeserializationError):
            TrajectoryCommand().deserialize(data[:cut])


def test_fixed_names_joint_state_writes_genpy_s_bytes_and_reads_back(rospy_node):
    rospy = rospy_node
    from sensor_msgs.msg import JointState
    from peppertrace.ros.sim_wire import FixedNamesJointState
    names = ["HeadYaw", "LHand", "Épaule"]
    fast, plain = FixedNamesJointState(names), JointState(name=list(names))
    for step, msg in enumerate((fast, plain) * 2):
        msg.header.seq = 41 + step // 2
        msg.header.stamp = rospy.Time(12, 345 + step // 2)
        msg.header.frame_id = "torso" if step < 2 else ""
        msg.position = [0.5, -1.25, 1e-9 * (step // 2)]
        msg.velocity = [0.0, 2.0, -3.0] if step < 2 else []
        msg.effort = [1.0] if step < 2 else []
        if step % 2:
            a, b = io.BytesIO(), io.BytesIO()
            fast.serialize(a)
            plain.serialize(b)
            assert a.getvalue() == b.getvalue()
            back = JointState().deserialize(a.getvalue())
            assert back.name == names and list(back.position) == plain.position
    fast.name = ["LHand"]   # a new list is packed anew
    fast.position, fast.velocity, fast.effort = [0.5], [], []
    a = io.BytesIO()
    fast.serialize(a)
    assert JointState().deserialize(a.getvalue()).name == ["LHand"]
