"""`peppertrace export` and `report` on a recording that holds head and hand commands (issue 16
item 2): every format carries them where it can (.qianim: HeadYaw in radians, hands
dimensionless), and what is written keeps to the one rule, the head pitch table included."""
import json
import math

import numpy as np
import pytest
import rosbag

from peppertrace.apps import cli
from peppertrace.core import gesture_formats as fmt
from peppertrace.core import head_limits, topics
from peppertrace.core.pepper import LEFT_ARM_JOINTS, joint_limits

pytestmark = pytest.mark.ros
T0 = 1_700_000_000.0


def write_bag(path):
    import rospy
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
    rest = [1.2, 0.2, -1.0, -0.5, 0.0]
    with rosbag.Bag(str(path), "w") as bag:
        for k in range(90):
            t = k / 15
            stamp = rospy.Time.from_sec(T0 + t)
            parts = {
                topics.LEFT_ARM_COMMAND: (LEFT_ARM_JOINTS,
                                          [rest[0] - 0.6 * math.sin(t)] + rest[1:]),
                # Raised 0.43 rad while turning up to 1.9 rad: over the table when turned.
                topics.HEAD_COMMAND: (("HeadYaw", "HeadPitch"), [1.9 * math.sin(t), 0.43]),
                # 0 .. 1 openness: clamped into the robot's 0.02 .. 0.98.
                topics.LEFT_HAND_COMMAND: (("LHand",), [0.5 + 0.5 * math.sin(2 * t)]),
            }
            for topic, (names, q) in parts.items():
                msg = JointTrajectory(joint_names=list(names), points=[JointTrajectoryPoint(
                    positions=q, time_from_start=rospy.Duration.from_sec(1 / 15))])
                msg.header.stamp = stamp
                bag.write(topic, msg, stamp)


def test_export_and_report_with_head_and_hands(tmp_path):
    bag = tmp_path / "trajectory.bag"
    write_bag(bag)
    for f in fmt.FORMATS:
        assert cli.main(["export", str(bag), "--format", f, "--out",
                         str(tmp_path / f"g{fmt.EXTENSIONS[f]}")]) == 0
    doc = json.loads((tmp_path / "g.json").read_text())
    assert {"HeadYaw", "HeadPitch", "LHand"} <= set(doc["names"])
    curves = fmt.read_qianim((tmp_path / "g.qianim").read_text())
    assert curves["HeadYaw"]["unit"] == "radian" and curves["LHand"]["unit"] == "dimensionless"
    for name, values in zip(doc["names"], doc["angles"]):
        lo, hi = joint_limits(name)
        assert lo - 1e-9 <= min(values) and max(values) <= hi + 1e-9, name
    # The curves between the keys, sampled as NAOqi plays them (the CSV's Bezier handles),
    # keep to the limits and the head pitch table.
    import csv
    from peppertrace.core import bezier
    rows = list(csv.DictReader((tmp_path / "g.csv").read_text().splitlines()))
    times = np.arange(0.0, doc["duration_s"], 0.005)
    grid = {}
    for name in doc["names"]:
        mine = [r for r in rows if r["joint"] == name]
        kt = np.array([float(r["time_s"]) for r in mine])
        kq = np.array([float(r["value"]) for r in mine])
        km = np.array([float(r["right_dvalue"]) / float(r["right_dt_s"])
                       if float(r["right_dt_s"]) else
                       float(r["left_dvalue"]) / float(r["left_dt_s"]) for r in mine])
        grid[name] = bezier.evaluate(kt, kq, km, times)
        lo, hi = joint_limits(name)
        assert lo - 1e-6 <= grid[name].min() and grid[name].max() <= hi + 1e-6, name
    turned = np.abs(grid["HeadYaw"]) >= math.radians(91.4)
    assert turned.any() and grid["HeadPitch"][turned].max() <= math.radians(13.5) + 1e-6
    bad = [(y, p) for y, p in zip(grid["HeadYaw"], grid["HeadPitch"])
           if not head_limits.inside(y, p, 1e-6)]
    assert bad == []

    assert cli.main(["report", str(bag), "--out", str(tmp_path / "q")]) == 0
    q = json.loads((tmp_path / "q" / "quality.json").read_text())
    assert q["commands"] == 90
    assert set(LEFT_ARM_JOINTS) <= set(q["joints"])
