"""`peppertrace export` / `report` on a real recording: the Pose2Sim sample run through
`peppertrace offline`, written to every format, the Choregraphe script played with the
project's Python on the simulated Pepper's NAOqi face (real qi on loopback)."""
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import rosbag

from peppertrace.apps import cli, offline
from peppertrace.core import bezier
from peppertrace.core import gesture_formats as fmt
from peppertrace.core.gesture import lead_in_time
from peppertrace.core.pepper import IMITATED_JOINTS, joint_limits, max_velocity
from peppertrace.io.naoqi_face import serve
from peppertrace.ros.gesture_source import load_motion

REPO = Path(__file__).resolve().parents[2]
VIDEO = REPO / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"
TOL = math.radians(2.0)
ARM_TOPICS = ("/pepper_dcm/LeftArm_controller/command", "/pepper_dcm/RightArm_controller/command")


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    """offline's output folder for the sample (its 100 frames), and a library holding it as
    the recorder names it: wave/demo_1 (all of it) and wave/demo_2 (its first half)."""
    assert VIDEO.exists(), "run 'make setup' (scripts/fetch_sample.py) for the sample video"
    out = tmp_path_factory.mktemp("offline")
    summary = offline.process(str(VIDEO), str(out), max_frames=100)
    assert summary["tracked_frames"] > 50
    library = tmp_path_factory.mktemp("library")
    demo = library / "wave"
    demo.mkdir()
    with rosbag.Bag(str(out / "trajectory.bag")) as bag:
        messages = list(bag.read_messages(topics=list(ARM_TOPICS)))
    half = messages[0][2].to_sec() + 0.5 * (messages[-1][2].to_sec() - messages[0][2].to_sec())
    for index, keep in ((1, messages), (2, [m for m in messages if m[2].to_sec() <= half])):
        for topic in ARM_TOPICS:
            name = f"demo_{index}_{topic.strip('/').replace('/', '_')}.bag"
            with rosbag.Bag(str(demo / name), "w") as bag:
                for t, msg, stamp in keep:
                    if t == topic:
                        bag.write(t, msg, stamp)
    return {"dir": out, "bag": out / "trajectory.bag", "library": library,
            "summary": summary}


def export(*argv):
    return cli.main(["export", *map(str, argv)])


def bezier_call_curves(names, times, keys):
    """{joint: (times, angles, slopes)} from angleInterpolationBezier's arguments, checking
    that the handles are Bezier (type 3) thirds of the gaps, as Choregraphe writes them."""
    out = {}
    for name, t, k in zip(names, times, keys):
        t = np.array(t, float)
        angles = np.array([key[0] for key in k])
        left = np.array([key[1] for key in k])
        right = np.array([key[2] for key in k])
        assert np.all(left[:, 0] == 3) and np.all(right[:, 0] == 3)
        gaps = np.diff(np.concatenate([[0.0], t]))
        np.testing.assert_allclose(left[:, 1], -gaps / 3, atol=2e-6)
        np.testing.assert_allclose(right[:-1, 1], np.diff(t) / 3, atol=2e-6)
        slopes = right[:, 2] / right[:, 1]
        np.testing.assert_allclose(left[:, 2], -slopes * gaps / 3, atol=2e-5)  # 6 decimals
        out[name] = (t, angles, slopes)
    return out


def assert_one_bezier_call(calls):
    """One angleInterpolationBezier and nothing else; the face records its own delegation
    to angleInterpolation (the key angles at the key times) right after it."""
    assert [c[1] for c in calls][:1] == ["angleInterpolationBezier"]
    names, times, keys = calls[0][2]
    rest = calls[1:]
    assert [c[1] for c in rest] in ([], ["angleInterpolation"])
    if rest:
        assert rest[0][2][0] == names
        assert rest[0][2][1] == [[k[0] for k in ks] for ks in keys]


def assert_plays_the_recording(curves, bag):
    motion, _, _, _ = load_motion(bag, "/nonexistent")
    # offline's trajectory.bag commands the head and hands too (issue 16).
    assert sorted(curves) == sorted(IMITATED_JOINTS) == sorted(motion.names)
    lead = lead_in_time(motion.names, 1.0)
    for name, (t, q, m) in curves.items():
        assert t[0] > 0 and np.all(np.diff(t) > 0), name
        lo, hi = joint_limits(name)
        assert np.all(q >= lo) and np.all(q <= hi), name
        peak = bezier.segment_peak_speeds(t, q, m)
        assert np.all(peak <= max_velocity(name) * (1 + 1e-4)), name
        st, sq = motion.tracks[name]
        err = np.abs(bezier.evaluate(t, q, m, st + lead) - sq)
        assert err.max() <= TOL + 1e-5, (name, math.degrees(err.max()))


