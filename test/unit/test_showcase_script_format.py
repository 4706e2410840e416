"""The demo script format: the default script loads, bad scripts name the step and the fix."""
import pytest

from peppertrace.core.showcase_script import (ScriptError, fill, load_script, newest_recording,
                                          parse_script, state_active)
from peppertrace.paths import config_dir


def test_default_script_runs_the_whole_sequence():
    script = load_script(config_dir() / "demo_script.yaml")
    actions = [(s.action, s.value) for s in script.steps]
    sent = [v for a, v in actions if a == "send"]
    assert sent[0] == "CONNECT,{robot},{port}" and sent[-1] == "DISCONNECT"
    order = ["START_DEMONSTRATE", "RECORD[", "START_RECORD", "STOP_RECORD", "STOP_DEMONSTRATE",
             "START_REPLAY"]
    positions = [next(i for i, v in enumerate(sent) if v.startswith(o)) for o in order]
    assert positions == sorted(positions)
    assert ("wait_s", 8.0) in actions
    assert any(a == "find_recording" for a, _ in actions)
    assert any(a == "wait_replay_end" for a, _ in actions)


def test_overrides_replace_defaults():
    script = load_script(config_dir() / "demo_script.yaml", {"record_s": 2})
    assert ("wait_s", 2.0) in [(s.action, s.value) for s in script.steps]


@pytest.mark.parametrize("steps, words", [
    ([{"send": "CONNEKT,sim"}], ["step 1", "unknown command"]),
    ([{"send": "DISCONNECT"}, {"wait_s": 0}], ["step 2", "more than 0"]),
    ([{"jump": 1}], ["exactly one of"]),
    ([{"send": "DISCONNECT", "wait_s": 1}], ["exactly one of"]),
    ([{"wait_state": []}], ["state name"]),
    ([{"send": "START_RECORD,{nobody}"}], ["{nobody}", "defaults"]),
    ([{"find_recording": "../etc"}], ["demo name"]),
    ([{"wait_silent": "camera"}], ["global topic"]),
    ([], ["non-empty 'steps'"]),
])
def test_bad_scripts_say_what_is_wrong(steps, words):
    with pytest.raises(ScriptError) as err:
        parse_script({"steps": steps}, "s.yaml")
    for w in words:
        assert w in str(err.value)


def test_unreadable_script(tmp_path):
    with pytest.raises(ScriptError, match="cannot read"):
        load_script(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("steps: [\n")
    with pytest.raises(ScriptError, match="not valid YAML"):
        load_script(bad)


def test_state_names_match_whole_or_last_part():
    states = ["Robot_Connected_Demonstrating_Tracking", "Logger_NotRecording"]
    assert state_active(states, "Tracking")
    assert state_active(states, "Logger_NotRecording")
    assert not state_active(states, "Recording")      # NotRecording is not Recording
    assert not state_active(states, "Robot_Connected_Idle")
    assert not state_active(None, "Tracking")


def test_fill_and_newest_recording():
    assert fill("START_REPLAY,{recording}", {"recording": "demo/demo_2"}) == "START_REPLAY,demo/demo_2"
    assert fill("{x}", {}, strict=False) == "{x}"
    demos = [{"name": "other", "recordings": [{"ref": "other/demo_9", "index": 9}]},
             {"name": "demo", "recordings": [
                 {"ref": "demo/demo_1", "index": 1, "active": False},
                 {"ref": "demo/demo_3", "index": 3, "active": True},
                 {"ref": "demo/demo_2", "index": 2, "active": False}]}]
    assert newest_recording(demos, "demo")["ref"] == "demo/demo_2"
    assert newest_recording(demos, "nobody") is None
