"""Robot and recording faults of the running system (issue 8): real master, real nodes.

Each test breaks one part the way it breaks in the field (a robot bring-up that dies
mid-replay, a `rosbag record` killed with SIGKILL and then the recorder itself) and checks
what the user sees (/peppertrace/state, /gui/system_logs), what the robot gets (the arm
controller topics, pepper_sim's /joint_states) and what is left in the recording's bags.
The robot is pepper_sim, started by the recorder itself (CONNECT,sim).
The camera's faults are in test_faults_camera.py.
"""
import math
import os
import signal
import threading
import time

import numpy as np
import pytest
import rosbag

from helpers import stop, wait_until
from system_watch import LEFT, RIGHT, alive, connect_sim, find_child, recorder

pytestmark = pytest.mark.ros


# --- the robot's bring-up dies mid-replay ---------------------------------------------------
def write_arm_replay(directory, seconds=8.0, rate=20.0):
    """A recording of both arm controller topics: a slow wave about the rest pose."""
    import rospy
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    from peppertrace.core.pepper import LEFT_ARM_JOINTS, REST_VECTOR, RIGHT_ARM_JOINTS
    directory.mkdir(parents=True)
    paths = {LEFT: directory / "demo_1_pepper_dcm_LeftArm_controller_command.bag",
             RIGHT: directory / "demo_1_pepper_dcm_RightArm_controller_command.bag"}
    t0 = 1_700_000_000.0
    for topic, names, sl in ((LEFT, LEFT_ARM_JOINTS, slice(0, 5)),
                             (RIGHT, RIGHT_ARM_JOINTS, slice(5, 10))):
        with rosbag.Bag(str(paths[topic]), "w") as bag:
            for i in range(int(seconds * rate)):
                t = i / rate
                q = REST_VECTOR[sl].copy()
                q[0] -= 0.4 + 0.3 * math.sin(2 * math.pi * 0.25 * t)   # shoulder pitch: arm up
                msg = JointTrajectory(joint_names=list(names))
                msg.header.stamp = rospy.Time.from_sec(t0 + t)
                msg.points = [JointTrajectoryPoint(positions=list(q),
                                                   time_from_start=rospy.Duration(1 / rate))]
                bag.write(topic, msg, msg.header.stamp)
    return paths


@pytest.mark.parametrize("victim", ["pepper_sim node", "bring-up roslaunch"])
def test_robot_bringup_dies_mid_replay_closes_the_recording(roscore, watch, tmp_path, victim):
    """SIGKILL the simulated robot's node (its roslaunch then ends: the node is required), or
    the bring-up's roslaunch itself (its node is left running without a parent)."""
    data = tmp_path / "data"
    write_arm_replay(data / "wave")
    rec = recorder(roscore, data)
    try:
        connect_sim(watch, rec)
        watch.send("RECORD[measured_angles]")
        watch.send("START_RECORD,during_fault")
        watch.wait_state("Logger_Recording", 30)
        t_rec = time.monotonic()
        watch.send("START_REPLAY,wave")
        watch.wait_state("Player_Replaying", 30)
        t_replay = time.monotonic()
        # Past the lead-in: the replay's own commands reach the arms.
        wait_until(lambda: len(watch.get(LEFT, t_replay)) > 40, 30, "replayed arm commands")
        assert watch.in_state("Player_Replaying")

        sim = find_child(rec.pid, lambda argv: "__name:=pepper_sim" in argv, "the pepper_sim node")
        launch = find_child(rec.pid, lambda argv: "pepper_sim.launch" in argv, "its roslaunch")
        t_kill = time.monotonic()
        os.kill(sim if victim == "pepper_sim node" else launch, signal.SIGKILL)
        seen = len(watch.get("/joint_states", t_rec)) - len(watch.get("/joint_states", t_kill))
        watch.wait_state("Robot_Disconnected", 15)
        states = watch.states()
        assert "Logger_NotRecording" in states and "Player_Stopped" in states, states
        logs = watch.logs(t_kill)
        reason = [l for l in logs if l.startswith("[ERROR] [Robot") and "Disconnected:" in l]
        assert reason and "the simulated Pepper exited with code" in reason[0], logs
        print(reason[0])
        assert any("Recording stopped; written:" in l for l in logs), logs
        # The replay ended with the robot: no arm command after the state said so.
        time.sleep(1.0)
        t_after = time.monotonic()
        time.sleep(1.0)
        assert watch.get(LEFT, t_after) == [] and watch.get(RIGHT, t_after) == []
        # No robot process is left behind by the dead bring-up.
        wait_until(lambda: not alive(sim) and not alive(launch), 10,
                   f"the bring-up's processes to end (node {sim}, roslaunch {launch})")
    finally:
        out = stop(rec)
    assert "Traceback" not in out, out[-3000:]
    bags = sorted((data / "during_fault").iterdir())
    assert [b.name for b in bags] == ["demo_1_joint_states.bag"], bags
    with rosbag.Bag(str(bags[0])) as bag:
        msgs = [m for _, m, _ in bag.read_messages(topics=["/joint_states"])]
    # Everything pepper_sim published while recording is there, bar the last moments
    # (the state reached Logger_Recording a little after the recorder subscribed).
    assert seen > 20 and len(msgs) >= 0.9 * seen, (len(msgs), seen)
    assert all(np.all(np.isfinite(m.position)) for m in msgs)


