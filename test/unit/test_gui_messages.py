"""The GUI's Qt-free reading of the messages it hears: the recorder's state and the status
lights from it (against the real chart), the skeletal model's status, log levels, the demo
library; any JSON and crafted text are at worst a ValueError.
What it plots and sends, and its config, are in test_gui_model.py."""
import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from peppertrace.core import recordings
from peppertrace.core.demonstration import DemonstrationModel
from peppertrace.core.memory import (MemoryDisplay, MemoryLibrary, MemoryLogger, MemoryPlayer,
                                     MemoryRobot, MemorySkeletalModel, Recording)
from peppertrace.gui import model
from peppertrace.paths import demonstration_chart


def test_state_parsing_and_refusals():
    before = model.StateView()
    assert before.refusal("CONNECT") == model.NO_STATE_REASON
    assert set(before.lights().values()) == {model.UNKNOWN}
    s = model.parse_state(json.dumps({"states": ["Robot_Connected_Idle"],
                                      "allowed": {"CONNECT": "already connected",
                                                  "DISCONNECT": None},
                                      "camera": "ok", "filter": "mean"}))
    assert s.refusal("CONNECT") == "already connected"
    assert s.refusal("DISCONNECT") is None
    assert s.refusal("SOMETHING_NEW") is None  # the recorder refuses it itself if it must
    assert (s.camera, s.filter) == ("ok", "mean")
    for bad in ("[1]", "nope", '{"states": 3}'):
        with pytest.raises(ValueError, match="/peppertrace/state"):
            model.parse_state(bad)


# --------------------------------------------------------------- lights from the real chart
def chart():
    return DemonstrationModel.start(MemoryRobot(), MemoryLogger(), MemoryPlayer(),
                                    MemorySkeletalModel(), MemoryDisplay(),
                                    library=MemoryLibrary(), path=demonstration_chart())


ROBOT_STEPS = {
    "Disconnected": [],
    "Connecting": [("connect", {"ip": "sim", "port": 9559})],   # robot does not answer
    "Connected_Idle": [("connect", {"ip": "sim", "port": 9559})],
    "Connected_Demonstrating_PersonLost": [("connect", {"ip": "sim", "port": 9559}),
                                           ("start_demonstrate", {})],
    "Connected_Demonstrating_Tracking": [("connect", {"ip": "sim", "port": 9559}),
                                         ("start_demonstrate", {}), ("person_found", {})],
    "Connected_Demonstrating_CameraLost": [("connect", {"ip": "sim", "port": 9559}),
                                           ("start_demonstrate", {}), ("camera_lost", {})],
}
#            robot light, skeletal model light, camera light without the "camera" key
EXPECTED = {
    "Disconnected": (model.OFF, model.OFF, model.UNKNOWN),
    "Connecting": (model.BUSY, model.OFF, model.UNKNOWN),
    "Connected_Idle": (model.OK, model.OFF, model.UNKNOWN),
    "Connected_Demonstrating_PersonLost": (model.OK, model.BUSY, model.OK),
    "Connected_Demonstrating_Tracking": (model.OK, model.OK, model.OK),
    "Connected_Demonstrating_CameraLost": (model.OK, model.ERROR, model.ERROR),
}


def real_state(robot, recording=False, replaying=False):
    """The /peppertrace/state JSON the recorder publishes, from the real chart."""
    robot_handler = MemoryRobot(auto_connect=robot != "Connecting")
    player = MemoryPlayer({"plain": Recording("/d/unit_test/demo_1_x.bag", False)})
    sc = DemonstrationModel.start(robot_handler, MemoryLogger(), player,
                                  MemorySkeletalModel(), MemoryDisplay(),
                                  library=MemoryLibrary(), path=demonstration_chart())
    steps = list(ROBOT_STEPS[robot])
    if replaying:
        steps.append(("start_replay", {"what": "plain"}))
    if recording:
        steps.append(("start_record", {"name": "wave"}))
    for trigger, kwargs in steps:
        sc.fire(trigger, **kwargs)
        sc.drain()
    snapshot = sc.snapshot()
    assert f"Robot_{robot}" in snapshot["states"]
    return json.dumps(snapshot)


