"""One arm hidden in real images, real MediaPipe, `peppertrace offline`: the arm in view is
imitated, the hidden one holds its last command (angles.csv, trajectory.bag, summary).

The images are opencv-doc's messi5.jpg (a man with his arms out, Debian package opencv-doc,
installed by `make setup`), first whole, then with everything beyond his right shoulder
painted black. MediaPipe's tracking smooths visibility over frames, so that elbow and wrist
fade below the visibility threshold over some frames (as a real arm going out of view does):
from then on the right arm is held.
"""
import argparse
import csv
import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from peppertrace.apps import offline
from peppertrace.core.pepper import IMITATED_JOINTS, JOINT_GROUPS, joint_limits

PHOTO = Path("/usr/share/doc/opencv-doc/examples/data/messi5.jpg")
# His right shoulder is at x ~202 px, elbow ~152, wrist ~103 (MediaPipe on the photo): the
# shoulder stays in view, the arm beyond it does not.
MASK_X = 200
WHOLE, MASKED = 4, 20


def hide_right_arm(img):
    out = img.copy()
    out[:, :MASK_X] = 0
    return out


def run(*argv):
    parser = argparse.ArgumentParser()
    offline.add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["offline", *map(str, argv)])
    return args.func(args)


def test_hidden_arm_holds_while_the_other_is_imitated(tmp_path, capsys):
    img = cv2.imread(str(PHOTO))
    assert img is not None, f"{PHOTO} missing: run 'make setup' (Debian package opencv-doc)"
    folder = tmp_path / "frames"
    folder.mkdir()
    for i in range(WHOLE + MASKED):
        cv2.imwrite(str(folder / f"{i:03d}.png"), img if i < WHOLE else hide_right_arm(img))
    out = tmp_path / "out"
    assert run(folder, "--out", out, "--quiet", "--filter", "none") == 0
    with open(out / "angles.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["t", "tracked", "left_tracked", "right_tracked", *IMITATED_JOINTS]
    body = rows[1:]
    assert [r[2] for r in body] == ["1"] * (WHOLE + MASKED)
    assert [r[1] for r in body] == ["1"] * (WHOLE + MASKED)   # either arm
    flags = "".join(r[3] for r in body)
    # Seen, then (once MediaPipe's visibility has faded) lost for good, never back.
    lost_at = flags.index("0")
    assert lost_at >= WHOLE and flags == "1" * lost_at + "0" * (len(body) - lost_at)
    assert len(body) - lost_at >= 5, flags
    right = slice(4 + 5, 4 + 10)
    for r in body[lost_at:]:
        assert r[right] == body[lost_at - 1][right]   # held exactly
    for r in body:
        for name, v in zip(IMITATED_JOINTS, map(float, r[4:])):
            lo, hi = joint_limits(name)
            assert lo <= v <= hi, (name, v)
    # The left arm is still out to the side in the masked frames.
    assert float(body[-1][4 + 1]) > 0.2
    summary = json.loads((out / "summary.json").read_text())
    left, right_arm = summary["per_arm"]["left_arm"], summary["per_arm"]["right_arm"]
    assert left["imitated_share"] == 1.0 and left["ratio"] == 1.0
    assert right_arm["imitated_share"] == pytest.approx(lost_at / len(body))
    assert right_arm["mediapipe_visible_share"] == pytest.approx(lost_at / len(body))
    assert summary["tracked_frames"] == WHOLE + MASKED
    assert f"right arm imitated {lost_at / len(body):.0%}" in capsys.readouterr().err
    import rosbag
    with rosbag.Bag(str(out / "trajectory.bag")) as bag:
        counts = {t: i.message_count for t, i in bag.get_type_and_topic_info().topics.items()}
        assert counts[JOINT_GROUPS["left_arm"][1]] == WHOLE + MASKED
        assert counts[JOINT_GROUPS["right_arm"][1]] == lost_at
        for _, msg, _ in bag.read_messages([JOINT_GROUPS[g][1] for g in
                                            ("head", "left_hand", "right_hand")]):
            for name, v in zip(msg.joint_names, msg.points[-1].positions):
                lo, hi = joint_limits(name)
                assert np.isfinite(v) and lo <= v <= hi, (name, v)
