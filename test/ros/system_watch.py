"""The running system seen from outside, for the fault and replay tests.

Its nodes started as processes in their own sessions (output to a file, never a pipe), the
processes below a roslaunch found from /proc, and `Watch`: what a user and the robot see
(/peppertrace/state, /gui/system_logs, /skeletal_model/status, the arm controller topics,
pepper_sim's /joint_states), every message kept with its arrival time, and /gui/commands to
send. The `watch` fixture (test/ros/conftest.py) gives a test one.
"""
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np

from helpers import node_env, output, roslaunch, wait_until

REPO = Path(__file__).resolve().parents[2]
PHOTO = "/usr/share/doc/opencv-doc/examples/data/messi5.jpg"
LEFT = "/pepper_dcm/LeftArm_controller/command"
RIGHT = "/pepper_dcm/RightArm_controller/command"
ARM_NAMES = ("LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw",
             "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw")


# --- processes -------------------------------------------------------------------------------
def start_node(roscore, script, *args, log):
    """A node executable of nodes/ in its own session, output to a file (never a pipe)."""
    f = open(log, "w")
    proc = subprocess.Popen([sys.executable, str(REPO / "nodes" / script), *args],
                            env=node_env(roscore), stdout=f, stderr=subprocess.STDOUT,
                            start_new_session=True)
    proc.log_path = str(log)
    f.close()
    return proc


def children(pid):
    """Every process below `pid` (from /proc), as {pid: argv}."""
    parents, argv = {}, {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                stat = f.read()
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                argv[int(entry)] = f.read().split(b"\0")
        except OSError:
            continue
        parents[int(entry)] = int(stat.rsplit(")", 1)[1].split()[1])
    out, todo = {}, [pid]
    while todo:
        p = todo.pop()
        for c, pp in parents.items():
            if pp == p and c not in out:
                out[c] = [a.decode(errors="replace") for a in argv.get(c, []) if a]
                todo.append(c)
    return out


def find_child(pid, predicate, what, timeout=10):
    found = []

    def look():
        found[:] = [c for c, argv in children(pid).items() if predicate(argv)]
        return bool(found)

    wait_until(look, timeout, what)
    return found[0]


def alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def kill(proc, sig=signal.SIGINT, timeout=15):
    if proc.poll() is None:
        os.killpg(proc.pid, sig)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(5)


def recorder(roscore, data):
    return roslaunch(roscore, "demonstration_recorder.launch", f"data_dir:={data}")


def stub_camera(roscore, tmp_path, name, count=10000, period=0.1):
    return start_node(roscore, "stub_camera", f"__name:={name}", f"_image:={PHOTO}",
                      f"_count:={count}", f"_period:={period}",
                      log=tmp_path / f"{name}.log")


# --- the system, seen from the outside ----------------------------------------------------
class Watch:
    """Subscribes to what a user and the robot see; every message kept with its arrival time."""

    def __init__(self, rospy):
        from sensor_msgs.msg import JointState
        from std_msgs.msg import String
        from trajectory_msgs.msg import JointTrajectory
        self.rospy = rospy
        self.lock = threading.Lock()
        self.msgs = {}
        topics = {"/peppertrace/state": String, "/gui/system_logs": String,
                  "/skeletal_model/status": String, "/peppertrace/skeletal_model/events": String,
                  LEFT: JointTrajectory, RIGHT: JointTrajectory, "/joint_states": JointState}
        self.subs = [rospy.Subscriber(t, cls, self._cb, callback_args=t, queue_size=200)
                     for t, cls in topics.items()]
        self.commands = rospy.Publisher("/gui/commands", String, queue_size=10)
        self._string = String

    def _cb(self, msg, topic):
        with self.lock:
            self.msgs.setdefault(topic, []).append((time.monotonic(), msg))

    def get(self, topic, since=0.0):
        with self.lock:
            return [m for t, m in self.msgs.get(topic, []) if t >= since]

    def times(self, topic, since=0.0):
        with self.lock:
            return [t for t, _ in self.msgs.get(topic, []) if t >= since]

    def states(self):
        got = self.get("/peppertrace/state")
        return json.loads(got[-1].data)["states"] if got else []

    def in_state(self, name):
        return name in self.states()

    def wait_state(self, name, timeout):
        wait_until(lambda: self.in_state(name), timeout, f"state {name} (now {self.states()})")

    def logs(self, since=0.0):
        return [m.data for m in self.get("/gui/system_logs", since)]

    def status(self):
        got = self.get("/skeletal_model/status")
        return json.loads(got[-1].data) if got else {}

    def send(self, text):
        wait_until(lambda: self.commands.get_num_connections() > 0, 30,
                   "the recorder to subscribe to /gui/commands")
        self.commands.publish(self._string(data=text))

    def arm_positions(self, since=0.0):
        """(n, 10) arm angles from pepper_sim's /joint_states."""
        rows = []
        for m in self.get("/joint_states", since):
            named = dict(zip(m.name, m.position))
            if all(n in named for n in ARM_NAMES):
                rows.append([named[n] for n in ARM_NAMES])
        return np.array(rows)

    def close(self):
        for s in self.subs:
            s.unregister()
        self.commands.unregister()



def connect_sim(watch, proc):
    watch.wait_state("Robot_Disconnected", 60)
    watch.send("CONNECT,sim")
    try:
        watch.wait_state("Robot_Connected_Idle", 60)
    except AssertionError:
        raise AssertionError(output(proc)[-4000:]) from None