@pytest.mark.parametrize("robot", list(ROBOT_STEPS))
def test_status_lights_from_the_real_charts_states(robot):
    lights = model.parse_state(real_state(robot)).lights()
    assert (lights["robot"], lights["skeletal_model"], lights["camera"]) == EXPECTED[robot]
    assert (lights["recording"], lights["replay"]) == (model.OFF, model.OFF)


def test_recording_and_replay_lights_from_the_real_chart():
    lights = model.parse_state(real_state("Connected_Demonstrating_Tracking",
                                          recording=True)).lights()
    assert lights["recording"] == model.OK and lights["replay"] == model.OFF
    lights = model.parse_state(real_state("Connected_Idle", replaying=True)).lights()
    assert lights["replay"] == model.OK and lights["recording"] == model.OFF


@pytest.mark.parametrize("robot, camera, colour", [
    ("Connected_Idle", "ok", model.OK),
    ("Connected_Idle", "no frames", model.BUSY),
    ("Disconnected", "no frames", model.BUSY),
    ("Connected_Demonstrating_Tracking", "ok", model.OK),
    # The chart's CameraLost wins over a key that has not caught up yet.
    ("Connected_Demonstrating_CameraLost", "ok", model.ERROR),
    ("Connected_Idle", "something new", model.UNKNOWN),
])
def test_camera_light_uses_the_recorders_camera_key(robot, camera, colour):
    data = json.loads(real_state(robot))
    data["camera"] = camera
    assert model.parse_state(json.dumps(data)).lights()["camera"] == colour


def test_every_state_of_the_chart_lights_its_region():
    """A state the chart gains or renames fails here until STATUS_LIGHTS knows it."""
    sc = chart()
    root = sc.chart.initial + "_"
    names = [n[len(root):] for n in sc.chart.state_names if n.startswith(root)]
    leaves = [n for n in names if not any(o.startswith(n + "_") for o in names)]
    region_light = {"Robot": "robot", "Logger": "recording", "Player": "replay"}
    assert {leaf.split("_")[0] for leaf in leaves} == set(region_light)
    for leaf in leaves:
        light = region_light[leaf.split("_")[0]]
        rules = [(p, c) for p, c in model.STATUS_LIGHTS[light] if p != "*"]
        assert model._rule_colour(rules, [leaf]) != model.UNKNOWN, leaf
        if leaf.startswith(model.DEMONSTRATING):
            rules = [(p, c) for p, c in model.STATUS_LIGHTS["skeletal_model"] if p != "*"]
            assert model._rule_colour(rules, [leaf]) != model.UNKNOWN, leaf
    for light, meanings in model.LIGHT_MEANING.items():
        for pattern, colour in model.STATUS_LIGHTS[light]:
            assert colour in meanings, (light, colour)


def test_light_tooltips_say_what_the_colour_means():
    assert model.light_tooltip("skeletal_model", model.BUSY) == \
        "Skeletal model: demonstrating, no person in view"
    assert "no state" in model.light_tooltip("robot", model.UNKNOWN)


def test_skeletal_status_names_the_filter():
    assert model.skeletal_filter(json.dumps({"filter": "one_euro", "enabled": True})) == \
        "one_euro"
    assert model.skeletal_filter("{}") is None
    assert model.skeletal_filter('{"filter": "mean", "frame_rate": NaN, "fps": 1e400}') == "mean"
    for text in ("[]", "nope", '{"filter": 3}', '{"filter": ["x"]}', "[" * 100000):
        with pytest.raises(ValueError, match="/skeletal_model/status"):
            model.skeletal_filter(text)


