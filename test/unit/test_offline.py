"""`peppertrace offline` on the real sample video (30 frames), a photo of nobody, bad inputs."""
import argparse
import csv
import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from peppertrace.apps import offline
from peppertrace.core.pepper import IMITATED_JOINTS, joint_limits

REPO = Path(__file__).resolve().parents[2]
VIDEO = REPO / ".cache" / "samples" / "pose2sim" / "videos" / "cam01.mp4"


def run(*argv):
    parser = argparse.ArgumentParser()
    offline.add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["offline", *map(str, argv)])
    return args.func(args)


def read_csv(path):
    with open(path) as f:
        return list(csv.reader(f))


def test_real_video_outputs_exist_and_agree(tmp_path, capsys):
    assert VIDEO.exists(), "run 'make setup' (scripts/fetch_sample.py) for the sample video"
    out = tmp_path / "out"
    assert run(VIDEO, "--out", out, "--max-frames", 30, "--filter", "none") == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["frames"] == 30 and summary["mode"] == "world"
    assert 0 < summary["tracked_frames"] <= 30 and summary["filter"] == "none"
    for key in ("fps", "clamped", "speed_limited", "refused"):
        assert key in summary
    rows = read_csv(out / "angles.csv")
    assert rows[0] == ["t", "tracked", "left_tracked", "right_tracked", *IMITATED_JOINTS]
    body = rows[1:]
    # cam01 faces the camera: both arms in view, so tracked is both arms' flags.
    assert all(r[1] == r[2] == r[3] for r in body)
    for arm, v in summary["per_arm"].items():
        assert 0 < v["imitated_share"] <= v["mediapipe_visible_share"] <= 1, arm
        assert v["ratio"] == pytest.approx(v["imitated_share"] / v["mediapipe_visible_share"])
    assert len(body) == 30
    assert sum(int(r[1]) for r in body) == summary["tracked_frames"]
    assert float(body[1][0]) == pytest.approx(1 / 60, abs=1e-4)
    seen = False
    for r in body:
        seen = seen or r[1] == "1"
        if not seen:
            assert r[4:] == [""] * 14  # empty before the first tracked frame
            continue
        for name, v in zip(IMITATED_JOINTS, map(float, r[4:])):
            lo, hi = joint_limits(name)
            assert lo <= v <= hi
    import rosbag
    with rosbag.Bag(str(out / "trajectory.bag")) as bag:
        info = bag.get_type_and_topic_info().topics
        assert info["/peppertrace/joint_angles"].message_count == summary["tracked_frames"]
        assert info["/pepper_dcm/LeftArm_controller/command"].message_count == summary["tracked_frames"]
        assert info["/pepper_dcm/RightArm_controller/command"].message_count == summary["tracked_frames"]
        tracked = [r for r in body if r[1] == "1"]
        for (_, msg, stamp), row in zip(bag.read_messages(["/peppertrace/joint_angles"]), tracked):
            assert tuple(msg.name) == IMITATED_JOINTS
            np.testing.assert_allclose(msg.position, [float(v) for v in row[4:]], atol=1e-5)
            assert msg.header.stamp == stamp
    img = cv2.imread(str(out / "angles.png"))
    assert img is not None and img.shape[0] > 400
    assert "frames tracked" in capsys.readouterr().err


def test_nobody_gives_untracked_output_and_warning(tmp_path, capsys):
    folder = tmp_path / "frames"
    folder.mkdir()
    rng = np.random.default_rng(0)
    for i in range(3):
        img = np.clip(rng.normal(120, 30, (240, 320, 3)), 0, 255).astype(np.uint8)
        cv2.imwrite(str(folder / f"{i:03d}.png"), img)
    out = tmp_path / "out"
    assert run(folder, "--out", out, "--quiet") == 0
    assert "no person tracked" in capsys.readouterr().err
    rows = read_csv(out / "angles.csv")[1:]
    assert [r[1:4] for r in rows] == [["0"] * 3] * 3 and all(r[4:] == [""] * 14 for r in rows)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["tracked_frames"] == 0 and summary["frames"] == 3
    assert (out / "angles.png").exists() and (out / "trajectory.bag").exists()


@pytest.mark.parametrize("make, words", [
    (lambda p: p / "missing.mp4", "no such file"),
    (lambda p: (p / "broken.mp4").write_bytes(b"not a video") and p / "broken.mp4", "cannot decode"),
    (lambda p: (p / "broken.bag").write_bytes(b"xx") and p / "broken.bag", "not a readable ROS 1 bag"),
])
def test_bad_input_fails_clearly(tmp_path, capsys, make, words):
    assert run(make(tmp_path), "--out", tmp_path / "out") == 2
    assert words in capsys.readouterr().err


def test_unknown_filter_is_refused_with_names(tmp_path, capsys):
    assert run(VIDEO, "--out", tmp_path / "o", "--filter", "nope", "--max-frames", 1) == 2
    assert "valid filters are" in capsys.readouterr().err
