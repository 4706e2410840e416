"""Depth aligned to colour from intrinsics and extrinsics (peppertrace.core.align), pure numpy."""
import numpy as np

from peppertrace.core.align import align_depth_to_color, is_aligned
from peppertrace.core.depth import Intrinsics


def test_same_camera_is_already_aligned():
    intr = Intrinsics(100.0, 100.0, 31.5, 23.5)
    assert is_aligned((48, 64), intr, (48, 64), intr, np.eye(3), np.zeros(3))
    assert not is_aligned((48, 64), intr, (96, 128), intr, np.eye(3), np.zeros(3))
    assert not is_aligned((48, 64), intr, (48, 64), intr, np.eye(3), [0.01, 0, 0])


def test_a_sideways_lens_shifts_depth_by_the_parallax():
    """A wall 2 m away seen by a colour lens 20 mm to the side: every depth moves by
    fx * tx / z = 4 px, at twice the resolution of the depth image."""
    depth = np.zeros((40, 60), np.uint16)
    depth[10:30, 20:40] = 2000
    d_intr = Intrinsics(200.0, 200.0, 29.5, 19.5)
    c_intr = Intrinsics(400.0, 400.0, 59.5, 39.5)      # the same view at 120x80
    out = align_depth_to_color(depth, d_intr, c_intr, (80, 120), np.eye(3), [0.02, 0, 0], 0.001)
    assert out.shape == (80, 120) and out.dtype == np.uint16
    cols = np.nonzero(out.any(axis=0))[0]
    rows = np.nonzero(out.any(axis=1))[0]
    # 20 depth pixels become 40 colour pixels, shifted by 400 * 0.02 / 2 = 4 px; as in
    # librealsense, a footprint spans its rounded corners inclusive (one more column, row).
    assert (cols.min(), cols.max()) == (40 + 4, 80 + 4)
    assert (rows.min(), rows.max()) == (20, 60)
    assert set(np.unique(out)) == {0, 2000}
    assert (out[20:61, 44:85] == 2000).all()     # no holes inside: each pixel's footprint fills


def test_the_nearest_surface_wins_and_points_behind_the_lens_are_dropped():
    depth = np.full((20, 20), 3000, np.uint16)
    depth[5:15, 5:15] = 1000
    intr = Intrinsics(50.0, 50.0, 9.5, 9.5)
    # 50 mm sideways: the box (1 m) moves 2.5 px, the wall (3 m) 0.8 px; where both land the
    # box, in front, wins.
    side = align_depth_to_color(depth, intr, intr, (20, 20), np.eye(3), [0.05, 0, 0], 0.001)
    assert (side[10, 15:18] == 1000).all() and side[10, 19] == 3000
    assert np.isin(side, [0, 1000, 3000]).all()
    # 1.1 m back: the box (1 m) is behind the colour lens, the wall (3 m) 1.9 m in front.
    back = align_depth_to_color(depth, intr, intr, (20, 20), np.eye(3), [0.0, 0.0, -1.1], 0.001)
    assert 1000 not in back and back[10, 0] == 3000 and back[10, 10] == 0
