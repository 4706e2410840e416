"""Replay tracking error: the ideal follower of a command stream, and the error statistics."""
import math

import numpy as np
import pytest

from peppertrace.core.tracking import error_stats_deg, ideal_reference
from peppertrace.showcase.report import latency_ms, state_window


def test_a_command_is_reached_linearly_by_its_time_from_start_then_held():
    ref = ideal_reference([1.0], [0.5], [[1.0]], [0.5, 1.0, 1.25, 1.5, 3.0], start=[0.0])
    assert ref[:, 0].tolist() == pytest.approx([0.0, 0.0, 0.5, 1.0, 1.0])


def test_a_new_command_starts_from_where_the_ideal_arm_is():
    # Halfway to 1.0 when the second command (back to 0.0) arrives at t=1.5.
    ref = ideal_reference([1.0, 1.5], [1.0, 1.0], [[1.0], [0.0]], [1.5, 2.0, 2.5], start=[0.0])
    assert ref[:, 0].tolist() == pytest.approx([0.5, 0.25, 0.0])


def test_zero_time_from_start_jumps():
    ref = ideal_reference([0.0, 1.0], [0.0, 0.0], [[0.0, 0.0], [1.0, -1.0]], [0.5, 1.0])
    assert ref.tolist() == [[0.0, 0.0], [1.0, -1.0]]


def test_bad_input_is_refused():
    with pytest.raises(ValueError):
        ideal_reference([], [], np.zeros((0, 5)), [0.0])


def test_error_stats_in_degrees():
    measured = np.radians([[1.0, -1.0], [0.0, 0.0]])
    stats = error_stats_deg(measured, np.zeros((2, 2)))
    assert stats["rms"] == pytest.approx(math.sqrt(0.5))
    assert stats["max"] == pytest.approx(1.0) and stats["samples"] == 4
    assert error_stats_deg([[np.nan]], [[0.0]])["rms"] is None


def test_state_window_and_latency():
    states = [(0.0, ["Player_Stopped"]), (1.0, ["Player_Replaying"]),
              (1.5, ["Player_Replaying", "X"]), (4.0, ["Player_Stopped"])]
    assert state_window(states, "Player_Replaying") == (1.0, 4.0)
    assert state_window(states[:3], "Player_Replaying") == (1.0, None)
    assert state_window(states, "Nope") is None
    p50, p95 = latency_ms([(10.02, 10.0, []), (10.04, 10.0, []), (5.0, 0.0, [])])
    assert p50 == pytest.approx(30.0) and 30.0 < p95 <= 40.0
    assert latency_ms([]) == (None, None)
