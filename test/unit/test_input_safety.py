"""Issue 11's input rules: no command ends the chart, names and paths are checked before use,
RECORD is capped, a delete goes to the trash, and config cannot switch a limit off."""
import os

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from peppertrace.core import commands, recorder_config, recordings as lib, skeletal_config
from peppertrace.core.addresses import parse_port
from peppertrace.core.commands import CommandError, parse
from peppertrace.core.config import ConfigError, load_config, read_yaml_file
from peppertrace.core.demonstration import DemonstrationModel
from peppertrace.core.interfaces import InterfaceError
from peppertrace.core.memory import (MemoryDisplay, MemoryLibrary, MemoryLogger, MemoryPlayer,
                                     MemoryRobot, MemorySkeletalModel, Recording)
from peppertrace.core.record_topics import MAX_RECORD_TOPICS, resolve_selection
from peppertrace.paths import demonstration_chart

CJK_100 = "\u6f22" * 100          # 100 characters, 300 bytes: over the file system's 255


# ------------------------------------------------------------------ the chart never raises
class Exploding(MemoryLibrary):
    """A library whose file system fails in ways nobody wrote a handler for."""

    def __init__(self, exc):
        super().__init__({"wave": ["/data/wave/demo_1_x.bag"]})
        self.exc = exc

    def delete(self, name):
        raise self.exc

    def rename(self, old, new):
        raise self.exc


class ExplodingPlayer(MemoryPlayer):
    def resolve(self, what):
        if what == "boom":
            raise RuntimeError("Could not determine home directory.")
        return super().resolve(what)


def rig(library=None, player=None):
    display = MemoryDisplay()
    chart = DemonstrationModel.start(
        MemoryRobot(), MemoryLogger(),
        player or MemoryPlayer({"plain": Recording("/d/unit/demo_1_x.bag", False)}),
        MemorySkeletalModel(), display, library=library or MemoryLibrary(),
        path=demonstration_chart())
    return chart, display


@pytest.mark.parametrize("exc", [OSError(36, "File name too long"), RuntimeError("x"),
                                 KeyError("getpwnam(): name not found"), TypeError("x"),
                                 RecursionError("deep"), ZeroDivisionError("1/0")],
                         ids=lambda e: type(e).__name__)
def test_an_action_that_raises_is_a_refusal_naming_the_command(exc):
    chart, display = rig(Exploding(exc))
    for trigger, kwargs, shown in (("delete_demo", {"name": "wave"}, "DELETE_DEMO,wave"),
                                   ("rename_demo", {"old": "wave", "new": "x"},
                                    "RENAME_DEMO,wave,x")):
        before = len(display.messages)
        assert chart.fire(trigger, **kwargs) is False
        chart.drain()
        said = [m for m in display.messages[before:] if shown in m[2]]
        assert said, display.messages[before:]
        assert type(exc).__name__ in said[0][2] and f"{shown} failed" in said[0][2]
    # ...and the chart goes on: the next command is taken.
    assert chart.fire("list_demos")
    assert chart.fire("start_replay", what="plain")


def test_a_guard_that_raises_is_a_refusal_and_the_snapshot_still_builds():
    chart, display = rig(player=ExplodingPlayer({"plain": Recording("/d/u/demo_1_x.bag", False)}))
    assert chart.fire("start_replay", what="boom") is False
    assert "START_REPLAY,boom" in display.messages[-1][2]
    assert "RuntimeError" in display.messages[-1][2]
    chart.model.replay_allowed = lambda **_: 1 / 0      # a guard broken for every call
    snap = chart.snapshot()
    assert "ZeroDivisionError" in snap["allowed"]["START_REPLAY"]
    assert snap["allowed"]["LIST_DEMOS"] is None


def test_record_of_600_topics_is_refused_and_says_the_limit():
    chart, display = rig()
    topics = [f"/t{i}" for i in range(600)]
    chart.fire("record", selection=topics)
    level, _, text = display.messages[-1]
    assert level == "ERROR" and "600" in text and str(MAX_RECORD_TOPICS) in text
    assert "max_record_topics" in text
    assert len(resolve_selection(topics[:MAX_RECORD_TOPICS])) == MAX_RECORD_TOPICS
    with pytest.raises(InterfaceError, match="at most 3 "):
        resolve_selection(["estimated_angles", "/a"], max_topics=3)  # a kind is 3 topics


