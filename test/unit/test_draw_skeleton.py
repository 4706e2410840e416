"""io.pose.draw_skeleton: the skeleton drawn on a frame (the node's feed, the GUI sample)."""
import numpy as np

from peppertrace.io.pose import PoseResult, draw_skeleton


def _pose(pixels, visibility=1.0):
    return PoseResult(np.asarray(pixels, float), np.full(33, visibility), None, 64, 48)


def test_a_copy_is_drawn_on_and_the_frame_is_left_alone():
    frame = np.zeros((48, 64, 3), np.uint8)
    rng = np.random.default_rng(2)
    out = draw_skeleton(frame, _pose(rng.random((33, 2)) * [64, 48]))
    assert out is not frame and out.any() and not frame.any()


def test_a_landmark_without_a_finite_position_is_left_out_not_an_error():
    frame = np.zeros((48, 64, 3), np.uint8)
    pixels = np.tile([32.0, 24.0], (33, 1))
    pixels[11] = np.nan
    out = draw_skeleton(frame, _pose(pixels))
    assert out[24, 32].any(), "the finite landmarks are drawn"


def test_landmarks_below_min_visibility_are_not_drawn():
    frame = np.zeros((48, 64, 3), np.uint8)
    out = draw_skeleton(frame, _pose(np.tile([32.0, 24.0], (33, 1)), visibility=0.1), 0.5)
    assert not out.any()
