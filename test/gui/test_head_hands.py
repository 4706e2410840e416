"""The window shows the head and the hands (issue 16 item 2) and which arm is imitated
(item 1), from what really arrives on a real master: their controller topics, /joint_states,
the skeletal status's "tracked" and its per-arm events. Real offscreen window."""
import json

import numpy as np
import pytest
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from peppertrace.core import head_limits
from peppertrace.core.pepper import ARM_JOINTS, REST_POSTURE, joint_limits

pytestmark = [pytest.mark.gui, pytest.mark.ros]
PARTS = ("HeadYaw", "HeadPitch", "LHand", "RHand")


def command(names, positions):
    import rospy
    return JointTrajectory(joint_names=list(names), points=[JointTrajectoryPoint(
        positions=list(positions), time_from_start=rospy.Duration(0.1))])


def test_head_and_hand_plots_follow_their_topics_against_their_limits(window, publisher,
                                                                        qtbot):
    w = window
    assert [p.titleLabel.text for p in w.part_plots.plots] == list(PARTS)
    for i, joint in enumerate(PARTS):
        lo, hi = joint_limits(joint)
        assert (w.part_plots.lows[i], w.part_plots.highs[i]) == (lo, hi)
        y0, y1 = w.part_plots.plots[i].getViewBox().viewRange()[1]
        assert y0 < lo and y1 > hi      # the limits and the shaded bands beyond are in view
    head = publisher("head_command_topic", JointTrajectory)
    lhand = publisher("left_hand_command_topic", JointTrajectory)
    states = publisher("joint_states_topic", JointState)
    cmd = publisher("joint_angles_topic", JointState)
    rest = [REST_POSTURE[j] for j in ARM_JOINTS]
    for k in range(30):
        head.publish(command(["HeadYaw", "HeadPitch"], [0.01 * k, -0.1]))
        lhand.publish(command(["LHand"], [0.3 + 0.01 * k]))
        states.publish(JointState(name=["KneePitch", "RHand", "HeadPitch", "HeadYaw", "LHand"]
                                  + list(ARM_JOINTS),
                                  position=[0.0, 0.6, -0.1, 0.005 * k, 0.4] + rest))
        cmd.publish(JointState(name=list(ARM_JOINTS), position=rest))
    # The left hand's commands hold the head's last command (no gaps), and back.
    qtbot.waitUntil(lambda: w.bridge.parts_commanded.latest() is not None and np.allclose(
        w.bridge.parts_commanded.latest(), [0.29, -0.1, 0.59, np.nan], equal_nan=True),
        timeout=10000)
    qtbot.waitUntil(lambda: np.allclose(w.bridge.parts_measured.latest(),
                                        [0.145, -0.1, 0.4, 0.6]), timeout=10000)
    curve = w.part_plots.commanded_curves[0]
    qtbot.waitUntil(lambda: curve.getData()[1] is not None and len(curve.getData()[1])
                    and np.isclose(curve.getData()[1][-1], 0.29), timeout=5000)
    # HeadPitch's plot draws its range at the commanded HeadYaw (narrower than at yaw 0).
    bound = w.part_plots.pitch_bound_curves[1]
    qtbot.waitUntil(lambda: len(bound.getData()[1]) and np.isclose(
        bound.getData()[1][-1], head_limits.pitch_range(0.29)[1]), timeout=5000)
    assert bound.getData()[1][-1] < head_limits.pitch_range(0.0)[1]
    measured = w.part_plots.measured_curves[3]
    qtbot.waitUntil(lambda: measured.getData()[1] is not None and len(measured.getData()[1])
                    and np.isclose(measured.getData()[1][-1], 0.6), timeout=5000)
    # The stick figure shows where the head looks and how open the left hand is. It takes
    # the latest pose at its own redraws: one drawn before the last command came shows an
    # earlier opening (CI once saw 0.54), the next one the last.
    qtbot.waitUntil(lambda: w.stick.positions is not None and "Gaze" in w.stick.positions
                    and np.isclose(float(w.stick.positions["LHandOpen"]), 0.59), timeout=5000)


def test_which_arm_is_imitated_shows_from_status_and_events(window, publisher, qtbot):
    w = window
    status = publisher("skeletal_model_status_topic", String, latch=True)
    events = publisher("skeletal_model_events_topic", String)
    tracked = {"left_arm": True, "right_arm": False, "head": True, "left_hand": True,
               "right_hand": False}
    status.publish(String(data=json.dumps({"filter": "none", "tracked": tracked})))
    labels = w.tracked_view.labels
    qtbot.waitUntil(lambda: labels["right_arm"].property("tracked") is False, timeout=10000)
    assert labels["left_arm"].property("tracked") is True
    assert labels["head"].property("tracked") is True
    assert w.stick.tracked == {"L": True, "R": False}
    events.publish(String(data="right_arm_found"))
    qtbot.waitUntil(lambda: labels["right_arm"].property("tracked") is True, timeout=10000)
    events.publish(String(data="left_arm_lost"))
    qtbot.waitUntil(lambda: w.stick.tracked == {"L": False, "R": True}, timeout=10000)
    assert labels["left_arm"].property("tracked") is False
    # A malformed "tracked" is told once in the log; the lights keep what they knew.
    status.publish(String(data=json.dumps({"filter": "none", "tracked": [1, 2]})))
    qtbot.waitUntil(lambda: any('"tracked"' in line for line in w.log_view.lines()),
                    timeout=10000)
    assert labels["right_arm"].property("tracked") is True
