"""Each part on its own (core.imitation): real MediaPipe landmarks of a moving person
(test/data, Pose2Sim cam01) with one arm's landmarks taken away, as MediaPipe drops them."""
import math
from pathlib import Path

import numpy as np
import pytest

from peppertrace.core import skeletal_config
from peppertrace.core.camera_session import CameraWatch
from peppertrace.core.config import ConfigError
from peppertrace.core.filters import make_filter
from peppertrace.core.imitation import (GROUP_INDEX, GROUP_NAMES, REST_IMITATED,
                                        ImitationPipeline, arms_in_view, mediapipe_arms_visible)
from peppertrace.core.landmarks import R_ELBOW, R_WRIST, L_ELBOW
from peppertrace.core.pepper import IMITATED_JOINTS, joint_limits, max_velocity

DATA = Path(__file__).resolve().parents[1] / "data"
FPS = 60.0
WORLD = np.load(DATA / "pose2sim_cam01_moving_world.npy").astype(float)
VIS = np.load(DATA / "pose2sim_cam01_moving_visibility.npy").astype(float)
RIGHT = GROUP_INDEX["right_arm"]
LEFT = GROUP_INDEX["left_arm"]


def run(hide_right_from=None, hide_left=False, **kwargs):
    pipe = ImitationPipeline("mean", FPS, speed_fraction=0.5, **kwargs)
    steps = []
    for i, pts in enumerate(WORLD):
        pts = pts.copy()
        if hide_right_from is not None and i >= hide_right_from:
            pts[[R_ELBOW, R_WRIST]] = np.nan
        if hide_left:
            pts[L_ELBOW] = np.nan
        steps.append(pipe.step(pts, i / FPS, VIS[i]))
    return pipe, steps


def test_the_arm_in_view_is_imitated_and_the_hidden_one_holds_its_last_command():
    _, steps = run(hide_right_from=50)
    assert all(s.tracked["left_arm"] for s in steps)
    assert all(s.tracked["right_arm"] for s in steps[:50])
    assert not any(s.tracked["right_arm"] for s in steps[50:])
    held = steps[49].command[RIGHT]
    for s in steps[50:]:
        np.testing.assert_array_equal(s.command[RIGHT], held)
    # The left arm keeps following the person meanwhile.
    left = np.array([s.command[LEFT] for s in steps[50:]])
    assert np.ptp(left, axis=0).max() > 0.3


def test_an_arm_never_seen_rests_and_the_other_is_imitated():
    _, steps = run(hide_left=True)
    assert not any(s.tracked["left_arm"] for s in steps)
    assert all(s.tracked["right_arm"] for s in steps)
    for s in steps:
        np.testing.assert_array_equal(s.command[LEFT], REST_IMITATED[LEFT])


def test_every_part_commanded_is_finite_in_limits_and_within_its_speed_step():
    _, steps = run(hide_right_from=70)
    lo = np.array([joint_limits(j)[0] for j in IMITATED_JOINTS])
    hi = np.array([joint_limits(j)[1] for j in IMITATED_JOINTS])
    vmax = np.array([max_velocity(j) for j in IMITATED_JOINTS]) * 0.5
    commands = np.array([s.command for s in steps])
    assert np.all(np.isfinite(commands))
    assert np.all(commands >= lo - 1e-9) and np.all(commands <= hi + 1e-9)
    steps_per_frame = np.abs(np.diff(commands, axis=0))
    assert np.all(steps_per_frame <= vmax / FPS + 1e-9)
    # The head and the hands are seen on this clip; the right hand goes with its wrist.
    for g in ("head", "left_hand"):
        assert sum(s.tracked[g] for s in steps) > 80, g
    assert 0 < sum(s.tracked["right_hand"] for s in steps) <= 70
    assert not any(s.tracked["right_hand"] for s in steps[70:])


def test_parts_switched_off_are_never_tracked_and_stay_at_rest():
    pipe, steps = run(imitate={"arms": True, "head": False, "hands": False})
    for s in steps:
        assert s.tracked["left_arm"] and not s.tracked["head"] and not s.tracked["left_hand"]
        for g in ("head", "left_hand", "right_hand"):
            np.testing.assert_array_equal(s.command[GROUP_INDEX[g]], REST_IMITATED[GROUP_INDEX[g]])
    assert pipe.group_counts["head"] == 0
    _, steps = run(imitate={"arms": False, "head": True, "hands": True})
    assert not any(s.tracked["left_arm"] or s.tracked["right_arm"] for s in steps)
    assert any(s.tracked["head"] for s in steps)


