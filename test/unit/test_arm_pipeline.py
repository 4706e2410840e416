"""The live path's core: the command rule seeded from the measured pose, the filter fallback."""
import numpy as np
import pytest

from peppertrace.core.arm_pipeline import ArmPipeline
from peppertrace.core.command_rule import RuleChecker
from peppertrace.core.pepper import (LEFT_ARM_JOINTS, MAX_VELOCITY, REST_POSTURE,
                                     REST_VECTOR, RIGHT_ARM_JOINTS)
from peppertrace.core.synthetic import human_landmarks

RATE = 15.0


def landmarks(q):
    return human_landmarks(np.asarray(q, float)[None], rng=np.random.default_rng(0), noise_m=0.0)[0]


def test_first_command_after_start_is_limited_against_the_measured_pose():
    # The robot's arms are up; the person in front of the camera has them down.
    measured = dict(REST_POSTURE, LShoulderPitch=-1.0, RShoulderPitch=-1.0)
    pipe = ArmPipeline("none", RATE, speed_fraction=0.5)
    pipe.reset(RATE, pose=measured)
    step = pipe.step(landmarks(REST_VECTOR), 100.0)
    assert step.command is not None
    # The safety stage moved one frame's worth from where the arms are, not to the person.
    reach = 0.5 * MAX_VELOCITY["LShoulderPitch"] / RATE
    assert step.command[0] == pytest.approx(-1.0 + reach)
    # And the published point takes the time that step needs from the measured pose.
    checker = RuleChecker(0.5, measured)
    sent = pipe.trajectories(step.command, 0.01)
    for arm, joints in (("left", LEFT_ARM_JOINTS), ("right", RIGHT_ARM_JOINTS)):
        res = sent[arm]
        assert not res.refused and res.points[0][1] >= reach / (0.5 * 7.34) - 1e-9
        assert checker.check(joints, res.points) == []


def test_unseeded_pipeline_still_streams_and_every_message_keeps_the_rule():
    pipe = ArmPipeline("mean", RATE, speed_fraction=0.5)
    checker = RuleChecker(0.5)
    rng = np.random.default_rng(3)
    q = REST_VECTOR.copy()
    for k in range(40):
        q = q + rng.normal(0, 0.2, 10)
        step = pipe.step(landmarks(q), k / RATE)
        if step.command is None:
            continue
        sent = pipe.trajectories(step.command, 1.0 / RATE)
        for arm, joints in (("left", LEFT_ARM_JOINTS), ("right", RIGHT_ARM_JOINTS)):
            checker.check(joints, sent[arm].points)
    assert checker.messages > 40 and checker.found == []


def test_filter_that_cannot_run_at_the_measured_rate_falls_back_to_none():
    params = {"butterworth": {"cutoff_hz": 2.0}}
    pipe = ArmPipeline("butterworth", 15.0, params, speed_fraction=0.5)
    assert pipe.notice is None
    pipe.reset(4.0)     # frames 0.25 s apart: a 2 Hz cutoff is at the Nyquist frequency
    assert "butterworth" in pipe.notice and "none" in pipe.notice
    assert pipe.filter.name == "none"
    step = pipe.step(landmarks(REST_VECTOR), 0.0)
    assert step.command is not None and np.all(np.isfinite(step.command))
    # The configured filter is tried again at the next demonstration's rate.
    pipe.reset(30.0)
    assert pipe.filter.name == "butterworth"
