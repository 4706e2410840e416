"""GUI benchmark: redraw rate and CPU use of the GUI process with joint traffic flowing.

A private roscore, a publisher process (30 Hz commanded angles, 50 Hz joint states,
peppertrace.bench.gui_feed) and the GUI in its own process (offscreen Qt), measured by the GUI
process itself over `duration_s` after a warm-up: CPU time of all its threads / wall time.
`python -m peppertrace.bench.gui [--duration 20]` prints the rows.
"""
import argparse
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

WARMUP_S = 3.0


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_master(env, proc, timeout=30):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            break
        if subprocess.run(["rosparam", "get", "/run_id"], env=env,
                          capture_output=True).returncode == 0:
            return
        time.sleep(0.2)
    raise RuntimeError("roscore did not start for the GUI benchmark")


def bench_gui(duration_s=20.0):
    """Rows (name, value, unit, target): redraws per second and CPU % of one core."""
    with tempfile.TemporaryDirectory(prefix="peppertrace-bench-gui-") as tmp:
        port = _free_port()
        env = dict(os.environ)
        env.update({"ROS_MASTER_URI": f"http://127.0.0.1:{port}", "ROS_IP": "127.0.0.1",
                    "ROS_HOME": f"{tmp}/ros_home", "ROS_LOG_DIR": f"{tmp}/ros_log",
                    "QT_QPA_PLATFORM": "offscreen", "PYTHONUNBUFFERED": "1",
                    "PYTHONPATH": os.pathsep.join(
                        [str(Path(__file__).resolve().parents[2])]
                        + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))})
        env.pop("ROS_HOSTNAME", None)
        procs = []
        try:
            core = subprocess.Popen(["roscore", "-p", str(port)], env=env,
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                    start_new_session=True)
            procs.append(core)
            _wait_master(env, core)
            feed = subprocess.Popen(
                [sys.executable, "-m", "peppertrace.bench.gui_feed", "--duration",
                 str(duration_s + WARMUP_S + 15)], env=env, stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL)
            procs.append(feed)
            out = Path(tmp) / "gui.json"
            gui = subprocess.run(
                [sys.executable, "-m", "peppertrace.bench.gui", "--child", "--duration",
                 str(duration_s), "--out", str(out)], env=env, capture_output=True,
                text=True, timeout=duration_s + WARMUP_S + 60)
            if gui.returncode != 0 or not out.exists():
                raise RuntimeError(f"GUI benchmark process failed (exit {gui.returncode}):\n"
                                   f"{gui.stdout[-2000:]}"
                                   f"{gui.stderr[-2000:]}")
            r = json.loads(out.read_text())
        finally:
            for p in reversed(procs):
                p.terminate()
                try:
                    p.wait(10)
                except subprocess.TimeoutExpired:
                    p.kill()
    return [
        ("gui_redraw_rate", round(r["redraw_hz"], 1), "redraws/s", ">= 29.5"),
        ("gui_cpu", round(r["cpu_percent"], 1), "% of one core", "<= 25"),
        ("gui_angles_received", round(r["angles_hz"], 1), "msgs/s", None),
        ("gui_joint_states_received", round(r["states_hz"], 1), "msgs/s", None),
    ]


def _child(duration_s, out):
    """Inside the GUI process: show the window, warm up, then measure."""
    import rospy
    from PyQt5.QtCore import QTimer
    from PyQt5.QtWidgets import QApplication

    from peppertrace.gui.app import create_window
    from peppertrace.gui.config import load_gui_config

    rospy.init_node("gui_bench", anonymous=True, disable_signals=True)
    app = QApplication(sys.argv[:1])
    window = create_window(load_gui_config(None))
    window.show()
    marks = {}

    def mark(name):
        b = window.bridge
        marks[name] = (time.monotonic(), time.process_time(), window.redraw_count,
                       b.commanded.version, b.measured.version)
        if name == "end":
            app.quit()
    QTimer.singleShot(int(WARMUP_S * 1000), lambda: mark("start"))
    QTimer.singleShot(int((WARMUP_S + duration_s) * 1000), lambda: mark("end"))
    app.exec_()
    window.shutdown()
    window.close()
    window.deleteLater()  # widgets go before the QApplication, or exit may crash
    app.processEvents()
    (t0, c0, r0, a0, s0), (t1, c1, r1, a1, s1) = marks["start"], marks["end"]
    wall = t1 - t0
    Path(out).write_text(json.dumps({
        "wall_s": wall, "redraw_hz": (r1 - r0) / wall, "cpu_percent": 100 * (c1 - c0) / wall,
        "angles_hz": (a1 - a0) / wall, "states_hz": (s1 - s0) / wall}))
    rospy.signal_shutdown("benchmark done")
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(description="GUI redraw rate and CPU benchmark")
    parser.add_argument("--duration", type=float, default=20.0)
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--out", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        return _child(args.duration, args.out)
    for row in bench_gui(args.duration):
        print(*row, sep="\t")
    return 0


if __name__ == "__main__":
    sys.exit(main())
