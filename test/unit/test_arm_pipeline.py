"""The live path's core: safety stage and command timing (the one rule) seeded from the measured
pose, and the filter fallback."""
import numpy as np
import pytest

from peppertrace.core.arm_pipeline import ArmPipeline
from peppertrace.core.command_rule import RuleChecker
from peppertrace.core.command_timing import CommandTiming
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
    timing = CommandTiming(0.5, command_time_s=0.01)
    timing.reset(measured)
    points = timing.points(step.command, RATE)
    assert points[-1][1] >= reach / (0.5 * 7.34) - 1e-9
    checker = RuleChecker(0.5, measured)
    assert checker.check(LEFT_ARM_JOINTS + RIGHT_ARM_JOINTS, points) == []
    # Unseeded, the same command would have gone out in the minimum time: a jump.
    assert CommandTiming(0.5, command_time_s=0.01).points(step.command, RATE)[-1][1] == 0.01


def test_unseeded_pipeline_still_streams_and_every_message_keeps_the_rule():
    pipe = ArmPipeline("mean", RATE, speed_fraction=0.5)
    timing = CommandTiming(0.5)
    checker = RuleChecker(0.5)
    rng = np.random.default_rng(3)
    q = REST_VECTOR.copy()
    for k in range(40):
        q = q + rng.normal(0, 0.2, 10)
        step = pipe.step(landmarks(q), k / RATE)
        if step.command is None:
            continue
        points = timing.points(step.command, RATE)
        for sl, joints in ((slice(0, 5), LEFT_ARM_JOINTS), (slice(5, 10), RIGHT_ARM_JOINTS)):
            checker.check(joints, [(q[sl], t) for q, t in points])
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
