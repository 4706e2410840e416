"""Every kind of statechart mistake fails at load with one line naming file, path and name."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from peppertrace.core.demonstration import DemonstrationModel
from peppertrace.core.statechart.loader import StatechartError, load_chart
from peppertrace.paths import demonstration_chart

GOOD = demonstration_chart().read_text()


def write(tmp_path, text, name="demonstration.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def error_for(tmp_path, text):
    path = write(tmp_path, text)
    with pytest.raises(StatechartError) as info:
        load_chart(path, DemonstrationModel)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(str(path) + ": ")
    return message


def test_the_shipped_chart_loads():
    chart = load_chart(demonstration_chart(), DemonstrationModel)
    assert chart.regions == ("PepperTrace_Logger", "PepperTrace_Player", "PepperTrace_Robot")
    assert "PepperTrace_Robot_Connected_Demonstrating_Tracking" in chart.state_names


def test_unknown_on_enter_callback(tmp_path):
    msg = error_for(tmp_path, GOOD.replace("on_enter: begin_recording", "on_enter: start_recordin"))
    assert msg.endswith("states.PepperTrace.parallel.Logger.children.Recording: on_enter "
                        "'start_recordin' is not a method of DemonstrationModel")


def test_unknown_guard(tmp_path):
    msg = error_for(tmp_path, GOOD.replace("conditions: replay_allowed", "conditions: may_replay"))
    assert "Player.transitions[0]: conditions 'may_replay' is not a method" in msg


def test_unknown_target_state(tmp_path):
    msg = error_for(tmp_path, GOOD.replace("dest: Connecting}", "dest: Conecting}"))
    assert "Robot.transitions[0]: dest 'Conecting' is not a state here" in msg


def test_undeclared_trigger(tmp_path):
    msg = error_for(tmp_path, GOOD.replace("{trigger: person_found,", "{trigger: person_seen,"))
    assert "trigger 'person_seen' is not declared under 'triggers'" in msg


def test_bad_indentation(tmp_path):
    msg = error_for(tmp_path, GOOD.replace("          - name: Recording\n",
                                           "          - name: Recording\n     bad: [\n"))
    assert "line " in msg and "column " in msg and "indentation" in msg


def test_initial_not_a_child(tmp_path):
    msg = error_for(tmp_path, GOOD.replace("initial: Idle", "initial: Sleeping"))
    assert "initial 'Sleeping' is not one of its children" in msg


def test_unknown_key(tmp_path):
    msg = error_for(tmp_path, GOOD.replace("on_exit: end_replay", "on_exit: end_replay\n            onenter: x"))
    assert "unknown key(s) ['onenter']" in msg


def test_state_name_with_separator(tmp_path):
    msg = error_for(tmp_path, GOOD.replace("name: PersonLost", "name: Person_Lost"))
    assert "'Person_Lost' must be CamelCase" in msg


def test_callback_named_like_a_trigger(tmp_path):
    msg = error_for(tmp_path, GOOD.replace("after: show_demos", "after: list_demos"))
    assert "'list_demos' is also a trigger name" in msg


def test_hint_for_unknown_state(tmp_path):
    msg = error_for(tmp_path, GOOD.replace("Robot_Connecting: a connection", "Robot_Conecting: a connection"))
    assert "triggers.connect.hints: 'Robot_Conecting' is not a state" in msg


def test_missing_file(tmp_path):
    with pytest.raises(StatechartError, match="cannot read the statechart"):
        load_chart(tmp_path / "nope.yaml", DemonstrationModel)


def test_chart_is_plain_data():
    # safe_load only: a Python tag must not build objects.
    with pytest.raises(yaml.YAMLError):
        yaml.safe_load("!!python/object/apply:os.system ['true']")


def test_cli_reports_one_line_and_no_traceback(tmp_path):
    charts = tmp_path / "charts"
    charts.mkdir()
    write(charts, GOOD.replace("dest: Connecting}", "dest: Nowhere}"))
    out = subprocess.run([sys.executable, "-m", "peppertrace.apps.cli", "statecharts", "check",
                          "--charts", str(charts), "--out", str(tmp_path / "d")],
                         capture_output=True, text=True)
    assert out.returncode == 2
    assert "Traceback" not in out.stderr
    assert out.stderr.strip().count("\n") == 0
    assert "dest 'Nowhere' is not a state here" in out.stderr


def test_registry_loads_the_model_the_caller_registers(tmp_path):
    from peppertrace.apps.cli import DEFAULT_MODEL, MODELS
    from peppertrace.core.statechart.registry import load_any

    chart = load_any(demonstration_chart(), MODELS, DEFAULT_MODEL)
    assert chart.model == "DemonstrationModel" and chart.path == demonstration_chart()
    with pytest.raises(StatechartError, match="unknown model 'DemonstrationModel'; known: \\[\\]"):
        load_any(demonstration_chart(), {}, DEFAULT_MODEL)


def test_duplicate_keys_and_non_utf8_are_refused(tmp_path):
    doubled = GOOD.replace("    label: list the recorded demonstrations\n",
                           "    label: list the recorded demonstrations\n    label: twice\n", 1)
    assert doubled != GOOD
    msg = error_for(tmp_path, doubled)
    assert "duplicate key 'label'" in msg and "line" in msg
    path = tmp_path / "latin1.yaml"
    path.write_bytes(GOOD.encode() + b"# caf\xe9\n")
    with pytest.raises(StatechartError, match="not UTF-8"):
        load_chart(path, DemonstrationModel)
