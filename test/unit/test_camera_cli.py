"""`peppertrace camera ...` without a camera (this machine has none), and the config update."""
import argparse

import pytest

import yaml

from peppertrace.apps import camera as camera_cli
from peppertrace.core import skeletal_config
from peppertrace.core.depth import Intrinsics
from peppertrace.io.realsense import connected_devices


def run(*argv):
    parser = argparse.ArgumentParser()
    camera_cli.add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["camera", *map(str, argv)])
    return args.func(args)


def test_without_camera_both_say_so(tmp_path, capsys):
    if connected_devices():
        pytest.skip("a RealSense camera is connected: the no-camera path cannot be checked")
    assert run("intrinsics", "--config", tmp_path / "c.yaml") == 1
    assert "no RealSense camera connected" in capsys.readouterr().err
    assert run("record", tmp_path / "x.bag", "--seconds", 1) == 1
    assert "no RealSense camera connected" in capsys.readouterr().err
    assert not (tmp_path / "x.bag").exists()


def test_update_config_keeps_comments_and_validates():
    text = ("# comment\ncamera_intrinsics: [[1, 0, 1], [0, 1, 1], [0, 0, 1]]  # old\n"
            "image_width: 1280\nmodel: full\n")
    new = camera_cli.update_config_text(text, Intrinsics(615.5, 616.25, 321.0, 243.5), (640, 480))
    assert new.startswith("# comment\n") and "model: full" in new
    cfg = skeletal_config.from_dict(yaml.safe_load(new))
    assert cfg["camera_intrinsics"][0] == [615.5, 0.0, 321.0]
    assert cfg["image_width"] == 640 and cfg["image_height"] == 480
