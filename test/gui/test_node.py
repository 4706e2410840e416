"""The demonstration_gui node as a process: the spec's unit-test launch, and a clean Ctrl+C."""
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
pytestmark = [pytest.mark.gui, pytest.mark.ros]


def node_env(roscore, tmp_path):
    env = dict(roscore)
    # No PYTHONPATH and no launch-prefix: nodes/_bootstrap.py finds the sources and a python
    # with rospy, whichever python3 is first on PATH.
    env.pop("PYTHONPATH", None)
    env.update({"QT_QPA_PLATFORM": "offscreen", "HOME": str(tmp_path)})
    return env


@pytest.mark.parametrize("args, connect, data_dir", [
    ([], "CONNECT,sim,9559", "{home}/peppertrace_demos"),
    (["robot_ip:=172.29.111.230", "robot_port:=5995", "data_dir:={home}/my_demos"],
     "CONNECT,172.29.111.230,5995", "{home}/my_demos"),
], ids=["config", "launch-args"])
def test_unit_test_launch_presses_every_button(roscore, tmp_path, args, connect, data_dir):
    home = str(tmp_path)
    out = subprocess.run(
        ["roslaunch", str(REPO / "launch" / "demonstration_gui.launch"), "unit_test:=true",
         "step_s:=0.25", *[a.format(home=home) for a in args]],
        env=node_env(roscore, tmp_path), capture_output=True, text=True, timeout=90)
    log = out.stdout + out.stderr
    for name in ("CONNECT", "DISCONNECT", "START_DEMONSTRATE", "STOP_DEMONSTRATE",
                 "START_RECORD", "STOP_RECORD", "START_REPLAY", "STOP_REPLAY", "BROWSE",
                 "CLEAR"):
        assert f"Testing {name} button..." in log
    assert f"Publishing on /gui/commands: {connect}\n" in log, log[-3000:]
    assert "Publishing on /gui/commands: RECORD[estimated_angles,measured_angles]" in log
    assert f"File dialog opened in {data_dir.format(home=home)};" in log
    assert "All tests completed." in log, log[-3000:]
    assert "Unit test failed" not in log and "Traceback" not in log
    assert "process has finished cleanly" in log


def test_ctrl_c_closes_cleanly(roscore, tmp_path):
    proc = subprocess.Popen(
        [sys.executable, str(REPO / "nodes" / "demonstration_gui"),
         "__name:=gui_sigint_test"],
        env=node_env(roscore, tmp_path), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
        text=True)
    try:
        lines = []
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            line = proc.stdout.readline()
            lines.append(line)
            if "Performing Unit Test: False" in line or not line:
                break
        assert any("Performing Unit Test: False" in x for x in lines), "".join(lines)
        time.sleep(1.0)
        proc.send_signal(signal.SIGINT)
        rest, _ = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, "".join(lines) + rest
    assert "Traceback" not in rest and "Error" not in rest, rest


def test_bad_config_is_refused_with_a_message(roscore, tmp_path):
    bad = tmp_path / "gui.yaml"
    bad.write_text("redraw_hz: fast\n")
    out = subprocess.run(
        [sys.executable, str(REPO / "nodes" / "demonstration_gui"), "__name:=gui_bad_config",
         f"_config:={bad}"],
        env=node_env(roscore, tmp_path), capture_output=True, text=True, timeout=30)
    assert out.returncode == 2
    assert "key 'redraw_hz' must be a number" in out.stdout + out.stderr


def test_bad_port_argument_is_refused_with_a_message(roscore, tmp_path):
    out = subprocess.run(
        [sys.executable, str(REPO / "nodes" / "demonstration_gui"), "__name:=gui_bad_port",
         "_robot_port:=95x9"],
        env=node_env(roscore, tmp_path), capture_output=True, text=True, timeout=30)
    assert out.returncode == 2
    assert "robot_port:=95x9 is not a port" in out.stdout + out.stderr
