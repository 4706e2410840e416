"""Helpers for ROS tests: run launch files against the fixture's master, wait for topics."""
import os
import queue
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def node_env(roscore_env):
    env = dict(roscore_env)
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env["PATH"]
    return env


def roslaunch(roscore_env, launch, *args, **kwargs):
    """Start `roslaunch peppertrace <launch> args...` on the fixture's master.

    Output goes to a temporary file, never a pipe: a pipe nobody reads fills up and blocks
    every node that prints. `stop()` returns the output.
    """
    log = tempfile.NamedTemporaryFile("w+", prefix="roslaunch-", suffix=".log", delete=False)
    proc = subprocess.Popen(["roslaunch", "--wait", "peppertrace", launch, *args],
                            env=node_env(roscore_env), stdout=log, stderr=subprocess.STDOUT,
                            text=True, start_new_session=True, **kwargs)
    proc.log_path = log.name
    return proc


def output(proc):
    with open(proc.log_path, encoding="utf-8", errors="replace") as f:
        return f.read()


def stop(proc, timeout=15):
    """SIGINT like a user's Ctrl-C, then harder; returns the output."""
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGINT)
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(5)
    return output(proc)


def wait_until(predicate, timeout, what, step=0.05):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(step)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


class Posted:
    """A component's `post` (a robot handler's): each (trigger, kwargs) queued, `next()` the
    oldest."""

    def __init__(self):
        self.q = queue.Queue()

    def __call__(self, trigger, **kwargs):
        self.q.put((trigger, kwargs))

    def next(self, timeout=30):
        return self.q.get(timeout=timeout)
