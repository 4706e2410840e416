"""The naoqi robot handler against the simulated Pepper's NAOqi face, over real qi on loopback.

Every assertion about what reached the robot reads what the face really received
(its recorded ALMotion calls) or what it really did (its angles on /joint_states).
"""
import math
import os
import queue
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest
from helpers import Posted, roslaunch, stop, wait_until
from naoqi_helpers import CFG, States, trajectory, wait_subscribed

from peppertrace.core.command_rule import violations
from peppertrace.core.naoqi import NAOQI_CALLS
from peppertrace.core.pepper import ARM_JOINTS, JOINT_LIMITS, REST_POSTURE
from peppertrace.ros.naoqi_robot import NaoqiRobotHandler
from peppertrace.ros.robot import make_robot_handler

pytestmark = pytest.mark.ros
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LEFT = "/pepper_dcm/LeftArm_controller/command"
RIGHT = "/pepper_dcm/RightArm_controller/command"
LEFT_JOINTS = list(ARM_JOINTS[:5])
MOTION = ("setAngles", "angleInterpolation")


def publishers(rospy):
    from trajectory_msgs.msg import JointTrajectory
    pubs = {"left": rospy.Publisher(LEFT, JointTrajectory, queue_size=50),
            "right": rospy.Publisher(RIGHT, JointTrajectory, queue_size=50)}
    return pubs


def wait_calls(face, count, timeout=10.0):
    deadline = time.monotonic() + timeout
    while len(motion_calls(face)) < count:
        assert time.monotonic() < deadline, (f"the face received {len(motion_calls(face))} "
                                             f"motion calls, not {count}")
        time.sleep(0.02)
    return motion_calls(face)


def motion_calls(face):
    return [c for c in face.calls("ALMotion") if c[1] in MOTION]


def check_safe(calls, speed_fraction=1.0):
    """What the face received obeys the one rule: finite, in the joint and collision limits,
    each trajectory's speed within `speed_fraction`, setAngles' fraction within it too."""
    for _, method, args in calls:
        names = args[0]
        if method == "setAngles":
            assert 0 < args[2] <= speed_fraction
            points = [(args[1], 1.0)]
        else:
            lists, times = args[1], args[2]
            assert all(ts == times[0] for ts in times)
            points = [([values[k] for values in lists], t) for k, t in enumerate(times[0])]
        found = violations(names, points, speed_fraction)
        assert not found, [str(v) for v in found]


@pytest.fixture
def connected(roscore, rospy_node, naoqi_face):
    face = naoqi_face(awake=False, stiffness=0.0, life="solitary", awareness=True)
    posted = Posted()
    handler = NaoqiRobotHandler(CFG)
    handler.setup(posted)
    handler.connect("127.0.0.1", face.port)
    assert posted.next() == ("connected", {})
    pubs = publishers(rospy_node)
    for pub in pubs.values():
        wait_subscribed(pub)
    yield face, handler, posted, pubs
    handler.disconnect()


def test_connect_prepares_the_robot_and_publishes_its_angles(connected, rospy_node):
    face, handler, posted, _ = connected
    report = face.robot.report()
    assert report["life"] == "disabled" and report["awareness"] is False
    assert report["breath"] is False and report["idle_posture"] is False
    assert report["awake"] is True and report["arm_stiffness"] == [1.0] * 10
    states = States(rospy_node)
    # The arm moved by another NAOqi client shows on /joint_states: they come from the robot.
    import qi
    other = qi.Session()
    other.connect(face.url)
    other.service("ALMotion").setAngles("RShoulderPitch", 0.3, 0.5)
    seen = states.wait(lambda q: abs(q["RShoulderPitch"] - 0.3) < 1e-3, what="RShoulderPitch 0.3")
    assert set(ARM_JOINTS) <= set(seen)
    other.close()
    assert any(c[1] == "getAngles" and c[2][1] is True for c in face.calls("ALMotion"))
    for service, method, _ in face.calls():
        assert method in NAOQI_CALLS[service]


def test_a_streamed_sweep_moves_the_arm_within_the_rule(connected, rospy_node):
    face, handler, _, pubs = connected
    states = States(rospy_node)
    start = dict(REST_POSTURE)
    sweep = np.linspace(start["LShoulderPitch"], -0.5, 40)
    for value in sweep:
        pose = [value if n == "LShoulderPitch" else start[n] for n in LEFT_JOINTS]
        pubs["left"].publish(trajectory(LEFT_JOINTS, [(pose, 0.05)]))
        time.sleep(0.05)
    calls = wait_calls(face, 40)
    assert all(c[1] == "setAngles" for c in calls)
    check_safe(calls)
    states.wait(lambda q: abs(q["LShoulderPitch"] + 0.5) < 1e-3, what="the sweep's end")


