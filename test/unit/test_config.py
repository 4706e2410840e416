"""The generic config checker and the skeletal model's schema (real files in tmp_path)."""
import json
from pathlib import Path

import pytest

from peppertrace.core import skeletal_config
from peppertrace.core.config import (REQUIRED, ConfigError, check_config, describe, load_config,
                                     positive)

REPO = Path(__file__).resolve().parents[2]
SCHEMA = {
    "name": (str, REQUIRED, "what it is called"),
    "rate": (float, 15.0, "frames per second", positive),
    "count": (int, 3, "how many"),
    "maybe": ((int, type(None)), None, "optional number"),
}


def write(tmp_path, text, name="c.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_defaults_filled_and_int_accepted_as_float(tmp_path):
    cfg = load_config(write(tmp_path, "name: x\nrate: 30\n"), SCHEMA)
    assert cfg == {"name": "x", "rate": 30.0, "count": 3, "maybe": None}
    assert isinstance(cfg["rate"], float)


def test_json_file_works(tmp_path):
    cfg = load_config(write(tmp_path, json.dumps({"name": "y", "maybe": 4}), "c.json"), SCHEMA)
    assert cfg["maybe"] == 4


@pytest.mark.parametrize("text, words", [
    ("rate: 3\n", ["missing key 'name'", "add 'name:"]),
    ("name: x\nrat: 3\n", ["unknown key 'rat'", "did you mean 'rate'"]),
    ("name: x\nrate: fast\n", ["'rate' must be a number", "'fast'", "rate: 15.0"]),
    ("name: x\ncount: true\n", ["'count' must be an integer"]),
    ("name: x\nrate: -1\n", ["'rate' = -1", "greater than 0"]),
    ("- a\n- b\n", ["mapping of key: value"]),
    ("name: [x\n", ["not valid YAML", "line"]),
])
def test_errors_name_file_key_and_fix(tmp_path, text, words):
    path = write(tmp_path, text)
    with pytest.raises(ConfigError) as err:
        load_config(path, SCHEMA)
    msg = str(err.value)
    assert str(path) in msg
    for w in words:
        assert w in msg


def test_missing_file(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        load_config(tmp_path / "nope.yaml", SCHEMA)


def test_describe_lists_every_key():
    table = describe(SCHEMA)
    for key in SCHEMA:
        assert f"| {key} |" in table
    assert "(required)" in table


def test_shipped_skeletal_config_is_complete_and_valid():
    cfg = skeletal_config.load(REPO / "config" / "skeletal_model.yaml")
    text = (REPO / "config" / "skeletal_model.yaml").read_text()
    for key in skeletal_config.SCHEMA:
        assert f"\n{key}:" in "\n" + text, f"{key} missing from config/skeletal_model.yaml"
    assert cfg["model"] in skeletal_config.MODELS


@pytest.mark.parametrize("data, words", [
    ({"model": "huge"}, ["'model'", "lite, full, heavy"]),
    ({"camera_intrinsics": [[0, 0, 1]]}, ["camera_intrinsics", "3x3"]),
    ({"camera_intrinsics": [[0, 0, 1], [0, 1, 1], [0, 0, 1]]}, ["fx, fy > 0"]),
    ({"inference_threads": 0}, ["at least 1"]),
    ({"min_depth_m": 5.0, "max_depth_m": 2.0}, ["must be below"]),
    ({"color_image_topic": "camera"}, ["absolute ROS name"]),
])
def test_skeletal_schema_rejects(data, words):
    with pytest.raises(ConfigError) as err:
        skeletal_config.from_dict(data)
    for w in words:
        assert w in str(err.value)


def test_threads_never_above_affinity():
    import os
    usable = len(os.sched_getaffinity(0))
    assert skeletal_config.resolve_threads(None) == usable
    assert skeletal_config.resolve_threads(usable + 5) == usable
    assert skeletal_config.resolve_threads(1) == 1
    assert check_config({}, {"a": (int, 1, "x")}) == {"a": 1}


def test_camera_node_parameters_are_checked_like_any_config():
    from peppertrace.core import camera_config, topics

    p = camera_config.params(camera_config.VIDEO_DRIVER, {"path": "v.mp4", "fps": 30}, "test")
    assert p["fps"] == 30 and p["width"] == 0 and p["color_topic"] == topics.COLOR_IMAGE
    with pytest.raises(ConfigError, match="width.*not a frame width"):
        camera_config.params(camera_config.VIDEO_DRIVER, {"width": 8}, "video_driver")
    with pytest.raises(ConfigError, match="cuont"):
        camera_config.params(camera_config.STUB_CAMERA, {"cuont": 3}, "stub camera")
