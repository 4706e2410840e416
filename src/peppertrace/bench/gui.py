"""GUI benchmark: redraw rate and CPU use of the GUI process with joint traffic flowing.

A private roscore, a publisher process (peppertrace.bench.gui_feed: 30 Hz commanded arm
angles and head/hand controller commands, 50 Hz joint states, the skeletal feed at 15 fps) and
the real MainWindow in its own process (offscreen Qt, fed through its RosBridge's subscribers
as in `make demo`) at 30 redraws/s with 10-s windows, the stick figure and the feed. Two rows:
- the window as it is: the ten arm plots and the four head/hand plots, commanded and
  measured curves for every joint;
- the ten arm plots the issue names: the head/hand plots hidden and not commanded.
Measured by the GUI process itself over `duration_s` after a warm-up: CPU time of all its
threads / wall time, with the machine's load beside it (CPU time hardly depends on it).
`python -m peppertrace.bench.gui [--duration 20] [--profile FILE]` prints the rows
(--profile: a cProfile of the whole window's Qt thread, for `python -m pstats FILE`).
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


def bench_gui(duration_s=20.0, profile=None):
    """Rows (name, value, unit, target): redraws per second and CPU % of one core, for the
    whole window (14 plots) and with the ten arm plots only."""
    return (_bench(duration_s, "window", profile)
            + _bench(duration_s, "arms")[1:3])


def _bench(duration_s, layout, profile=None):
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
                 str(duration_s + WARMUP_S + 15)] + (["--arms-only"] if layout == "arms" else []),
                env=env, stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL)
            procs.append(feed)
            out = Path(tmp) / "gui.json"
            gui = subprocess.run(
                [sys.executable, "-m", "peppertrace.bench.gui", "--child", "--duration",
                 str(duration_s), "--out", str(out), "--layout", layout]
                + (["--profile", str(profile)] if profile else []), env=env,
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
        ("gui_cpu_qt_thread (drawing; the rest is rospy's threads)",
         round(r["qt_percent"], 1), "% of one core", None),
        ("gui_curves_drawn_per_redraw", round(r["curves_per_redraw"], 1), "curves", None),
        # The plots' still picture (gui.plot_canvas), drawn again when a highlight changes.
        ("gui_plot_pictures_drawn", round(r["pictures_hz"], 2), "per s", None),
        ("gui_angles_received", round(r["angles_hz"], 1), "msgs/s", None),
        ("gui_joint_states_received", round(r["states_hz"], 1), "msgs/s", None),
    ]


def _child(duration_s, out, layout="window", profile=None):
    """Inside the GUI process: show the window, warm up, then measure."""
    import rospy
    from PyQt5.QtCore import QTimer
    from PyQt5.QtWidgets import QApplication

    from peppertrace.gui.app import create_window
    from peppertrace.gui.config import load_gui_config

    rospy.init_node("gui_bench", anonymous=True, disable_signals=True)
    app = QApplication(sys.argv[:1])
    window = create_window(load_gui_config(None))
    if layout == "arms":
        window.part_plots.hide()
    window.show()
    marks = {}
    profiler = None
    if profile:
        import cProfile
        profiler = cProfile.Profile()

    def mark(name):
        b = window.bridge
        marks[name + "_qt"] = time.thread_time()
        marks[name] = (time.monotonic(), time.process_time(), window.redraw_count,
                       b.commanded.version, b.measured.version, window.feed.frames_shown,
                       window.plots.curves_drawn + window.part_plots.curves_drawn,
                       window.plots.pictures_drawn + window.part_plots.pictures_drawn)
        if profiler is not None:
            profiler.enable() if name == "start" else profiler.disable()
        if name == "end":
            marks["plots"] = sum(len(p.plots) for p in (window.plots, window.part_plots)
                                 if p.isVisible())
            app.quit()
    QTimer.singleShot(int(WARMUP_S * 1000), lambda: mark("start"))
    QTimer.singleShot(int((WARMUP_S + duration_s) * 1000), lambda: mark("end"))
    app.exec_()
    window.shutdown()
    window.close()
    window.deleteLater()  # widgets go before the QApplication, or exit may crash
    app.processEvents()
    if profiler is not None:
        profiler.dump_stats(profile)
    (t0, c0, r0, a0, s0, f0, d0, p0), (t1, c1, r1, a1, s1, f1, d1, p1) = (marks["start"],
                                                                      marks["end"])
    wall = t1 - t0
    Path(out).write_text(json.dumps({
        "wall_s": wall, "redraw_hz": (r1 - r0) / wall, "cpu_percent": 100 * (c1 - c0) / wall,
        "qt_percent": 100 * (marks["end_qt"] - marks["start_qt"]) / wall,
        "angles_hz": (a1 - a0) / wall, "states_hz": (s1 - s0) / wall,
        "feed_hz": (f1 - f0) / wall,
        "plots": marks["plots"],
        "curves_per_redraw": (d1 - d0) / max(1, r1 - r0),
        "pictures_hz": (p1 - p0) / wall,
        "load": round(os.getloadavg()[0], 2)}))
    rospy.signal_shutdown("benchmark done")
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(description="GUI redraw rate and CPU benchmark")
    parser.add_argument("--duration", type=float, default=20.0)
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--out", help=argparse.SUPPRESS)
    parser.add_argument("--layout", choices=("window", "arms"), default="window",
                        help=argparse.SUPPRESS)
    parser.add_argument("--profile", help="write a cProfile of the whole window to this file")
    args = parser.parse_args(argv)
    if args.child:
        return _child(args.duration, args.out, args.layout, args.profile)
    for row in bench_gui(args.duration, args.profile and os.path.abspath(args.profile)):
        print(*row, sep="\t")
    return 0


if __name__ == "__main__":
    sys.exit(main())
