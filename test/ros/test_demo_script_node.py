"""The demo_script node against the real recorder: a failed wait ends it with a clear message."""
import json
import subprocess
import sys

import pytest

from helpers import REPO, node_env, roslaunch, stop

pytestmark = pytest.mark.ros


def test_a_failed_wait_names_the_step_and_the_recorders_error(roscore, tmp_path):
    script = tmp_path / "script.yaml"
    script.write_text("timeout_s: 3\nsteps:\n"
                      "  - send: LIST_DEMOS\n"
                      "  - send: START_REPLAY,no_such_demo\n"
                      "  - wait_replay_end: {}\n")
    result = tmp_path / "result.json"
    recorder = roslaunch(roscore, "demonstration_recorder.launch", f"data_dir:={tmp_path / 'd'}")
    try:
        proc = subprocess.run(
            [sys.executable, str(REPO / "nodes" / "demo_script"), f"_script:={script}",
             f"_result:={result}"], env=node_env(roscore), capture_output=True, text=True,
            timeout=60)
    finally:
        stop(recorder)
    assert proc.returncode == 1, proc.stdout[-2000:] + proc.stderr[-2000:]
    outcome = json.loads(result.read_text())
    assert not outcome["ok"]
    message = outcome["message"]
    assert message.startswith("step 3 failed: timed out after 3 s waiting for the replay to start")
    assert "Player_Stopped" in message                        # the states it saw instead
    assert "no_such_demo" in message                          # the recorder's own error
    assert [s["step"] for s in outcome["steps"]] == [1, 2]


def test_a_bad_script_exits_2(roscore, tmp_path):
    script = tmp_path / "script.yaml"
    script.write_text("steps:\n  - send: CONNEKT\n")
    result = tmp_path / "result.json"
    proc = subprocess.run([sys.executable, str(REPO / "nodes" / "demo_script"),
                           f"_script:={script}", f"_result:={result}"], env=node_env(roscore),
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert "step 1" in json.loads(result.read_text())["message"]
