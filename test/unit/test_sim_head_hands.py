"""The simulated Pepper's head and hand controllers (issue 16 item 2): limits, speeds and the
head pitch range that narrows with the yaw."""
import math

import numpy as np
import pytest

from peppertrace.core import head_limits
from peppertrace.core.pepper import OTHER_JOINTS_AT_REST, OTHER_MAX_VELOCITY
from peppertrace.core.sim_controller import JOINTS, SimController, TrajectoryRejected

DT = 0.02
I = {n: i for i, n in enumerate(JOINTS)}


def run(ctl, t0, t1):
    out = []
    for k in range(int(round((t1 - t0) / DT)) + 1):
        pos, _ = ctl.step(t0 + k * DT)
        out.append(pos)
    return np.array(out)


def test_head_and_hands_start_at_rest_and_take_their_own_controllers():
    ctl = SimController()
    pos, _ = ctl.step(0.0)
    for name in ("HeadYaw", "HeadPitch", "LHand", "RHand"):
        assert pos[I[name]] == pytest.approx(OTHER_JOINTS_AT_REST[name])
    with pytest.raises(TrajectoryRejected, match="the head and the left arm"):
        ctl.accept(["HeadYaw", "LShoulderPitch"], [(1.0, [0.0, 0.0])], now=0.0)
    with pytest.raises(TrajectoryRejected, match="LeftHand_controller"):
        ctl.accept(["LHand"], [(1.0, [0.5])], now=0.0, arm="head")
    with pytest.raises(TrajectoryRejected, match="balances"):
        ctl.accept(["KneePitch"], [(1.0, [0.1])], now=0.0)
    assert ctl.counters["refused"] == 3


def test_hand_clamped_into_its_range_and_speed_limited():
    ctl = SimController()
    ctl.step(0.0)
    assert ctl.accept(["RHand"], [(0.0, [1.0])], now=0.0, arm="right_hand") == 1
    pos = run(ctl, 0.0, 0.5)
    speeds = np.abs(np.diff(pos[:, I["RHand"]])) / DT
    assert speeds.max() <= OTHER_MAX_VELOCITY["RHand"] * (1 + 1e-9)
    assert pos[-1, I["RHand"]] == pytest.approx(0.98)
    assert ctl.counters["clamped"] == 1 and ctl.counters["speed_limited"] > 0


def test_head_pitch_follows_the_yaw_table():
    ctl = SimController()
    ctl.step(0.0)
    # HeadPitch 0.4 is inside the plain limit but not with the head turned 1.9 rad.
    assert ctl.accept(["HeadYaw", "HeadPitch"], [(2.0, [1.9, 0.4])], now=0.0, arm="head") == 1
    assert ctl.counters["head_clamped"] == 1
    pos = run(ctl, 0.0, 3.0)
    assert all(head_limits.inside(p[I["HeadYaw"]], p[I["HeadPitch"]]) for p in pos)
    assert pos[-1, I["HeadPitch"]] == pytest.approx(math.radians(13.5))
    # Pitch up straight ahead, then turn only the yaw: the turn keeps to the table.
    ctl.accept(["HeadYaw", "HeadPitch"], [(1.0, [0.0, 0.4])], now=3.0, arm="head")
    run(ctl, 3.0, 4.5)
    ctl.accept(["HeadYaw"], [(0.05, [2.0])], now=4.5, arm="head")
    pos = run(ctl, 4.5, 6.0)
    assert all(head_limits.inside(p[I["HeadYaw"]], p[I["HeadPitch"]]) for p in pos)
    assert ctl.counters["head_limited"] > 0     # the turn went only as far as the table lets
