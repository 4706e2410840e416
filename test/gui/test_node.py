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
    env.update({"QT_QPA_PLATFORM": "offscreen", "PEPPERTRACE_PYTHON": sys.executable,
                "PYTHONPATH": str(REPO / "src"), "HOME": str(tmp_path)})
    return env


def test_unit_test_launch_presses_every_button(roscore, tmp_path):
    out = subprocess.run(
        ["roslaunch", str(REPO / "launch" / "demonstration_gui.launch"), "unit_test:=true",
         "step_s:=0.25"],
        env=node_env(roscore, tmp_path), capture_output=True, text=True, timeout=90)
    log = out.stdout + out.stderr
    for name in ("CONNECT", "DISCONNECT", "START_DEMONSTRATE", "STOP_DEMONSTRATE",
                 "START_RECORD", "STOP_RECORD", "START_REPLAY", "STOP_REPLAY", "BROWSE",
                 "CLEAR"):
        assert f"Testing {name} button..." in log
    assert "Publishing on /gui/commands: CONNECT,127.0.0.1,9559" in log
    assert "Publishing on /gui/commands: RECORD[estimated_angles,measured_angles]" in log
    assert "File dialog opened in" in log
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
    assert "'redraw_hz' must be float" in out.stdout + out.stderr
