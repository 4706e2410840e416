"""The simulated Pepper against a real master, started by a real roslaunch of its launch file."""
import json
import math
import os
import subprocess
import threading
import time

import numpy as np
import pytest

from peppertrace.core.pepper import (ARM_JOINTS, JOINT_LIMITS, LEFT_ARM_JOINTS, MAX_VELOCITY,
                                     OTHER_JOINTS_AT_REST, REST_POSTURE, RIGHT_ARM_JOINTS)

pytestmark = pytest.mark.ros
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PERIOD = 0.02
LEFT = "/pepper_dcm/LeftArm_controller/command"
RIGHT = "/pepper_dcm/RightArm_controller/command"


def child_env(roscore):
    env = dict(roscore)
    # The node's `#!/usr/bin/env python3` resolves to the venv (it can import rospy).
    env["PATH"] = os.path.join(REPO, ".venv", "bin") + os.pathsep + env.get("PATH", "")
    return env


class Recorder:
    """Keeps /joint_states (stamp, positions, velocities) and the latest report."""

    def __init__(self, rospy):
        from sensor_msgs.msg import JointState
        from std_msgs.msg import String
        self.lock = threading.Lock()
        self.states = []
        self.report = None
        self.reports = 0
        self.subs = [rospy.Subscriber("/joint_states", JointState, self.on_state, queue_size=200),
                     rospy.Subscriber("/pepper_sim/report", String, self.on_report)]

    def on_state(self, msg):
        index = {n: i for i, n in enumerate(msg.name)}
        pos = np.array([msg.position[index[n]] for n in ARM_JOINTS])
        vel = np.array([msg.velocity[index[n]] for n in ARM_JOINTS])
        with self.lock:
            self.states.append((msg.header.stamp.to_sec(), pos, vel, list(msg.name)))

    def on_report(self, msg):
        self.report = json.loads(msg.data)
        self.reports += 1

    def since(self, t0):
        with self.lock:
            return [s for s in self.states if s[0] >= t0]

    def latest(self):
        with self.lock:
            return self.states[-1]

    def wait_report(self, predicate, timeout=5.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.report is not None and predicate(self.report):
                return self.report
            time.sleep(0.02)
        raise AssertionError(f"report never matched; last: {self.report}")


@pytest.fixture(scope="module")
def sim(roscore, rospy_node):
    rospy = rospy_node
    log = open(os.path.join(roscore["ROS_LOG_DIR"], "pepper_sim_test.log"), "w")
    os.makedirs(roscore["ROS_LOG_DIR"], exist_ok=True)
    proc = subprocess.Popen(["roslaunch", "peppertrace", "pepper_sim.launch"], env=child_env(roscore),
                            stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    rec = Recorder(rospy)
    from trajectory_msgs.msg import JointTrajectory
    pubs = {"left": rospy.Publisher(LEFT, JointTrajectory, queue_size=10),
            "right": rospy.Publisher(RIGHT, JointTrajectory, queue_size=10)}
    deadline = time.monotonic() + 30
    while not (rec.states and rec.report is not None and
               all(p.get_num_connections() for p in pubs.values())):
        assert proc.poll() is None, f"pepper_sim.launch exited: see {log.name}"
        assert time.monotonic() < deadline, f"pepper_sim did not come up: see {log.name}"
        time.sleep(0.05)
    yield rospy, rec, pubs, log.name
    proc.send_signal(2)
    try:
        proc.wait(15)
    except subprocess.TimeoutExpired:
        proc.kill()
    log.close()


def trajectory(names, points, stamp=None):
    import rospy
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
    msg = JointTrajectory()
    msg.joint_names = list(names)
    if stamp is not None:
        msg.header.stamp = rospy.Time.from_sec(stamp)
    for t, pos in points:
        p = JointTrajectoryPoint()
        p.positions = list(pos)
        p.time_from_start = rospy.Duration.from_sec(t)
        msg.points.append(p)
    return msg


def test_starts_at_rest_with_all_joints(sim):
    _, rec, _, _ = sim
    stamp, pos, vel, names = rec.states[0]
    assert names[:10] == list(ARM_JOINTS)
    assert set(OTHER_JOINTS_AT_REST) <= set(names)
    assert np.allclose(pos, [REST_POSTURE[n] for n in ARM_JOINTS])


def test_multi_point_trajectory_reaches_each_point_within_one_period(sim):
    rospy, rec, pubs, _ = sim
    here = rec.latest()[1]
    i0, i3 = ARM_JOINTS.index("LShoulderPitch"), ARM_JOINTS.index("LElbowRoll")
    # Dwell at each point so the arrival time can be read off the samples exactly.
    a, b, c = (0.6, -0.9), (1.2, -0.3), (0.3, -1.2)
    pts = [(0.4, a), (0.6, a), (1.0, b), (1.2, b), (1.6, c), (1.8, c)]
    start = rospy.get_time() + 0.3   # stamped ahead: the delivery delay does not count
    pubs["left"].publish(trajectory(["LShoulderPitch", "LElbowRoll"], pts, stamp=start))
    time.sleep(start + 2.0 - rospy.get_time())
    states = rec.since(start - 0.1)
    stamps = np.array([s[0] for s in states])
    pos = np.array([s[1] for s in states])
    for t, target in [(0.4, a), (1.0, b), (1.6, c)]:
        due = start + t
        # The first sample stamped at or after the due time is already there (so it arrives
        # within one period); the slack on the gap only absorbs a busy machine's scheduling.
        after = np.flatnonzero(stamps >= due)[0]
        assert stamps[after] - due <= 3 * PERIOD
        assert pos[after, [i0, i3]] == pytest.approx(target, abs=1e-6)
        before = np.flatnonzero(stamps <= due - PERIOD)[-1]
        assert abs(pos[before, i0] - target[0]) > 1e-3, "not there early"
    # The right arm and the other left joints did not move.
    others = [i for i in range(10) if i not in (i0, i3)]
    assert np.allclose(pos[:, others], here[others])


def test_speed_and_limits_hold_when_asked_for_more(sim):
    rospy, rec, pubs, _ = sim
    before = rec.report
    names = list(RIGHT_ARM_JOINTS)
    # Beyond every limit, and all at once (time_from_start 0): too far and too fast.
    wild = [JOINT_LIMITS[n][1] + 1.0 if i % 2 else JOINT_LIMITS[n][0] - 1.0
            for i, n in enumerate(names)]
    t0 = rospy.get_time()
    pubs["right"].publish(trajectory(names, [(0.0, wild)]))
    time.sleep(1.0)
    report = rec.wait_report(lambda r: r["clamped"] >= before["clamped"] + 5)
    assert report["speed_limited"] > before["speed_limited"]
    states = rec.since(t0)
    stamps = np.array([s[0] for s in states])
    pos = np.array([s[1] for s in states])
    vel = np.array([s[2] for s in states])
    lower = np.array([JOINT_LIMITS[n][0] for n in ARM_JOINTS])
    upper = np.array([JOINT_LIMITS[n][1] for n in ARM_JOINTS])
    vmax = np.array([MAX_VELOCITY[n] for n in ARM_JOINTS])
    assert np.all(pos >= lower - 1e-9) and np.all(pos <= upper + 1e-9)
    assert np.all(np.abs(vel) <= vmax * (1 + 1e-6))
    speeds = np.abs(np.diff(pos, axis=0)) / np.diff(stamps)[:, None]
    assert np.all(speeds <= vmax * (1 + 1e-6))
    assert speeds[:, 5].max() > 0.9 * vmax[5], "it moved as fast as allowed"
    clamped = [JOINT_LIMITS[n][1] if i % 2 else JOINT_LIMITS[n][0] for i, n in enumerate(names)]
    assert pos[-1, 5:] == pytest.approx(clamped)


def test_a_stream_of_commands_is_reported_a_few_times_a_second_and_every_one_counted(sim):
    """The counts of a 30 Hz stream grow with every command: they go out at most every
    REPORT_MIN_INTERVAL_S (not with each of the 50 ticks a second), and once the stream
    stops the report counts every command."""
    from peppertrace.ros.pepper_sim import REPORT_MIN_INTERVAL_S
    rospy, rec, pubs, _ = sim
    before, heard = rec.report, rec.reports
    names = list(LEFT_ARM_JOINTS)
    sent, t0 = 60, time.monotonic()
    for k in range(sent):
        pos = [JOINT_LIMITS[n][0] + 0.4 + 0.01 * (k % 10) for n in names]
        pubs["left"].publish(trajectory(names, [(1 / 30, pos)]))
        time.sleep(1 / 30)
    report = rec.wait_report(lambda r: r["accepted"] >= before["accepted"] + sent)
    assert report["accepted"] == before["accepted"] + sent
    assert report["refused"] == before["refused"]
    elapsed = time.monotonic() - t0
    assert rec.reports - heard <= elapsed / REPORT_MIN_INTERVAL_S + 3, (rec.reports - heard,
                                                                       elapsed)


def test_malformed_trajectories_are_refused_and_counted(sim):
    rospy, rec, pubs, log = sim
    before = rec.report
    here = rec.latest()[1]
    nan = float("nan")
    bad = [
        ("left", trajectory(["LShoulderPitch", "Nose"], [(1.0, [0.1, 0.2])])),
        ("left", trajectory(["LShoulderPitch"], [(1.0, [nan])])),
        ("left", trajectory(["LShoulderPitch", "LElbowRoll"], [(1.0, [0.1])])),
        ("left", trajectory(["LShoulderPitch"], [(1.0, [0.1]), (0.5, [0.2])])),
        ("right", trajectory(["LShoulderPitch"], [(1.0, [0.1])])),
    ]
    for arm, msg in bad:
        pubs[arm].publish(msg)
    report = rec.wait_report(lambda r: r["refused"] >= before["refused"] + 5)
    assert report["refused"] == before["refused"] + 5
    assert report["received"] == before["received"] + 5
    assert report["accepted"] == before["accepted"]
    assert report["last_refusal"]
    time.sleep(0.3)
    assert np.allclose(rec.latest()[1], here), "a refused trajectory moves nothing"
    with open(log) as f:
        refusals = [line for line in f if "refused a trajectory" in line]
    assert len(refusals) >= 5
    for words in ("unknown joint 'Nose'", "LShoulderPitch is nan", "1 positions for 2 joints",
                  "time goes backwards", "left arm joints sent to the right arm controller"):
        assert any(words in r for r in refusals), words


def test_joint_states_keep_their_rate(sim):
    rospy, rec, pubs, _ = sim
    # Under load of commands too: a trajectory every 20 ms for the 2 s measured.
    t0 = rospy.get_time()
    n0 = len(rec.since(0))
    w0 = time.monotonic()
    k = 0
    while time.monotonic() - w0 < 2.0:
        k += 1
        pubs["left"].publish(trajectory(["LWristYaw"], [(0.1, [0.3 * math.sin(k / 10)])]))
        time.sleep(0.02)
    rate = (len(rec.since(0)) - n0) / (time.monotonic() - w0)
    assert 40 <= rate <= 60, f"/joint_states at {rate:.1f} Hz"
    stamps = np.array([s[0] for s in rec.since(t0)])
    assert np.all(np.diff(stamps) > 0)


def test_stick_figure_image(sim):
    rospy, _, _, _ = sim
    from sensor_msgs.msg import Image
    msg = rospy.wait_for_message("/pepper_sim/stick_figure", Image, timeout=5)
    assert (msg.height, msg.width, msg.encoding) == (240, 480, "bgr8")
    img = np.frombuffer(msg.data, np.uint8).reshape(240, 480, 3)
    assert img.std() > 0, "something is drawn"