def test_every_format_from_the_real_recording(recording, tmp_path, capsys):
    bag = recording["bag"]
    for f in fmt.FORMATS:
        assert export(bag, "--format", f, "--out", tmp_path / f"wave{fmt.EXTENSIONS[f]}") == 0
    err = capsys.readouterr().err
    # offline's commands are under half Pepper's speed: nothing to re-time at full speed.
    assert "re-timed" not in err and err.count("wrote") == 4
    doc = json.loads((tmp_path / "wave.json").read_text())
    assert sorted(doc["names"]) == sorted(IMITATED_JOINTS)
    rows = (tmp_path / "wave.csv").read_text().splitlines()
    assert rows[0].split(",") == list(fmt.CSV_COLUMNS)
    assert len(rows) - 1 == sum(len(t) for t in doc["times"])
    # The .qianim read back (checked as libalmath checks it) follows the recording.
    curves = fmt.read_qianim((tmp_path / "wave.qianim").read_text())
    motion, _, _, _ = load_motion(bag, "/nonexistent")
    lead = lead_in_time(motion.names, 1.0)
    assert list(curves) == doc["names"]
    for i, name in enumerate(doc["names"]):
        c = curves[name]
        np.testing.assert_allclose(c["values"], doc["angles"][i], atol=1e-6)
        np.testing.assert_allclose(np.array(c["frames"]) / c["fps"], doc["times"][i],
                                   atol=0.5 / c["fps"] + 1e-6)
        st, sq = motion.tracks[name]
        qerr = np.abs(fmt.evaluate_qianim_curve(c, st + lead) - sq)
        assert qerr.max() <= TOL * (1 + fmt.QIANIM_SHIFT_SHARE) + 1e-5
    # Keyframe reduction: far fewer keys than commands.
    assert sum(len(t) for t in doc["times"]) < 0.5 * sum(len(t) for t, _ in motion.tracks.values())


def test_choregraphe_script_plays_on_the_naoqi_face(recording, tmp_path):
    script = tmp_path / "gesture.py"
    assert export(recording["bag"], "--format", "choregraphe", "--out", script) == 0
    face = serve()
    try:
        run = subprocess.run([sys.executable, str(script), "--ip", "127.0.0.1", "--port",
                              str(face.port)], capture_output=True, text=True, timeout=120)
        assert run.returncode == 0, run.stderr
        calls = face.calls("ALMotion")
    finally:
        face.close()
    assert_one_bezier_call(calls)
    names, times, keys = calls[0][2]
    assert_plays_the_recording(bezier_call_curves(names, times, keys), recording["bag"])
    # Importable: an app takes the lists without playing anything.
    code = (f"import importlib.util as u; s = u.spec_from_file_location('g', {str(script)!r}); "
            "m = u.module_from_spec(s); s.loader.exec_module(m); "
            "print(len(m.names), len(m.times), len(m.keys))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=60)
    assert out.stdout.split() == ["14", "14", "14"], out.stderr


def test_play_option_plays_the_gesture(recording, tmp_path, capsys):
    face = serve()
    try:
        assert export(recording["bag"], "--format", "json", "--out", tmp_path / "g.json",
                      "--play", f"127.0.0.1:{face.port}") == 0
        calls = face.calls("ALMotion")
    finally:
        face.close()
    assert_one_bezier_call(calls)
    assert_plays_the_recording(bezier_call_curves(*calls[0][2]), recording["bag"])
    assert "played it on tcp://127.0.0.1:" in capsys.readouterr().err


def test_library_reference_trim_and_speed(recording, tmp_path, capsys):
    lib = recording["library"]
    out = tmp_path / "g.json"
    motion, _, _, _ = load_motion(recording["bag"], "/nonexistent")
    lead = lead_in_time(motion.names, 1.0)
    t = motion.tracks["LShoulderPitch"][0]
    # Half speed: nothing is too fast, so the duration is exactly the trimmed part doubled.
    assert export("wave/demo_1", "--data-dir", lib, "--format", "json", "--out", out,
                  "--start", 0.3, "--end", 1.2, "--speed", 0.5) == 0
    kept = t[(t >= 0.3 - 1e-9) & (t <= 1.2 + 1e-9)]
    doc = json.loads(out.read_text())
    assert doc["duration_s"] == pytest.approx(lead + (kept[-1] - kept[0]) / 0.5, abs=1e-5)
    # `wave` is the newest recording: demo_2, the first half.
    assert export("wave", "--data-dir", lib, "--format", "json", "--out", out) == 0
    half = json.loads(out.read_text())["duration_s"] - lead
    assert half == pytest.approx(motion.duration / 2, abs=0.05)
    # Three times as fast is over Pepper's maximum in places: re-timed, with a warning.
    capsys.readouterr()
    assert export("wave/demo_1", "--data-dir", lib, "--format", "json", "--out", out,
                  "--speed", 3) == 0
    assert "re-timed" in capsys.readouterr().err
    fast = json.loads(out.read_text())
    assert fast["duration_s"] - lead > motion.duration / 3
    for name, times, angles in zip(fast["names"], fast["times"], fast["angles"]):
        assert np.all(np.diff(times) > 0)
        assert np.all(np.abs(np.diff(angles)) / np.diff(times) <= max_velocity(name) + 1e-3)


def test_report_of_the_real_recording(recording, tmp_path):
    assert cli.main(["report", str(recording["dir"]), "--out", str(tmp_path / "q")]) == 0
    q = json.loads((tmp_path / "q" / "quality.json").read_text())
    s = recording["summary"]
    assert q["tracked_share"] == pytest.approx(s["tracked_frames"] / s["frames"])
    assert q["commands"] == s["tracked_frames"]
    # The skeletal pipeline counted its speed-limited commands itself: the report finds them
    # in the commands alone.
    assert abs(q["speed_limited_commands"] - s["speed_limited"]) <= 2
    assert set(q["joints"]) == set(IMITATED_JOINTS)
    for name, j in q["joints"].items():
        lo, hi = joint_limits(name)
        assert lo <= j["min"] <= j["max"] <= hi
        assert 0 <= j["time_at_limit_share"] <= 1
        assert 0 < j["max_speed_rad_s"] <= max_velocity(name)
    assert all(v is None or v < 0 for v in q["smoothness_ldlj"].values())
    import cv2
    img = cv2.imread(str(tmp_path / "q" / "quality.png"))
    assert img is not None and img.shape[0] > 400


def one_error_line(capsys, command="export"):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"peppertrace {command}: error: "), err
    assert "Traceback" not in err[0]
    return err[0]


