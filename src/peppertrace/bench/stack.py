"""The nodes around the skeletal model, each as `make demo` runs it: % of one core (/proc).

- video driver: the sample clip (1080x1920 at 60 fps) scaled to 360x640 and played as a
  30 fps camera (every other frame), looped, with one subscriber taking every frame;
- demonstration recorder: idle (not connected) while those camera frames arrive;
- simulated Pepper: /joint_states at 50 Hz while each of its five controllers (both arms,
  the head, both hands) gets a command at 30 Hz, as during a demonstration (nobody looks at
  its stick figure);
- beside it, bench/ros_floor.py: the same subscriptions, the same /joint_states publishing
  and the same commands, nothing simulated: rospy's share, the floor under pepper_sim's.
CPU time of each node's process (all threads) over `seconds` after a warm-up, from
/proc/<pid>/stat: fairly independent of other users of the machine, whose load is printed
beside the figures. Runs in a child process (rospy allows one node per process).
"""
import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np

from peppertrace.core import topics

from peppertrace.bench._child import print_rows, rows_in_child

REPO = Path(__file__).resolve().parents[3]
VIDEO = REPO / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"
WARMUP_S = 3.0
TARGETS = {"video_driver": "<= 10", "recorder": "<= 5", "pepper_sim": "<= 5"}


def bench_stack(seconds=10.0):
    """Rows: each node's % of one core beside its target, the rates it ran at, the load."""
    return rows_in_child("peppertrace.bench.stack", ["--rows", json.dumps({"seconds": seconds})],
                         "stack", timeout=300)


class _Counter:
    """Messages heard on a topic (AnyMsg: counted, not decoded)."""

    def __init__(self, rospy, topic):
        self.n = 0
        self.sub = rospy.Subscriber(topic, rospy.AnyMsg, self._on, queue_size=5,
                                    buff_size=2 ** 24)

    def _on(self, _msg):
        self.n += 1


def _start(argv, env, log):
    return subprocess.Popen(argv, env=env, stdout=open(log, "w"), stderr=subprocess.STDOUT,
                            start_new_session=True)


def _stop(proc):
    import signal
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(15)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(5)


def _wait_pid(name, proc, timeout=60.0):
    from peppertrace.ros.node_cpu import node_pid
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        pid = node_pid(name)
        if pid:
            return pid
        if proc.poll() is not None:
            break
        time.sleep(0.2)
    raise RuntimeError(f"{name} did not start")


def _measure(pid, counter, seconds):
    """(% of one core, messages/s on the counter, load) over `seconds` after the warm-up."""
    from peppertrace.ros.node_cpu import cpu_seconds, load_average
    time.sleep(WARMUP_S)
    c0, n0, t0 = cpu_seconds(pid), counter.n if counter else 0, time.monotonic()
    time.sleep(seconds)
    c1, n1, t1 = cpu_seconds(pid), counter.n if counter else 0, time.monotonic()
    wall = t1 - t0
    return round(100.0 * (c1 - c0) / wall, 1), round((n1 - n0) / wall, 1), load_average()


def _commands(rospy, stop, hz=30.0):
    """Every part's command at `hz`, as the skeletal model sends them while imitating the
    whole person (core.pepper.JOINT_GROUPS: both arms, the head, both hands)."""
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
    from peppertrace.core.pepper import ARM_JOINTS, JOINT_GROUPS, JOINT_LIMITS
    from peppertrace.core.synthetic import gesture
    pubs = [(rospy.Publisher(topic, JointTrajectory, queue_size=5), list(names))
            for names, topic in JOINT_GROUPS.values()]
    lows, highs = (np.array([JOINT_LIMITS[j][k] for j in ARM_JOINTS]) for k in (0, 1))
    start = time.monotonic()
    n = 0
    while not stop.is_set():
        t = time.monotonic() - start
        # Inside the limits, as the skeletal model's safety stage sends them.
        q = dict(zip(ARM_JOINTS, np.clip(gesture(t), lows, highs).tolist()))
        q.update(HeadYaw=0.3 * np.sin(t), HeadPitch=0.1 * np.sin(0.7 * t),
                 LHand=0.5 + 0.4 * np.sin(0.5 * t), RHand=0.5 - 0.4 * np.sin(0.5 * t))
        for pub, names in pubs:
            point = JointTrajectoryPoint(positions=[float(q[j]) for j in names],
                                         time_from_start=rospy.Duration(1.0 / hz))
            pub.publish(JointTrajectory(joint_names=names, points=[point]))
        n += 1
        stop.wait(max(0.0, start + n / hz - time.monotonic()))