def test_a_replayed_trajectory_is_one_angle_interpolation(connected, rospy_node):
    face, handler, _, pubs = connected
    states = States(rospy_node)
    right = list(ARM_JOINTS[5:])
    rest = [REST_POSTURE[n] for n in right]
    points = []
    for k in range(1, 6):
        pose = list(rest)
        pose[0] = rest[0] - 0.2 * k
        points.append((pose, 0.2 * k))
    # A point 3 rad away 10 ms later (a too-fast recording) and one beyond the roll limit.
    points.append(([rest[0] - 3.0] + rest[1:], 1.01))
    points.append(([rest[0] - 3.0, -2.5] + rest[2:], 1.5))
    pubs["right"].publish(trajectory(right, points))
    calls = wait_calls(face, 1)
    assert [c[1] for c in calls] == ["angleInterpolation"]
    names, angles, times, absolute = calls[0][2]
    assert names == right and absolute is True and len(times[0]) == len(points)
    check_safe(calls)
    assert angles[1][-1] == pytest.approx(JOINT_LIMITS["RShoulderRoll"][0])
    assert times[0][5] > 1.01   # re-timed, not sent at 300 rad/s
    states.wait(lambda q: abs(q["RShoulderRoll"] - JOINT_LIMITS["RShoulderRoll"][0]) < 1e-3,
                timeout=15, what="the trajectory's end")


def test_nan_and_out_of_limit_commands_never_reach_the_robot(connected):
    face, handler, _, pubs = connected
    rest = [REST_POSTURE[n] for n in LEFT_JOINTS]
    nan = list(rest)
    nan[1] = float("nan")
    inf = list(rest)
    inf[3] = float("inf")
    beyond = list(rest)
    beyond[0] = 9.0
    for bad in (nan, inf):
        pubs["left"].publish(trajectory(LEFT_JOINTS, [(bad, 0.5)]))
    pubs["left"].publish(trajectory(LEFT_JOINTS, [(rest, 0.2), (nan, 0.4)]))
    pubs["left"].publish(trajectory(LEFT_JOINTS, [(beyond, 1.0)]))
    calls = wait_calls(face, 1)   # messages of one topic arrive in order: the last one is here
    time.sleep(0.3)
    calls = motion_calls(face)
    assert len(calls) == 1 and handler.refused == 3
    check_safe(calls)
    assert calls[0][2][1][0] == pytest.approx(JOINT_LIMITS["LShoulderPitch"][1])


def test_disconnect_stops_forwarding_and_restores_the_robot(connected):
    face, handler, posted, pubs = connected
    rest = [REST_POSTURE[n] for n in LEFT_JOINTS]
    pubs["left"].publish(trajectory(LEFT_JOINTS, [(rest, 0.2)]))
    wait_calls(face, 1)
    handler.disconnect()
    after = len(face.calls())
    moved = list(rest)
    moved[0] = 0.0
    for _ in range(5):
        pubs["left"].publish(trajectory(LEFT_JOINTS, [(moved, 0.2)]))
        time.sleep(0.1)
    time.sleep(0.5)
    assert face.calls()[after:] == []
    report = face.robot.report()
    assert report["life"] == "solitary" and report["awareness"] is True
    assert report["breath"] is True and report["idle_posture"] is True
    assert report["awake"] is False and report["arm_stiffness"] == [0.0] * 10
    restore = [c[1] for c in face.calls() if c[1] in ("stopMove", "rest", "setState")]
    assert restore == ["setState", "stopMove", "rest", "setState"]   # prepare's, then restore's
    assert posted.q.empty() and not handler.is_alive()


def _face_process(*extra):
    proc = subprocess.Popen([sys.executable, "-m", "peppertrace.io.naoqi_face", "--port", "0",
                             *extra], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                            text=True, env=dict(os.environ, PYTHONPATH=os.path.join(REPO, "src")))
    for line in proc.stdout:
        if line.startswith("NAOqi face on "):
            return proc, int(line.strip().rsplit(":", 1)[1])
    raise AssertionError(f"the NAOqi face process ended with code {proc.wait()}")


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGSTOP], ids=["killed", "frozen"])
def test_naoqi_that_goes_away_is_a_lost_robot(roscore, rospy_node, sig):
    proc, port = _face_process()
    posted = Posted()
    handler = NaoqiRobotHandler(CFG)
    handler.setup(posted)
    try:
        handler.connect("127.0.0.1", port)
        assert posted.next() == ("connected", {})
        states = States(rospy_node)
        states.wait(lambda q: True)
        proc.send_signal(sig)
        t0 = time.monotonic()
        trigger, kwargs = posted.next()
        print(f"robot_lost {time.monotonic() - t0:.2f} s after {sig.name}: {kwargs['reason']}")
        assert trigger == "robot_lost" and "NAOqi" in kwargs["reason"]
        assert not handler.is_alive()
    finally:
        handler.disconnect()
        proc.kill()
        proc.wait()