def test_log_levels():
    assert model.log_level("[WARN] [Skeletal Model] person lost") == "WARN"
    assert model.log_level("[ ERROR ] x") == "ERROR"
    assert model.log_level("no level") == "INFO"


def test_demos_in_the_libraries_format(tmp_path):
    """/peppertrace/demos as core.recordings makes it (the recorder's RosRecordingsLibrary with
    rosbag's index replaced by `info_of`)."""
    for name in ("demo_1_joint_states.bag", "demo_1_peppertrace_joint_angles.bag",
                 "demo_1_pepper_dcm_LeftArm_controller_command.bag",
                 "demo_1_pepper_dcm_RightArm_controller_command.bag",
                 "demo_2_camera_color_image_raw.bag", "demo_3_joint_states.bag.active"):
        (tmp_path / "wave").mkdir(exist_ok=True)
        (tmp_path / "wave" / name).write_bytes(b"")
    spans = {"demo_1": (100.0, 112.5), "demo_2": (200.0, 275.0)}

    def info_of(path):
        start, end = spans[path.name[:6]]
        return {"start": start, "end": end, "topics": [], "messages": 3}
    listing = [d.to_dict() for d in recordings.list_demos(tmp_path, info_of=info_of)]
    rows = model.parse_demos(json.dumps(listing, default=str))
    assert [(r.demo, r.index, r.ref, r.active) for r in rows] == [
        ("wave", 1, "wave/demo_1", False), ("wave", 2, "wave/demo_2", False),
        ("wave", 3, "wave/demo_3", True)]
    assert [model.format_duration(r.duration_s) for r in rows] == ["12.5 s", "1 min 15.0 s",
                                                                    "?"]
    assert model.summarise_whats(rows[0].whats) == ["estimated_angles", "measured_angles"]
    assert model.summarise_whats(rows[1].whats) == ["camera_color_image_raw"]
    assert rows[0].date == listing[0]["recordings"][0]["date"]
    assert len(rows[0].paths) == 4
    for bad, match in (("nope", "not JSON"), ("{}", "list"), ('[{"date": "x"}]', "name"),
                       ('[{"name": "old", "bags": []}]', "recordings"),
                       ('[{"name": "w", "recordings": [{"demo": "w"}]}]', "index")):
        with pytest.raises(ValueError, match=match):
            model.parse_demos(bad)


# --------------------------------------------------------------- messages from anyone
_json = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=10),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(
        st.sampled_from(["states", "allowed", "filter", "camera", "name", "recordings",
                         "index", "duration", "whats", "paths", "date", "active", "demo",
                         "ref", "x"]), inner, max_size=6),
    max_leaves=30)


@settings(max_examples=300, deadline=None)
@given(_json)
def test_parsers_raise_only_value_error_on_any_json(value):
    text = json.dumps(value)      # NaN and Infinity included, as json.dumps writes them
    for parse in (model.parse_state, model.parse_demos, model.skeletal_filter):
        try:
            out = parse(text)
        except ValueError:
            continue
        if parse is model.parse_demos:
            for r in out:
                assert isinstance(r.index, int) and isinstance(r.active, bool)
                assert r.duration_s is None or math.isfinite(r.duration_s)
                model.format_duration(r.duration_s)
        elif parse is model.parse_state:
            assert all(isinstance(s, str) for s in out.states)
            out.lights()


@pytest.mark.parametrize("text", ["[" * 100_000, '{"a":' * 3000 + "1" + "}" * 3000, "1e400",
                                  '{"states": [1e400]}', "NaN", "1" * 5000,
                                  '[{"name": "w", "recordings": [{"index": 1e400}]}]',
                                  '[{"name": "w", "recordings": [{"index": 1, '
                                  '"duration": 1e308}]}]', "[" * 25 + "]" * 25])
def test_crafted_messages_are_value_errors(text):
    for parse in (model.parse_state, model.parse_demos):
        with pytest.raises(ValueError):
            parse(text)