# ------------------------------------------------------------------ command strings
@pytest.mark.parametrize("text, words", [
    ("START_REPLAY,~nosuchuser_peppertrace", ["'~nosuchuser_peppertrace' cannot be expanded"]),
    ("START_REPLAY,~nosuchuser_peppertrace/x.bag", ["cannot be expanded"]),
    ("START_REPLAY,/" + "a" * 300, ["300 bytes long", "255"]),
    ("START_REPLAY," + CJK_100, ["300 bytes long"]),
    ("START_REPLAY," + ("/" + "\u6f22" * 80) * 20, ["4095"]),    # 4820 bytes
    ("START_RECORD," + CJK_100, ["not allowed", "ASCII"]),
    ("DELETE_DEMO," + CJK_100, ["not allowed"]),
    ("RENAME_DEMO,wave," + CJK_100, ["not allowed"]),
    ("RENAME_DEMO," + "\uff57ave,x", ["not allowed"]),     # fullwidth look-alike
    ("START_RECORD," + "a" * 101, ["not allowed"]),
], ids=lambda v: repr(v)[:40] if isinstance(v, str) else None)
def test_names_and_paths_refused_before_use(text, words):
    with pytest.raises(CommandError) as err:
        parse(text)
    for w in words:
        assert w in str(err.value)


def test_ordinary_paths_and_names_still_parse():
    assert parse("START_REPLAY,~/demos/x.bag").args["what"] == "~/demos/x.bag"
    assert parse("START_REPLAY,wave/demo_2").args["what"] == "wave/demo_2"
    assert parse("START_RECORD," + "a" * 100).args["name"] == "a" * 100
    assert commands.describe("x" * 100).endswith("...")


# ------------------------------------------------------------------ trash
def _bag(path):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(b"bag")
    return path


def test_delete_moves_into_the_trash_and_list_does_not_show_it(tmp_path):
    bag = _bag(tmp_path / "wave" / "demo_1_joint_states.bag")
    _bag(tmp_path / "keep" / "demo_1_joint_states.bag")
    moved = lib.delete_demo(tmp_path, "wave", now=1_000_000)
    assert moved == [bag] and not bag.exists() and not bag.parent.exists()
    kept = tmp_path / ".trash" / "1000000_wave" / "demo_1_joint_states.bag"
    assert kept.read_bytes() == b"bag"
    assert [d.name for d in lib.list_demos(tmp_path)] == ["keep"]
    # The same name deleted again in the same second gets its own entry.
    _bag(tmp_path / "wave" / "demo_1_joint_states.bag")
    lib.delete_demo(tmp_path, "wave", now=1_000_000)
    assert (tmp_path / ".trash" / "1000000_wave_1" / "demo_1_joint_states.bag").exists()


def test_delete_one_recording_keeps_the_others(tmp_path):
    _bag(tmp_path / "wave" / "demo_1_a.bag")
    _bag(tmp_path / "wave" / "demo_2_a.bag")
    lib.delete_demo(tmp_path, "wave/demo_1", now=5)
    assert (tmp_path / ".trash" / "5_wave" / "demo_1_a.bag").exists()
    assert [r.index for r in lib.list_demos(tmp_path)[0].recordings] == [2]


def test_purge_empties_only_old_entries_and_only_our_files(tmp_path):
    day = 86400
    now = 100 * day
    _bag(tmp_path / "old" / "demo_1_a.bag")
    _bag(tmp_path / "new" / "demo_1_a.bag")
    lib.delete_demo(tmp_path, "old", now=now - 10 * day)
    lib.delete_demo(tmp_path, "new", now=now - 1 * day)
    foreign = tmp_path / ".trash" / "12_someone"
    _bag(foreign / "notes.txt")
    removed = lib.purge_trash(tmp_path, 7, now=now)
    assert [p.name for p in removed] == [f"{now - 10 * day}_old"]
    assert (tmp_path / ".trash" / f"{now - day}_new" / "demo_1_a.bag").exists()
    assert (foreign / "notes.txt").exists()      # not a file the library made
    assert lib.purge_trash(tmp_path, None, now=now) == []


def test_delete_and_rename_refuse_a_demo_being_recorded(tmp_path):
    _bag(tmp_path / "wave" / "demo_1_a.bag.active")
    _bag(tmp_path / "wave" / "demo_0_b.bag")
    with pytest.raises(InterfaceError, match="being"):
        lib.rename_demo(tmp_path, "wave", "other")
    chart, display = rig(MemoryLibrary({"wave": ["x"]}))
    chart.fire("start_record", name="wave")
    for trigger, kwargs in (("delete_demo", {"name": "wave"}),
                            ("rename_demo", {"old": "wave", "new": "b"})):
        assert chart.fire(trigger, **kwargs) is False
        assert "recording has stopped" in display.messages[-1][2]


# ------------------------------------------------------------------ configuration
def _write(tmp_path, text, name="c.yaml"):
    path = tmp_path / name
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return path


