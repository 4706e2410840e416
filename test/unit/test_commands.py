"""The /gui/commands grammar: every accepted form, and clear errors for everything else."""
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from peppertrace.core.commands import (FORMS, NOT_CHART, Command, CommandError, format_command,
                                       parse, valid_name)
from peppertrace.core.demonstration import DemonstrationModel
from peppertrace.core.statechart.loader import load_chart
from peppertrace.paths import demonstration_chart


@pytest.mark.parametrize("text,expected", [
    ("CONNECT,192.168.1.10,9559", Command("CONNECT", {"ip": "192.168.1.10", "port": 9559})),
    ("CONNECT, 10.0.0.2 , 5995", Command("CONNECT", {"ip": "10.0.0.2", "port": 5995})),
    ("CONNECT,sim", Command("CONNECT", {"ip": "sim", "port": 9559})),
    ("DISCONNECT", Command("DISCONNECT")),
    ("  START_DEMONSTRATE \n", Command("START_DEMONSTRATE")),
    ("RECORD[/demonstration_recorder/unit_test]",
     Command("RECORD", {"selection": ["/demonstration_recorder/unit_test"]})),
    ("RECORD['estimated_angles', 'measured_angles']",
     Command("RECORD", {"selection": ["estimated_angles", "measured_angles"]})),
    ("RECORD[camera, joint_states/x]", Command("RECORD", {"selection": ["camera", "/joint_states/x"]})),
    ("START_RECORD", Command("START_RECORD", {"name": None})),
    ("START_RECORD,wave_2", Command("START_RECORD", {"name": "wave_2"})),
    ("START_REPLAY,/data/demo/demo_1_x.bag", Command("START_REPLAY", {"what": "/data/demo/demo_1_x.bag"})),
    ("START_REPLAY,wave", Command("START_REPLAY", {"what": "wave"})),
    ("FILTER,one_euro", Command("FILTER", {"name": "one_euro"})),
    ("DELETE_DEMO,wave", Command("DELETE_DEMO", {"name": "wave"})),
    ("RENAME_DEMO,wave,hello", Command("RENAME_DEMO", {"old": "wave", "new": "hello"})),
    ("TOGGLE_RECORD", Command("TOGGLE_RECORD")),
    ("STOP_ALL", Command("STOP_ALL")),
    ("STATE", Command("STATE")),
])
def test_accepted_forms(text, expected):
    assert parse(text) == expected


@pytest.mark.parametrize("text,fragment", [
    ("", "empty command"),
    ("HELLO", "unknown command 'HELLO'"),
    ("CONNECT", "missing robot address"),
    ("CONNECT,1.2.3.4,port", "port 'port' is not a whole number"),
    ("CONNECT,1.2.3.4,70000", "outside 1..65535"),
    ("CONNECT,1.2.3.4,9559,9", "too many fields"),
    ("DISCONNECT,now", "takes no arguments"),
    ("RECORD[]", "nothing to record"),
    ("RECORD[a b]", "neither a data kind nor a topic"),
    ("RECORD[x", "use RECORD["),
    ("START_RECORD,../../etc", "without '..'"),
    ("START_RECORD,a/b", "is not allowed"),
    ("DELETE_DEMO,..", "without '..'"),
    ("RENAME_DEMO,a", "use RENAME_DEMO,<old>,<new>"),
    ("FILTER,", "use FILTER,<name>"),
    ("START_REPLAY,", "missing recording"),
    ("STOP_RECORD\x00", "control characters"),
    ("X" * 5000, "longer than 4096"),
])
def test_errors_name_the_problem(text, fragment):
    with pytest.raises(CommandError) as info:
        parse(text)
    assert fragment in str(info.value)


def test_unknown_command_lists_the_accepted_forms():
    with pytest.raises(CommandError) as info:
        parse("JUMP")
    for form in FORMS.values():
        assert form in str(info.value)


def test_every_chart_command_is_in_the_grammar_and_back():
    chart = load_chart(demonstration_chart(), DemonstrationModel)
    commands = set(chart.command_to_trigger())
    assert commands == set(FORMS) - NOT_CHART
    assert NOT_CHART == {"FILTER", "STATE"}   # answered by a node: no chart trigger
    for command, trigger in chart.command_to_trigger().items():
        assert Command(command).trigger == trigger


def test_format_round_trips():
    for cmd in [Command("CONNECT", {"ip": "10.0.0.2", "port": 9559}),
                Command("RECORD", {"selection": ["estimated_angles", "/joint_states"]}),
                Command("START_RECORD", {"name": "wave"}), Command("STOP_ALL"),
                Command("RENAME_DEMO", {"old": "a", "new": "b"})]:
        assert parse(format_command(cmd)) == cmd


def test_valid_name():
    assert valid_name("demo-1.v2") == "demo-1.v2"
    assert valid_name("x" * 100) == "x" * 100
    for bad in ["", ".", "..", "a/b", "a\\b", "x" * 101, "-x", ".x", "a..b"]:
        with pytest.raises(CommandError):
            valid_name(bad)


@settings(max_examples=2000, deadline=None)
@given(st.one_of(st.text(max_size=300),
                 st.builds(lambda w, r: w + r, st.sampled_from(sorted(FORMS) + ["RECORD["]),
                           st.text(max_size=80))))
def test_random_strings_parse_or_fail_cleanly(text):
    try:
        cmd = parse(text)
    except CommandError as exc:
        assert str(exc)
        return
    assert cmd.name in FORMS
    for key in ("name", "old", "new"):
        value = cmd.args.get(key)
        if value is not None:
            assert "/" not in value and ".." not in value


@pytest.mark.parametrize("port", ["+9559", "9_559", "\u0669\u0665\u0665\u0669",
                                  "\uff19\uff15\uff15\uff19", "0x2557"])
def test_connect_refuses_loose_ports(port):
    with pytest.raises(CommandError, match="not a whole number"):
        parse(f"CONNECT,192.168.1.10,{port}")