def test_wrong_port_and_silent_address_are_refused(roscore, rospy_node):
    with socket.socket() as closed:
        closed.bind(("127.0.0.1", 0))
        free = closed.getsockname()[1]
    silent = socket.socket()   # accepts the connection, never speaks qi
    silent.bind(("127.0.0.1", 0))
    silent.listen(4)
    try:
        for port, words in ((free, "cannot connect to NAOqi"), (silent.getsockname()[1],
                                                                  "did not answer within 2 s")):
            posted = Posted()
            handler = make_robot_handler({"robot": "naoqi", **CFG})
            handler.setup(posted)
            handler.connect("127.0.0.1", port)      # returns at once: the recorder never waits
            trigger, kwargs = posted.next()
            assert trigger == "connection_failed" and words in kwargs["reason"], kwargs
            assert f"127.0.0.1:{port}" in kwargs["reason"] and not handler.is_alive()
            handler.disconnect()
    finally:
        silent.close()


def test_the_recorder_drives_a_naoqi_robot(roscore, rospy_node, naoqi_face, tmp_path):
    """roslaunch demonstration_recorder.launch robot:=naoqi + CONNECT,127.0.0.1,<port>."""
    from std_msgs.msg import String

    face = naoqi_face()
    states = []
    state_sub = rospy_node.Subscriber("/peppertrace/state", String, lambda m: states.append(m.data))
    commands = rospy_node.Publisher("/gui/commands", String, queue_size=10)
    proc = roslaunch(roscore, "demonstration_recorder.launch", "robot:=naoqi",
                     f"data_dir:={tmp_path}")
    try:
        wait_until(lambda: commands.get_num_connections() > 0 and states, 60, "the recorder")
        commands.publish(String(f"CONNECT,127.0.0.1,{face.port}"))
        wait_until(lambda: "Robot_Connected_Idle" in states[-1], 30, "Robot_Connected_Idle")
        joint_states = States(rospy_node)
        joint_states.wait(lambda q: True)
        pubs = publishers(rospy_node)
        wait_subscribed(pubs["left"])
        target = [REST_POSTURE[n] for n in LEFT_JOINTS]
        target[0] = 0.2
        pubs["left"].publish(trajectory(LEFT_JOINTS, [(target, 1.0)]))
        check_safe(wait_calls(face, 1))
        joint_states.wait(lambda q: abs(q["LShoulderPitch"] - 0.2) < 1e-3, what="the move")
        commands.publish(String("DISCONNECT"))
        wait_until(lambda: "Robot_Disconnected" in states[-1], 30, "Robot_Disconnected")
        wait_until(lambda: face.robot.report()["life"] == "solitary", 10, "the restore")
        report = face.robot.report()   # it was awake before CONNECT: it stays so, stiff
        assert report["awake"] is True and report["arm_stiffness"] == [1.0] * 10
    finally:
        state_sub.unregister()
        out = stop(proc)
    assert "Traceback" not in out, out[-3000:]


def test_a_real_replay_reaches_the_robot_through_naoqi(connected, rospy_node, tmp_path):
    """BagPlayer (lead-in from the robot's /joint_states, then the recording) -> ALMotion."""
    import rosbag
    from peppertrace.ros.player import BagPlayer

    face, handler, _, _ = connected
    rest = [REST_POSTURE[n] for n in LEFT_JOINTS]
    recorded = []
    for i in range(10):
        q = list(rest)
        q[0] = rest[0] - 0.8 - 0.01 * i
        recorded.append((LEFT, trajectory(LEFT_JOINTS, [(q, 0.05)]), 100.0 + 0.05 * i))
    last = list(rest)
    last[0], last[1] = rest[0] - 1.0, 3.0                 # the roll beyond its limit
    recorded.append((LEFT, trajectory(LEFT_JOINTS, [(recorded[-1][1].points[0].positions, 0.1),
                                                    (last, 0.5)]), 100.6))
    bag_path = tmp_path / "data" / "wave" / "demo_1_pepper_dcm_LeftArm_controller_command.bag"
    bag_path.parent.mkdir(parents=True)
    with rosbag.Bag(str(bag_path), "w") as bag:
        for topic, msg, t in recorded:
            bag.write(topic, msg, rospy_node.Time.from_sec(t))
    posted = queue.Queue()
    player = BagPlayer(tmp_path / "data", display=lambda *a: None, speed_fraction=0.5)
    player.setup(lambda trigger, **k: posted.put(trigger))
    states = States(rospy_node)
    rec = player.resolve("wave")
    deadline = time.monotonic() + 10
    while not player.current_pose():
        assert time.monotonic() < deadline, "the player never saw /joint_states from NAOqi"
        time.sleep(0.02)
    player.start(rec)
    assert posted.get(timeout=30) == "replay_finished"
    wait_until(lambda: any(c[1] == "angleInterpolation" for c in motion_calls(face)), 10,
               "the recording's timed trajectory at ALMotion")
    calls = motion_calls(face)
    assert len(calls) > len(recorded)                    # the lead-in, then every message
    check_safe(calls)
    assert calls[-1][1] == "angleInterpolation"
    final = [values[-1] for values in calls[-1][2][1]]
    assert final[1] <= JOINT_LIMITS["LShoulderRoll"][1] < last[1]
    states.wait(lambda q: all(abs(q[n] - v) < 1e-3 for n, v in zip(LEFT_JOINTS, final)),
                timeout=15, what="the replay's last pose on /joint_states")