def _stack_rows(seconds=10.0):
    import rospy
    from ._ros import private_master
    rows = []
    procs = []
    with private_master() as (env, tmp):
        env = dict(env, ROS_PACKAGE_PATH=os.pathsep.join(
            p for p in (str(REPO), os.environ.get("ROS_PACKAGE_PATH")) if p),
                   PYTHONPATH=os.pathsep.join(
            p for p in (str(REPO / "src"), os.environ.get("PYTHONPATH")) if p))
        rospy.init_node("bench_stack", anonymous=True, disable_signals=True)
        frames = _Counter(rospy, topics.COLOR_IMAGE)
        stop = threading.Event()
        try:
            video = _start([sys.executable, str(REPO / "nodes" / "video_driver"),
                            f"_path:={VIDEO}", "_width:=360", "_loop:=true",
                            "_camera_fps:=30"], env, Path(tmp) / "video_driver.log")
            procs.append(video)
            pct, fps, load = _measure(_wait_pid("/video_driver", video), frames, seconds)
            rows += [("video driver 360x640 as a 30 fps camera: frames/s received", fps,
                      "fps", ">= 29"),
                     (f"video driver cpu (load {load})", pct, "% core",
                      TARGETS["video_driver"])]
            recorder = _start(["roslaunch", "peppertrace", "demonstration_recorder.launch",
                               f"data_dir:={tmp}/data"], env, Path(tmp) / "recorder.log")
            procs.append(recorder)
            pct, _, load = _measure(_wait_pid("/demonstration_recorder", recorder), None,
                                    seconds)
            rows.append((f"recorder idle, camera frames arriving, cpu (load {load})", pct,
                         "% core", TARGETS["recorder"]))
            _stop(recorder)
            sim = _start(["roslaunch", "peppertrace", "pepper_sim.launch"], env,
                         Path(tmp) / "pepper_sim.log")
            procs.append(sim)
            states = _Counter(rospy, topics.JOINT_STATES)
            feeder = threading.Thread(target=_commands, args=(rospy, stop), daemon=True)
            pid = _wait_pid("/pepper_sim", sim)
            feeder.start()
            pct, hz, load = _measure(pid, states, seconds)
            rows += [("pepper_sim /joint_states rate (commands 30 Hz on each of 5 controllers)", hz, "Hz",
                      ">= 49"),
                     (f"pepper_sim cpu at 50 Hz (load {load})", pct, "% core",
                      TARGETS["pepper_sim"])]
            _stop(sim)
            floor = _start([sys.executable, "-m", "peppertrace.bench.ros_floor",
                            "__name:=ros_floor"], env, Path(tmp) / "ros_floor.log")
            procs.append(floor)
            floor_pct, _, floor_load = _measure(_wait_pid("/ros_floor", floor), None, seconds)
            rows += [(f"  rospy alone on the same topics, nothing simulated (load {floor_load})",
                      floor_pct, "% core", None),
                     ("  pepper_sim above it: the simulation", round(pct - floor_pct, 1),
                      "% core", None)]
        finally:
            stop.set()
            for p in reversed(procs):
                _stop(p)
            rospy.signal_shutdown("benchmark done")
    return rows


def main():
    if sys.argv[1:2] == ["--rows"]:
        print_rows(_stack_rows(**json.loads(sys.argv[2])))
        return 0
    for name, value, unit, target in bench_stack():
        print(f"{name:60s} {value!s:>8} {unit:8s} {'' if target is None else target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