# --- rosbag record killed with SIGKILL ------------------------------------------------------
def test_record_killed_then_next_start_recovers_the_bag(roscore, rospy_node, watch, tmp_path):
    """`rosbag record` and then the recorder itself die without a goodbye (a power cut of the
    recording PC); the next start of the recorder reindexes the bag and says what it kept."""
    import re

    from std_msgs.msg import String
    rospy = rospy_node
    topic = "/fault_test/payload"
    pub = rospy.Publisher(topic, String, queue_size=100)
    sent = []
    stop_pub = threading.Event()

    def publish():
        # 1 kB messages: several 16 kB chunks are complete on disk before the kill.
        while not stop_pub.wait(0.02):
            sent.append(len(sent))
            pub.publish(String(data=f"{sent[-1]:06d}" + "x" * 1000))

    data = tmp_path / "data"
    rec = recorder(roscore, data)
    rec2 = None
    thread = threading.Thread(target=publish, daemon=True)
    try:
        watch.wait_state("Logger_NotRecording", 60)
        thread.start()
        watch.send(f"RECORD[{topic}]")
        watch.send("START_RECORD,killed")
        watch.wait_state("Logger_Recording", 30)
        active = data / "killed" / "demo_1_fault_test_payload.bag.active"
        wait_until(active.exists, 10, f"{active}")
        time.sleep(2.0)
        record = find_child(rec.pid, lambda argv: "-O" in argv and str(active)[:-7] in argv,
                            "the rosbag record process")
        t_kill = time.monotonic()
        os.kill(record, signal.SIGKILL)
        wait_until(lambda: any("stopped unexpectedly" in l for l in watch.logs(t_kill)), 10,
                   "the recorder to notice")
        assert any(l.startswith(f"[ERROR] [Data Logger] rosbag record for {topic} stopped "
                                "unexpectedly") for l in watch.logs(t_kill))
        node = find_child(rec.pid, lambda argv: "__name:=demonstration_recorder" in argv,
                          "the recorder node")
        os.kill(node, signal.SIGKILL)
        rec.wait(15)   # the node is required: roslaunch ends with it
        assert active.exists() and not active.with_suffix("").exists()

        t_restart = time.monotonic()
        rec2 = recorder(roscore, data)
        wait_until(lambda: any("recovered" in l for l in watch.logs(t_restart)), 60,
                   "the recovery report")
    finally:
        stop_pub.set()
        pub.unregister()
        stop(rec)
        out = stop(rec2) if rec2 is not None else ""
    [line] = [l for l in watch.logs(t_restart) if "recovered" in l]
    bag_path = data / "killed" / "demo_1_fault_test_payload.bag"
    assert line.startswith(f"[INFO] [Data Logger] recovered {bag_path} "), line
    kept = int(re.search(r"kept (\d+) messages", line).group(1))
    assert not active.exists()
    with rosbag.Bag(str(bag_path)) as bag:
        got = [int(m.data[:6]) for _, m, _ in bag.read_messages(topics=[topic])]
    print(f"published {len(sent)}, recovered {kept}")
    assert len(got) == kept and kept > 20
    # What was kept is what was published, in order, without gaps.
    assert got == list(range(got[0], got[0] + kept))
    assert "Traceback" not in out, out[-3000:]
