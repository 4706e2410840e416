"""`make demo` / `python -m peppertrace.showcase.run`: the whole system on a real recording, no robot.

Starts a private roscore (its own port, ROS_HOME and logs inside the report folder), records
the run's topics with `rosbag record`, runs launch/demo.launch (video driver on the sample
video of a real person, skeletal model, demonstration recorder, simulated Pepper through
CONNECT,sim, and the demo_script node's scripted sequence, or the GUI with --gui), then
writes the report: the recording's bags, angles.png, contact_sheet.png, quality.json,
quality.png (`peppertrace report`'s figures of the recording) and summary.json.
With --robot naoqi the simulated Pepper is its NAOqi face instead (peppertrace.io.naoqi_face,
a qi service on a free loopback port) and the recorder's naoqi handler drives it through
ALMotion: CONNECT,127.0.0.1,<port>; summary.json then holds the face's own report.
The last line of the output names summary.json.
"""
import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from datetime import datetime
from pathlib import Path

from peppertrace.paths import package_root

DEFAULT_VIDEO = Path(".cache") / "samples" / "pose2sim" / "videos" / "cam01.mp4"
# 60 frames of 60 fps video: one second, played over and over.
QUICK = {"video_max_frames": 60, "record_s": 2.0}
# The camera the sample clip stands for (launch/demo.launch's video_width, video_camera_fps):
# MediaPipe alone is measured on these very frames (showcase/baseline.py).
DEMO_WIDTH, CAMERA_FPS = 360, 30.0
BASELINE_S = {"quick": 2.0, "full": 8.0}


class DemoError(RuntimeError):
    pass


def say(text):
    print(f"[demo] {text}", flush=True)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def ros_env(out, port, root):
    env = dict(os.environ)
    venv_bin = root / ".venv" / "bin"
    env.update({
        "ROS_MASTER_URI": f"http://127.0.0.1:{port}",
        "ROS_IP": "127.0.0.1",
        "ROS_HOME": str(out / "ros_home"),
        "ROS_LOG_DIR": str(out / "logs"),
        "ROS_PACKAGE_PATH": os.pathsep.join(
            p for p in [str(root), env.get("ROS_PACKAGE_PATH", "/usr/share")] if p),
        "PYTHONUNBUFFERED": "1",
        "PYTHONPATH": os.pathsep.join(p for p in [str(root / "src"), env.get("PYTHONPATH", "")] if p),
    })
    if venv_bin.is_dir():
        env["PATH"] = f"{venv_bin}{os.pathsep}{env.get('PATH', '')}"
    env.pop("ROS_HOSTNAME", None)
    return env


def start(argv, env, log):
    """A child in its own session with its output in `log` (a pipe nobody reads blocks it)."""
    f = open(log, "w")
    return subprocess.Popen(argv, env=env, stdin=subprocess.DEVNULL, stdout=f,
                            stderr=subprocess.STDOUT, start_new_session=True)


def stop(proc, timeout=20):
    """SIGINT to the group (Ctrl-C), then SIGTERM, then SIGKILL."""
    for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 5), (signal.SIGKILL, 5)):
        if proc.poll() is not None:
            return proc.returncode
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return proc.poll()
        try:
            proc.wait(wait)
        except subprocess.TimeoutExpired:
            continue
    return proc.poll()


def wait_master(env, proc, timeout=30):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise DemoError(f"roscore exited with code {proc.returncode}: see its log")
        out = subprocess.run(["rosparam", "get", "/run_id"], env=env, capture_output=True)
        if out.returncode == 0:
            return
        time.sleep(0.2)
    raise DemoError(f"roscore did not answer within {timeout} s")


def follow(path, stop_event, marker="[Demo Script]"):
    """Print the scripted steps as they happen (lines of the launch log with `marker`)."""
    pos = 0
    while not stop_event.is_set():
        try:
            with open(path, errors="replace") as f:
                f.seek(pos)
                chunk = f.read()
                pos = f.tell()
        except OSError:
            chunk = ""
        for line in chunk.splitlines():
            if marker in line:
                print("  " + line[line.index(marker):], flush=True)
        stop_event.wait(0.2)


def record_run(env, bag, log):
    from peppertrace.showcase.report import RUN_BAG_TOPICS
    return start(["rosbag", "record", "--lz4", "-O", str(bag), *RUN_BAG_TOPICS], env, log)


def stop_rosbag(proc, bag, timeout=15):
    """SIGINT from Python (FACTS: a shell's SIGINT makes rosbag print a TypeError), then wait
    for the .active file to be renamed."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    deadline = time.monotonic() + timeout
    active = Path(str(bag) + ".active")
    while time.monotonic() < deadline and (proc.poll() is None or active.exists()):
        time.sleep(0.1)
    stop(proc, 2)
    if not Path(bag).exists():
        raise DemoError(f"rosbag record did not close {bag}: see {bag.parent / 'logs'}")


def start_naoqi_face(env, log, timeout=30):
    """The simulated Pepper's NAOqi face as a child process; returns (process, port)."""
    proc = start([sys.executable, "-m", "peppertrace.io.naoqi_face", "--port", "0"], env, log)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise DemoError(f"the NAOqi face exited with code {proc.returncode}: see {log}")
        for line in Path(log).read_text(errors="replace").splitlines():
            if line.startswith("NAOqi face on "):
                return proc, int(line.strip().rsplit(":", 1)[1])
        time.sleep(0.1)
    stop(proc)
    raise DemoError(f"the NAOqi face did not start within {timeout} s: see {log}")


