"""GUI benchmark: redraw rate and CPU use of the GUI process with joint traffic flowing.

A private roscore, a publisher process (30 Hz commanded angles, 50 Hz joint states, the
skeletal feed at 15 fps: peppertrace.bench.gui_feed) and the GUI in its own process
(offscreen Qt) at 30 redraws/s: ten plots of 10 s, the stick figure and the feed, measured by
the GUI process itself over `duration_s` after a warm-up: CPU time of all its threads / wall
time, with the machine's load beside it (CPU time hardly depends on it).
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
    """Rows (name, value, unit, target): redraws per second and CPU % of one core, with the
    GUI's ten arm plots and with fourteen (head and hands too, see _fourteen_plots)."""
    return _bench(duration_s, 10) + _bench(duration_s, 14)[1:3]


def _bench(duration_s, plots):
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
                 str(duration_s + WARMUP_S + 15)] + (["--imitated"] if plots > 10 else []),
                env=env, stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL)
            procs.append(feed)
            out = Path(tmp) / "gui.json"
            gui = subprocess.run(
                [sys.executable, "-m", "peppertrace.bench.gui", "--child", "--duration",
                 str(duration_s), "--out", str(out), "--plots", str(plots)], env=env,
                capture_output=True,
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
        (f"gui_cpu ({r['plots']} plots of 10 s, stick figure, feed; load {r['load']})",
         round(r["cpu_percent"], 1), "% of one core", "<= 25"),
        ("gui_feed_frames_shown", round(r["feed_hz"], 1), "frames/s", ">= 14"),
        ("gui_curves_drawn_per_redraw", round(r["curves_per_redraw"], 1), "curves", None),
        ("gui_angles_received", round(r["angles_hz"], 1), "msgs/s", None),
        ("gui_joint_states_received", round(r["states_hz"], 1), "msgs/s", None),
    ]


def _fourteen_plots():
    """The window with a plot for each imitated joint (arms, head, hands), as the GUI will
    have once it shows head and hands: its buffers and plots take IMITATED_JOINTS."""
    import functools
    from peppertrace.core.pepper import IMITATED_JOINTS, LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS
    from peppertrace.gui import bridge, panels, ros_bridge
    from peppertrace.gui.plots import JointPlots
    bridge.ARM_JOINTS = ros_bridge.ARM_JOINTS = IMITATED_JOINTS
    panels.JointPlots = functools.partial(
        JointPlots, joints=IMITATED_JOINTS,
        columns=(LEFT_ARM_JOINTS + ("HeadYaw", "LHand"), RIGHT_ARM_JOINTS + ("HeadPitch", "RHand")))


def _child(duration_s, out, plots=10):
    """Inside the GUI process: show the window, warm up, then measure."""
    if plots == 14:
        _fourteen_plots()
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
                       b.commanded.version, b.measured.version, window.feed.frames_shown,
                       window.plots.curves_drawn)
        if name == "end":
            app.quit()
    QTimer.singleShot(int(WARMUP_S * 1000), lambda: mark("start"))
    QTimer.singleShot(int((WARMUP_S + duration_s) * 1000), lambda: mark("end"))
    app.exec_()
    window.shutdown()
    window.close()
    window.deleteLater()  # widgets go before the QApplication, or exit may crash
    app.processEvents()
    (t0, c0, r0, a0, s0, f0, d0), (t1, c1, r1, a1, s1, f1, d1) = marks["start"], marks["end"]
    wall = t1 - t0
    Path(out).write_text(json.dumps({
        "wall_s": wall, "redraw_hz": (r1 - r0) / wall, "cpu_percent": 100 * (c1 - c0) / wall,
        "angles_hz": (a1 - a0) / wall, "states_hz": (s1 - s0) / wall,
        "feed_hz": (f1 - f0) / wall, "plots": len(window.plots.plots),
        "curves_per_redraw": (d1 - d0) / max(1, r1 - r0),
        "load": round(os.getloadavg()[0], 2)}))
    rospy.signal_shutdown("benchmark done")
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(description="GUI redraw rate and CPU benchmark")
    parser.add_argument("--duration", type=float, default=20.0)
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--out", help=argparse.SUPPRESS)
    parser.add_argument("--plots", type=int, choices=(10, 14), default=10,
                        help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        return _child(args.duration, args.out, args.plots)
    for row in bench_gui(args.duration):
        print(*row, sep="\t")
    return 0


if __name__ == "__main__":
    sys.exit(main())
