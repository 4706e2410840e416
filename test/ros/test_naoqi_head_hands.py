"""The naoqi robot handler forwards the head and the hands (issue 16 item 2), over real qi on
loopback to the simulated Pepper's NAOqi face: what the face received obeys the one rule,
the head pitch table included; the hip and knee are never commanded."""
import math
import time

import pytest
from helpers import Posted
from naoqi_helpers import CFG, States, trajectory, wait_subscribed

from peppertrace.core import head_limits, topics
from peppertrace.core.command_rule import violations
from peppertrace.core.pepper import HEAD_JOINTS
from peppertrace.ros.naoqi_robot import NaoqiRobotHandler

pytestmark = pytest.mark.ros
MOTION = ("setAngles", "angleInterpolation")


def sent(face, joint):
    """[(method, names, points)] of the motion calls that named `joint`."""
    out = []
    for _, method, args in face.calls("ALMotion"):
        if method not in MOTION or joint not in args[0]:
            continue
        if method == "setAngles":
            out.append((method, args[0], [(args[1], 1.0)], args[2]))
        else:
            points = [([v[k] for v in args[1]], t) for k, t in enumerate(args[2][0])]
            out.append((method, args[0], points, None))
    return out


@pytest.fixture
def head_connected(roscore, rospy_node, naoqi_face):
    from trajectory_msgs.msg import JointTrajectory
    face = naoqi_face()
    posted = Posted()
    handler = NaoqiRobotHandler(CFG)
    handler.setup(posted)
    handler.connect("127.0.0.1", face.port)
    assert posted.next() == ("connected", {})
    pubs = {t: rospy_node.Publisher(t, JointTrajectory, queue_size=50)
            for t in (topics.HEAD_COMMAND, topics.LEFT_HAND_COMMAND, topics.RIGHT_HAND_COMMAND)}
    for pub in pubs.values():
        wait_subscribed(pub)
    yield face, handler, pubs
    handler.disconnect()


def test_head_and_hands_reach_naoqi_inside_their_limits_and_the_pitch_table(head_connected,
                                                                             rospy_node):
    face, handler, pubs = head_connected
    states = States(rospy_node)
    head = list(HEAD_JOINTS)
    # Turned 100 deg with the head raised 0.40 rad: allowed straight ahead, not turned.
    pubs[topics.HEAD_COMMAND].publish(trajectory(head, [([math.radians(100), 0.40], 2.0)]))
    pubs[topics.LEFT_HAND_COMMAND].publish(trajectory(["LHand"], [([1.0], 0.5)]))
    # Too fast: 0.9 of the hand's range in 5 ms, and a NaN.
    pubs[topics.RIGHT_HAND_COMMAND].publish(trajectory(["RHand"], [([0.05], 0.005)]))
    pubs[topics.RIGHT_HAND_COMMAND].publish(trajectory(["RHand"], [([math.nan], 0.5)]))
    # Arm joints on the head topic, and the hip: refused.
    pubs[topics.HEAD_COMMAND].publish(trajectory(["LShoulderPitch"], [([0.0], 1.0)]))
    pubs[topics.HEAD_COMMAND].publish(trajectory(["HipPitch"], [([0.3], 1.0)]))
    deadline = time.monotonic() + 10
    while handler.refused < 3 or not (sent(face, "HeadPitch") and sent(face, "LHand")
                                      and sent(face, "RHand")):
        assert time.monotonic() < deadline, (handler.refused, face.calls("ALMotion")[-5:])
        time.sleep(0.05)
    for joint in ("HeadPitch", "LHand", "RHand"):
        for method, names, points, fraction in sent(face, joint):
            assert not violations(names, points, 1.0), (names, points)
            assert all(math.isfinite(v) for q, _ in points for v in q)
            for q, _ in points:
                pose = dict(zip(names, q))
                if "HeadPitch" in pose:
                    assert head_limits.inside(pose["HeadYaw"], pose["HeadPitch"])
                for hand in ("LHand", "RHand"):
                    assert 0.02 <= pose.get(hand, 0.5) <= 0.98
    (_, _, points, fraction), = sent(face, "RHand")
    assert points[0][0] == [0.05] and fraction < 1.0     # slowed to the hand's top speed
    assert not any(c[2] and any(n.startswith(("Hip", "Knee")) for n in c[2][0])
                   for c in face.calls("ALMotion") if c[1] in MOTION)
    # The face moved the head where it was sent, and /joint_states says so.
    seen = states.wait(lambda q: abs(q["HeadYaw"] - math.radians(100)) < 1e-3
                       and abs(q["LHand"] - 0.98) < 1e-3, timeout=15, what="head and hand")
    assert seen["HeadPitch"] == pytest.approx(math.radians(13.5), abs=1e-6)


def test_the_face_itself_keeps_the_head_inside_the_pitch_table(naoqi_face):
    import qi
    face = naoqi_face()
    session = qi.Session()
    session.connect(face.url)
    motion = session.service("ALMotion")
    motion.angleInterpolation(["HeadYaw", "HeadPitch"], [[1.9], [0.42]], [[1.0], [1.0]], True)
    yaw, pitch = motion.getAngles(["HeadYaw", "HeadPitch"], True)
    assert yaw == pytest.approx(1.9) and pitch == pytest.approx(math.radians(13.5))
    assert face.robot.report()["clamped_angles"] >= 1
    session.close()
