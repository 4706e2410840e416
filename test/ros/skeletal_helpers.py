"""Shared by the skeletal model's ROS tests: run launch files and collect messages, and run the
specification's unit test (skeletal_model.launch unit_test:=true) and check its arm commands."""
import json
import math
import os
import signal
import subprocess
import threading
import time
from pathlib import Path

from sensor_msgs.msg import JointState
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory

from peppertrace.core.pepper import JOINT_LIMITS

REPO = Path(__file__).resolve().parents[2]
LEFT = "/pepper_dcm/LeftArm_controller/command"
RIGHT = "/pepper_dcm/RightArm_controller/command"
TOPICS = {LEFT: JointTrajectory, RIGHT: JointTrajectory, "/peppertrace/joint_angles": JointState,
          "/skeletal_model/status": String, "/peppertrace/skeletal_model/events": String,
          "/gui/system_logs": String}
# Enough rounds for the output to settle on the repeated photo: the wrists are held at 0 until
# MediaPipe's hand landmarks are confident (its tracking raises their visibility over the
# first frames), then the mean filter's window has to hold only confident frames.
COUNT = 8


def node_env(env):
    """The roscore env with the venv's python first on PATH (node shebangs use env python3)."""
    env = dict(env)
    env["PATH"] = f"{REPO / '.venv' / 'bin'}:{env.get('PATH', '')}"
    env["PYTHONPATH"] = os.pathsep.join(
        p for p in [env.get("PYTHONPATH", ""), str(REPO / "src")] if p)
    return env


class Launch:
    """A roslaunch in its own process group, stopped with SIGINT like Ctrl-C."""

    def __init__(self, env, *args, log=None):
        self.log = log
        self.proc = subprocess.Popen(["roslaunch", "peppertrace", *args], env=node_env(env),
                                     stdout=open(log, "w") if log else subprocess.DEVNULL,
                                     stderr=subprocess.STDOUT, start_new_session=True)

    def output(self):
        return Path(self.log).read_text() if self.log else ""

    def stop(self):
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGINT)
            try:
                self.proc.wait(20)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()


class Collector:
    """Subscribes to topics and keeps every message (thread-safe)."""

    def __init__(self, rospy, topics):
        self.lock = threading.Lock()
        self.msgs = {t: [] for t in topics}
        self.subs = [rospy.Subscriber(t, cls, self._cb, callback_args=t, queue_size=100)
                     for t, cls in topics.items()]

    def _cb(self, msg, topic):
        with self.lock:
            self.msgs[topic].append(msg)

    def connected(self, publisher=None):
        """Every topic has a publisher connected; `publisher` (a node name): that node. A
        publisher left by another test in this process must not pass for the node's."""
        if publisher is None:
            return all(s.get_num_connections() > 0 for s in self.subs)
        return all(any(getattr(c, "callerid_pub", None) == publisher
                       for c in list(s.impl.connections)) for s in self.subs)

    def get(self, topic):
        with self.lock:
            return list(self.msgs[topic])

    def close(self):
        for s in self.subs:
            s.unregister()


def wait_for(pred, timeout, step=0.1):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if pred():
            return True
        time.sleep(step)
    return bool(pred())


def last_status(collector, topic="/skeletal_model/status"):
    msgs = collector.get(topic)
    return json.loads(msgs[-1].data) if msgs else {}


def run_unit_test(roscore, rospy, tmp_path, *args, topics=TOPICS, period=0.4):
    """skeletal_model.launch unit_test:=true, the stub camera sending COUNT image pairs once
    `topics` are connected: (the Collector of `topics`, the launch's output)."""
    col = Collector(rospy, topics)
    launch = Launch(roscore, "skeletal_model.launch", "unit_test:=true", f"stub_count:={COUNT}",
                    f"stub_period:={period}", "stub_wait_for_go:=true", *args,
                    log=tmp_path / "launch.log")
    try:
        # Messages sent before this process connects to the node would be lost.
        assert wait_for(lambda: col.connected("/skeletal_model"), 60), launch.output()[-3000:]
        rospy.set_param("/stub_camera/go", True)
        done = wait_for(lambda: last_status(col).get("processed", 0) >= COUNT
                        or launch.proc.poll() is not None, 90)
        wait_for(lambda: False, 1.5)  # let the last messages arrive
        assert done, f"skeletal model processed {last_status(col)}:\n{launch.output()[-3000:]}"
        return col, launch.output()
    finally:
        launch.stop()
        col.close()
        if rospy.has_param("/stub_camera/go"):
            rospy.delete_param("/stub_camera/go")


def check_arm(msg, names):
    """One arm command: `names`, one point of five finite angles inside the limits, timed."""
    assert tuple(msg.joint_names) == names
    assert len(msg.points) == 1
    pos = msg.points[0].positions
    assert len(pos) == 5
    for name, v in zip(names, pos):
        lo, hi = JOINT_LIMITS[name]
        assert math.isfinite(v) and lo <= v <= hi, (name, v)
    assert msg.points[0].time_from_start.to_sec() > 0