def naoqi_face_report(port):
    """The face's own JSON report (what ALMotion received and did), or None."""
    try:
        from peppertrace.io.naoqi_face import REPORT_SERVICE, quiet_qi
        qi = quiet_qi()
        session = qi.Session()
        session.connect(f"tcp://127.0.0.1:{port}")
        report = json.loads(session.service(REPORT_SERVICE).report())
        session.close()
        return report
    except (RuntimeError, ImportError, ValueError) as exc:
        say(f"could not read the NAOqi face's report: {exc}")
        return None


def run(out, video, gui=False, quick=False, record_s=None, timeout_s=170, root=None,
        robot="sim"):
    """Run the demo into `out`; returns the summary dict (raises DemoError on failure).

    `robot`: sim (CONNECT,sim) or naoqi (the simulated Pepper's NAOqi face over qi)."""
    root = Path(root or package_root())
    video = Path(video)
    if not video.is_file():
        raise DemoError(f"the sample video {video} is missing: run `make setup` (it runs "
                        "scripts/fetch_sample.py) or pass --video <file>")
    out.mkdir(parents=True, exist_ok=True)
    (out / "logs").mkdir(exist_ok=True)
    port = free_port()
    env = ros_env(out, port, root)
    data = out / "bags"
    result_path = out / "script_result.json"
    run_bag = out / "run.bag"
    started = time.monotonic()
    say(f"private roscore on port {port}; logs in {out / 'logs'}")
    core = start(["roscore", "-p", str(port)], env, out / "logs" / "roscore.out")
    procs = []
    face_report = None
    from peppertrace.ros.node_cpu import CpuSampler
    from peppertrace.showcase.performance import NODES
    sampler = CpuSampler(NODES.values(), master_uri=env["ROS_MASTER_URI"])
    try:
        wait_master(env, core)
        sampler.start()
        recorder = record_run(env, run_bag, out / "logs" / "run_bag.out")
        procs.append(recorder)
        args = [f"video:={video.resolve()}", f"data_dir:={data}", f"result:={result_path}",
                f"gui:={'true' if gui else 'false'}", f"video_width:={DEMO_WIDTH}",
                f"video_camera_fps:={CAMERA_FPS:g}"]
        if robot == "naoqi":
            face, face_port = start_naoqi_face(env, out / "logs" / "naoqi_face.out")
            procs.append(face)
            say(f"the simulated Pepper's NAOqi face on tcp://127.0.0.1:{face_port}")
            args += ["robot:=naoqi", "robot_ip:=127.0.0.1", f"robot_port:={face_port}"]
        if quick:
            args.append(f"video_max_frames:={QUICK['video_max_frames']}")
            record_s = record_s or QUICK["record_s"]
        if record_s:
            args.append(f"record_s:={record_s}")
        launch_log = out / "logs" / "launch.out"
        check = subprocess.run(["roslaunch", "--files", "peppertrace", "demo.launch", *args],
                               env=env, capture_output=True, text=True, timeout=60)
        if check.returncode != 0:
            lines = [ln for ln in (check.stderr + check.stdout).splitlines() if ln.strip()]
            raise DemoError("launch/demo.launch does not resolve: "
                            + (lines[-1] if lines else f"roslaunch exit {check.returncode}"))
        say("roslaunch peppertrace demo.launch " + " ".join(args))
        launch = start(["roslaunch", "peppertrace", "demo.launch", *args], env, launch_log)
        procs.append(launch)
        done = threading.Event()
        printer = threading.Thread(target=follow, args=(launch_log, done), daemon=True)
        printer.start()
        try:
            if gui:
                say("the GUI is open: connect, demonstrate, record and replay; close the "
                    "window to end and get the report")
                launch.wait()
            else:
                launch.wait(timeout_s)
        except subprocess.TimeoutExpired:
            raise DemoError(f"the scripted sequence did not finish within {timeout_s} s: see "
                            f"{launch_log}") from None
        finally:
            stop(launch)
            done.set()
            printer.join(1)
        stop_rosbag(recorder, run_bag)
        if robot == "naoqi":
            face_report = naoqi_face_report(face_port)
    finally:
        sampler.stop()
        for p in procs:
            stop(p)
        stop(core)
    ran_s = time.monotonic() - started
    alone = _mediapipe_alone(video, root, quick)
    result = _script_result(result_path, gui, launch_log)
    paths = result.get("recording_paths") or _newest_recording(data)
    if not paths:
        raise DemoError("no recording was made, so there is nothing to report: in the GUI, "
                        f"RECORD and START_RECORD while demonstrating (logs: {launch_log})")
    from peppertrace.showcase.report import write_report
    summary = write_report(out, run_bag, paths, extra={
        "video": str(video), "run_s": round(ran_s, 1), "mode": "gui" if gui else "scripted",
        "recording": result.get("recording"), "robot": robot,
        **(_naoqi_figures(face_report) if robot == "naoqi" else {}),
        "recording_bags": [str(Path(p).relative_to(out)) if Path(p).is_relative_to(out)
                           else str(p) for p in paths],
        "script_ok": result.get("ok")})
    from peppertrace.showcase.performance import performance
    from peppertrace.showcase.report import read_run, rewrite_summary
    summary["performance"] = performance(summary, read_run(run_bag)["states"], sampler, alone)
    rewrite_summary(out, summary)
    return summary