def test_bad_inputs_exit_non_zero_with_one_clear_line(recording, tmp_path, capsys):
    out = tmp_path / "g.py"
    bag = recording["bag"]
    assert export(tmp_path / "missing.bag", "--format", "choregraphe", "--out", out) == 2
    assert "no such file" in one_error_line(capsys)
    garbage = tmp_path / "broken.bag"
    garbage.write_bytes(b"not a bag at all" * 10)
    assert export(garbage, "--format", "json", "--out", out) == 2
    assert "cannot read" in one_error_line(capsys)
    states = tmp_path / "states.bag"
    from sensor_msgs.msg import JointState
    import rospy
    with rosbag.Bag(str(states), "w") as b:
        b.write("/joint_states", JointState(name=["LShoulderPitch"], position=[0.1]),
                rospy.Time(1))
    assert export(states, "--format", "json", "--out", out) == 2
    assert "no arm commands" in one_error_line(capsys)
    assert export(bag, "--format", "json", "--out", out, "--start", 2, "--end", 1) == 2
    assert "--start 2 is not before --end 1" in one_error_line(capsys)
    for speed in (0, -1):
        assert export(bag, "--format", "json", "--out", out, "--speed", speed) == 2
        assert "--speed" in one_error_line(capsys)
    assert export("nosuchdemo/demo_4", "--data-dir", recording["library"], "--format", "json",
                  "--out", out) == 2
    assert "no recording" in one_error_line(capsys)
    assert export(bag, "--format", "json", "--out", out, "--play", "robot") == 2
    assert "IP:PORT" in one_error_line(capsys)
    assert export(bag, "--format", "json", "--out", tmp_path / "no" / "dir" / "g.json") == 2
    assert "does not exist" in one_error_line(capsys)
    assert cli.main(["report", str(states), "--out", str(tmp_path / "r")]) == 2
    assert "no arm commands" in one_error_line(capsys, "report")
    # From a shell too: the installed command, one line, no traceback.
    run = subprocess.run([str(Path(sys.executable).with_name("peppertrace")), "export",
                          str(garbage), "--format", "qianim", "--out", str(out)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and "cannot read" in lines[0], run.stderr