@pytest.mark.parametrize("text, words", [
    ("replay:\n  speed_fraction: 5.0\n", ["speed_fraction", "(0, 1]"]),
    ("replay:\n  speed_fraction: .inf\n", ["speed_fraction", "finite"]),
    ("replay:\n  speed_fraction: .nan\n", ["speed_fraction", "finite"]),
    ("replay:\n  speed_fraction: 0\n", ["speed_fraction", "(0, 1]"]),
    ("replay:\n  lead_in_speed_fraction: 3.0\n", ["lead_in_speed_fraction", "(0, 1]"]),
    ("frame_timeout_s: .inf\n", ["frame_timeout_s", "finite"]),
    ("frame_timeout_s: -1\n", ["frame_timeout_s", "greater than 0"]),
    ("data_logger:\n  max_record_topics: 0\n", ["max_record_topics", "1 to 1000"]),
    ("data_logger:\n  purge_trash_days: -2\n", ["purge_trash_days", "greater than 0"]),
    ("data_logger:\n  purge_trash_days: .inf\n", ["purge_trash_days", "finite"]),
    ("data_logger:\n  max_record_topics: 2\n  topics_list: [estimated_angles]\n",
     ["topics_list", "at most 2"]),
    ("frame_timeout_s: 1\nstate_topic: /a\nframe_timeout_s: 2\n",
     ["duplicate key 'frame_timeout_s' at line 3", "first at line 1"]),
    ("replay:\n  speed_fraction: 0.5\n  speed_fraction: 1.0\n",
     ["duplicate key 'speed_fraction' at line 3"]),
    (b"robot: sim\n# caf\xe9\n", ["not UTF-8", "line 2"]),
])
def test_recorder_config_refuses_what_disables_safety(tmp_path, text, words):
    path = _write(tmp_path, text)
    with pytest.raises(ConfigError) as err:
        recorder_config.load(path)
    msg = str(err.value)
    assert str(path) in msg
    for w in words:
        assert w in msg, msg


@pytest.mark.parametrize("key, value", [("command_time_s", ".inf"), ("speed_fraction", "1.5"),
                                        ("camera_timeout_s", ".inf"), ("sync_slop", ".nan"),
                                        ("speed_fraction", ".inf")])
def test_skeletal_config_refuses_non_finite_and_over_one(tmp_path, key, value):
    path = _write(tmp_path, f"{key}: {value}\n")
    with pytest.raises(ConfigError, match=key):
        skeletal_config.load(path)


def test_good_values_and_the_shipped_file_still_load(tmp_path):
    from pathlib import Path

    shipped = Path(__file__).resolve().parents[2] / "config" / "demonstration_recorder.yaml"
    cfg = recorder_config.load(shipped)
    assert cfg["data_logger"]["max_record_topics"] == MAX_RECORD_TOPICS
    assert cfg["data_logger"]["purge_trash_days"] is None
    path = _write(tmp_path, "replay:\n  speed_fraction: 1\n  lead_in_speed_fraction: 0.1\n"
                            "data_logger:\n  purge_trash_days: 30\n")
    cfg = recorder_config.load(path)
    assert cfg["replay"]["speed_fraction"] == 1.0
    assert cfg["data_logger"]["purge_trash_days"] == 30.0


def test_read_errors_name_the_file(tmp_path):
    with pytest.raises(ConfigError, match=f"{tmp_path}.*cannot read"):
        read_yaml_file(tmp_path)                       # a folder
    with pytest.raises(ConfigError, match="not found"):
        load_config(tmp_path / "missing.yaml", recorder_config.SCHEMA)
    if os.geteuid() != 0:
        locked = _write(tmp_path, "a: 1\n", "locked.yaml")
        locked.chmod(0)
        with pytest.raises(ConfigError, match="locked.yaml.*cannot read"):
            read_yaml_file(locked)
    deep = _write(tmp_path, "a: " + "[" * 3000 + "]" * 3000 + "\n", "deep.yaml")
    with pytest.raises(ConfigError, match="deep.yaml"):
        read_yaml_file(deep)


def test_library_refusals_name_the_command():
    chart, display = rig(MemoryLibrary({"wave": ["x"]}))
    chart.fire("delete_demo", name="nosuch")
    assert display.messages[-1][2].startswith("DELETE_DEMO,nosuch refused: no demo")
    chart.fire("rename_demo", old="nosuch", new="b")
    assert display.messages[-1][2].startswith("RENAME_DEMO,nosuch,b refused: no demo")
    chart.fire("record", selection=["not_a_kind"])
    assert display.messages[-1][2].startswith("RECORD refused: ")


# ------------------------------------------------------------------ properties
_SAFE = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.")


@settings(max_examples=500, deadline=None)
@given(st.one_of(st.text(max_size=120),
                 st.text(alphabet=sorted(_SAFE) + ["\u00e9", "\uff41", "\n", "/"],
                         max_size=110)))
def test_an_accepted_name_is_short_ascii_and_never_a_path(name):
    try:
        lib.check_name(name)
    except InterfaceError:
        return
    assert set(name) <= _SAFE and 1 <= len(name.encode()) <= 100
    assert name[0] not in ".-" and ".." not in name


@settings(max_examples=500, deadline=None)
@given(st.one_of(st.text(max_size=8), st.text(alphabet="0123456789+_ \u0669\uff19-",
                                               max_size=7)))
def test_a_port_is_ascii_digits_only(text):
    try:
        port = parse_port(text)
    except ValueError:
        return
    assert text.strip().isascii() and text.strip().isdigit() and 1 <= port <= 65535
    assert str(port) == text.strip().lstrip("0")