def _mediapipe_alone(video, root, quick):
    """MediaPipe alone on the demo's frames, right after the run (None if it cannot run)."""
    from peppertrace.core import skeletal_config
    from peppertrace.showcase.baseline import camera_frames_of, mediapipe_alone
    try:
        model = skeletal_config.load(str(root / "config" / "skeletal_model.yaml"))["model"]
        frames = camera_frames_of(video, DEMO_WIDTH, CAMERA_FPS,
                                  QUICK["video_max_frames"] if quick else None)
        say(f"MediaPipe alone on the same {len(frames)} frames at {CAMERA_FPS:g} fps ...")
        return mediapipe_alone(frames, model, CAMERA_FPS,
                               BASELINE_S["quick" if quick else "full"])
    except Exception as exc:  # noqa: BLE001 - the demo's report stands without it
        say(f"could not measure MediaPipe alone: {type(exc).__name__}: {exc}")
        return None


def _naoqi_figures(report):
    """Through NAOqi there is no /pepper_sim/report: the face's own counts stand in."""
    report = report or {}
    return {"naoqi_face": report, "commands_clamped": report.get("clamped_angles"),
            "commands_refused": report.get("refused_calls")}


def _script_result(path, gui, log):
    if gui:
        return json.loads(path.read_text()) if path.exists() else {}
    if not path.exists():
        raise DemoError(f"the demo_script node wrote no result: see {log}")
    result = json.loads(path.read_text())
    if not result.get("ok"):
        raise DemoError(f"the scripted sequence failed: {result.get('message')} (see {log})")
    return result


def _newest_recording(data):
    from peppertrace.core import recordings as lib
    best = None
    for demo in sorted(p for p in Path(data).glob("*") if p.is_dir()):
        for rec in lib.recordings_in(demo):
            if not rec.active and (best is None or rec.index > best.index):
                best = rec
    return [str(p) for p in best.paths] if best else []


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m peppertrace.showcase.run", description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", help="report folder (default report/demo-<timestamp>)")
    parser.add_argument("--video", help=f"video of a person (default {DEFAULT_VIDEO})")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--gui", action="store_true", help="open the GUI instead of the script")
    mode.add_argument("--headless", action="store_true", help="the scripted sequence (default)")
    parser.add_argument("--quick", action="store_true",
                        help="one second of video, two seconds recorded (tests)")
    parser.add_argument("--record-s", type=float, help="seconds to record (default: the script's)")
    parser.add_argument("--robot", choices=("sim", "naoqi"), default="sim",
                        help="sim: CONNECT,sim; naoqi: the simulated Pepper's NAOqi face, "
                             "driven by the naoqi robot handler over qi")
    args = parser.parse_args(argv)
    root = package_root()
    out = Path(args.out or root / "report" / f"demo-{datetime.now():%Y%m%d-%H%M%S}").resolve()
    video = Path(args.video) if args.video else root / DEFAULT_VIDEO
    try:
        summary = run(out, video, gui=args.gui, quick=args.quick, record_s=args.record_s,
                      root=root, robot=args.robot)
    except DemoError as exc:
        say(f"FAILED: {exc}")
        return 1
    keys = ("frames", "tracked_frames", "fps", "latency_ms_p50", "latency_ms_p95",
            "commands_published", "commands_clamped", "commands_refused",
            "replay_tracking_error_deg")
    for k in keys:
        v = summary.get(k)
        say(f"  {k:28s} {v:.1f}" if isinstance(v, float) else f"  {k:28s} {v}")
    from peppertrace.showcase.performance import lines
    for line in lines(summary.get("performance") or {}):
        say(line)
    what = ("the GUI session" if args.gui else
            f"connected to the simulated Pepper{' through NAOqi' if args.robot == 'naoqi' else ''}, "
            "demonstrated, recorded "
            f"{summary['recording']}, replayed it, disconnected")
    say(f"Done in {summary['run_s']:.0f} s on {Path(summary['video']).name} (a real person, "
        f"through MediaPipe and the real nodes): {what}.")
    say(f"Report in {out}: bags/ (the recording), run.bag, angles.png, contact_sheet.png, "
        f"quality.json, quality.png, logs/")
    print(out / "summary.json", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