def test_a_non_finite_head_value_is_never_sent_and_the_head_holds():
    class Seam:
        def __init__(self):
            self.n = 0

        def reset(self):
            pass

        def __call__(self, points, wanted, visibility=None):
            self.n += 1
            head = (0.3, 0.1) if self.n < 5 else (math.nan, 0.1)
            return {"head": head, "left_hand": None, "right_hand": None}

    pipe = ImitationPipeline("none", FPS, head_hands=Seam())
    out = [pipe.step(WORLD[i], i / FPS, VIS[i]) for i in range(10)]
    assert all(s.tracked["head"] for s in out[:4]) and not any(s.tracked["head"] for s in out[4:])
    for s in out[4:]:
        np.testing.assert_array_equal(s.command[GROUP_INDEX["head"]], out[3].command[GROUP_INDEX["head"]])


def test_visibility_of_each_arm_as_mediapipe_gives_it():
    pts = WORLD[0].copy()
    assert arms_in_view(pts) == {"left_arm": True, "right_arm": True}
    pts[R_WRIST] = np.nan
    assert arms_in_view(pts) == {"left_arm": True, "right_arm": False}
    vis = VIS[0].copy()
    vis[R_ELBOW] = 0.2
    assert mediapipe_arms_visible(vis, 0.5) == {"left_arm": True, "right_arm": False}
    assert mediapipe_arms_visible(None, 0.5) == {"left_arm": False, "right_arm": False}


def test_per_arm_events_say_which_arm_and_person_events_mean_any_arm():
    w = CameraWatch(1.0, "/camera")
    names = lambda evs: [e[0] for e in evs]  # noqa: E731
    both = {"left_arm": True, "right_arm": True}
    assert names(w.arm_events(both, True)) == ["person_found", "left_arm_found",
                                               "right_arm_found"]
    assert names(w.arm_events(both, True)) == []
    evs = w.arm_events({"left_arm": True, "right_arm": False}, True)
    assert names(evs) == ["right_arm_lost"] and "right arm lost" in evs[0][1]
    assert names(w.arm_events({"left_arm": False, "right_arm": False}, True)) == [
        "left_arm_lost", "person_lost"]
    evs = w.arm_events({"left_arm": False, "right_arm": True}, True)
    assert names(evs) == ["person_found", "right_arm_found"]
    assert "imitating the right arm" in evs[0][1]
    w.forget_person()
    assert names(w.arm_events({"left_arm": False, "right_arm": False}, False)) == ["person_lost"]


def test_imitate_config_is_checked_with_a_clear_message():
    cfg = skeletal_config.from_dict({"imitate": {"arms": True, "head": False}})
    assert cfg["imitate"] == {"arms": True, "head": False}
    with pytest.raises(ConfigError, match="unknown part.*legs"):
        skeletal_config.from_dict({"imitate": {"legs": True}})
    with pytest.raises(ConfigError, match="head must be true or false"):
        skeletal_config.from_dict({"imitate": {"head": "yes"}})
    assert skeletal_config.from_dict({})["head_command_topic"] == "/pepper_dcm/Head_controller/command"


def test_filters_run_on_the_head_and_hands_vector_too():
    f = make_filter("mean", FPS, 4, window=3)
    outs = [f(np.array([0.1, 0.2, 0.5, 0.6]) * k, k / FPS) for k in range(1, 5)]
    np.testing.assert_allclose(outs[-1], np.array([0.1, 0.2, 0.5, 0.6]) * 3)
    with pytest.raises(ValueError, match=r"expected \(4,\)"):
        f(np.zeros(10), 1.0)
    assert tuple(GROUP_NAMES) == ("left_arm", "right_arm", "head", "left_hand", "right_hand")


def test_head_and_hands_start_from_the_measured_pose_at_their_speed():
    from peppertrace.core.pepper import OTHER_JOINTS_AT_REST, REST_POSTURE
    pose = {**REST_POSTURE, **OTHER_JOINTS_AT_REST, "HeadYaw": -1.5}
    pipe = ImitationPipeline("none", FPS, speed_fraction=0.5)
    pipe.reset(FPS, pose)
    first = pipe.step(WORLD[0], 0.0, VIS[0])
    assert first.tracked["head"]
    yaw = first.command[GROUP_INDEX["head"][0]]
    # The person looks about ahead: the head starts toward it, one frame's step at most.
    assert -1.5 < yaw <= -1.5 + max_velocity("HeadYaw") * 0.5 / FPS + 1e-9
