"""Hand openness: the mapping, the hysteresis, None when unseen (real Pose landmarks where it
matters: test/data/pose2sim_cam01_*; real photos: test_perception_images.py)."""
from pathlib import Path

import numpy as np
import pytest

from peppertrace.core import hands
from peppertrace.core.hands import HAND_RANGE, HandOpenness, openness_from_hand21, openness_from_pose

DATA = Path(__file__).resolve().parents[1] / "data"


def _load(name):
    return (np.load(DATA / f"pose2sim_cam01_{name}_world.npy").astype(float),
            np.load(DATA / f"pose2sim_cam01_{name}_visibility.npy").astype(float))


def _hand21(openness, rng=None, jitter=0.0):
    """A hand whose fingers are stretched to `openness` on openness_from_hand21's scale."""
    h = np.zeros((21, 3))
    ratio = hands.FIST_TIP_RATIO + openness * (hands.OPEN_TIP_RATIO - hands.FIST_TIP_RATIO)
    for k, (mcp, tip) in enumerate(hands._FINGERS):
        d = np.array([1.0, 0.2 * (k - 1.5), 0.0])
        d /= np.linalg.norm(d)
        h[mcp] = 0.09 * d
        r = ratio + (rng.normal(0, jitter) if rng is not None else 0.0)
        h[tip] = 0.09 * r * d
    return h


def test_hand21_scale():
    assert openness_from_hand21(_hand21(0.0)) == pytest.approx(0.0)
    assert openness_from_hand21(_hand21(1.0)) == pytest.approx(1.0)
    assert openness_from_hand21(_hand21(0.4)) == pytest.approx(0.4)
    bad = _hand21(0.5)
    bad[3] = np.nan
    assert openness_from_hand21(bad) is None
    assert openness_from_hand21(np.zeros((5, 3))) is None


def test_hysteresis_holds_a_jittering_hand_and_follows_a_real_change():
    world, vis = _load("still")
    h = HandOpenness("L")
    rng = np.random.default_rng(0)
    first = h.update(world[0], vis[0], hand21=_hand21(0.5))
    outs = {h.update(world[0], vis[0], hand21=_hand21(0.5, rng, jitter=0.05)) for _ in range(200)}
    assert outs == {first}  # fingertip jitter (openness sigma ~0.03) moves nothing
    opened = h.update(world[0], vis[0], hand21=_hand21(1.0))
    closed = h.update(world[0], vis[0], hand21=_hand21(0.0))
    assert opened == pytest.approx(HAND_RANGE[1]) and closed == pytest.approx(HAND_RANGE[0])
    # A small step back is absorbed; one past the band is followed.
    assert h.update(world[0], vis[0], hand21=_hand21(0.1)) == closed
    assert h.update(world[0], vis[0], hand21=_hand21(0.6)) > closed + 0.2


def test_pose_only_on_real_still_and_moving_landmarks():
    for name in ("still", "moving"):
        world, vis = _load(name)
        for side in "LR":
            h = HandOpenness(side)
            out = [h.update(p, v) for p, v in zip(world, vis)]
            assert all(o is not None and HAND_RANGE[0] <= o <= HAND_RANGE[1] for o in out)
            if name == "still":
                assert len(set(out)) == 1  # a still hand does not flicker
    # The man's relaxed, open hands read open.
    raw = [openness_from_pose(p, "R", v) for p, v in zip(*_load("moving"))]
    assert np.median(raw) > 0.5


def test_none_while_the_hand_is_not_seen_then_afresh():
    world, vis = _load("still")
    h = HandOpenness("R")
    assert h.update(world[0], vis[0]) is not None
    dim = vis[0].copy()
    dim[22] = 0.1  # right thumb
    assert h.update(world[0], dim) is None
    gone = world[0].copy()
    gone[16] = np.nan
    assert h.update(gone, None) is None
    assert h.update(world[0], vis[0], hand21=_hand21(0.0)) == pytest.approx(HAND_RANGE[0])
    with pytest.raises(ValueError, match="neither"):
        HandOpenness("X")
    with pytest.raises(ValueError, match="expected \\(33, 3\\)"):
        openness_from_pose(np.zeros((4, 3)), "L")
