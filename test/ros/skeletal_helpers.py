"""Shared by the skeletal model's ROS tests: run launch files and collect messages."""
import json
import os
import signal
import subprocess
import threading
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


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

    def connected(self):
        return all(s.get_num_connections() > 0 for s in self.subs)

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
