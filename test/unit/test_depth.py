"""Depth lifting: robust window median, invalid values, both encodings, back-projection."""
import numpy as np
import pytest

from peppertrace.core.depth import (Intrinsics, depth_problem, depth_scale_for_encoding,
                                    intrinsics_from_matrix, lift_landmarks, robust_depths,
                                    scale_intrinsics)

INTR = Intrinsics(600.0, 500.0, 320.0, 240.0)


def plane(value, dtype=np.uint16, shape=(480, 640)):
    return np.full(shape, value, dtype=dtype)


def test_backprojection_mm_and_metres_agree():
    px = np.array([[320.0, 240.0], [620.0, 40.0], [20.5, 400.2]])
    mm = lift_landmarks(px, None, plane(2500), INTR)
    m = lift_landmarks(px, None, plane(2.5, np.float32), INTR)
    np.testing.assert_allclose(mm, m, atol=1e-6)
    np.testing.assert_allclose(mm[0], [0, 0, 2.5])
    np.testing.assert_allclose(mm[1], [(620 - 320) * 2.5 / 600, (40 - 240) * 2.5 / 500, 2.5])


def test_median_ignores_zeros_holes_and_outliers():
    d = plane(0)
    d[98:103, 198:203] = 2000
    d[100, 200] = 0          # hole under the landmark itself
    d[99, 199] = 60000       # flying pixel, out of range
    d[101, 201] = 100        # too near
    z = robust_depths(np.array([[200.0, 100.0]]), d, 0.001, window=5, min_m=0.2, max_m=6.0)
    assert z[0] == pytest.approx(2.0)


def test_even_count_median_and_nan_pixels():
    d = plane(np.nan, np.float32)
    d[10, 10] = 1.0
    d[10, 11] = 2.0
    z = robust_depths(np.array([[10.0, 10.0]]), d, 1.0, window=3, min_m=0.2, max_m=6.0)
    assert z[0] == pytest.approx(1.5)


def test_missing_rows_are_nan():
    px = np.array([[320.0, 240.0], [-50.0, 10.0], [np.nan, np.nan], [100.0, 100.0], [5.0, 5.0]])
    vis = np.array([0.9, 0.9, 0.9, 0.1, 0.9])
    d = plane(1500)
    d[:20, :20] = 0
    out = lift_landmarks(px, vis, d, INTR, window=5)
    assert np.all(np.isfinite(out[0]))
    assert np.all(np.isnan(out[1:]))


def test_window_at_image_border_uses_inside_pixels():
    d = plane(0)
    d[0, 0] = 3000
    out = lift_landmarks(np.array([[0.0, 0.0]]), None, d, INTR, window=5)
    assert out[0, 2] == pytest.approx(3.0)


def test_encodings_and_problems():
    assert depth_scale_for_encoding("16UC1") == 0.001
    assert depth_scale_for_encoding("32FC1") == 1.0
    assert depth_scale_for_encoding("rgb8") is None
    assert "all zeros" in depth_problem(plane(0))
    assert "NaN" in depth_problem(plane(np.nan, np.float32))
    assert "colour is" in depth_problem(plane(1000), (720, 1280, 3))
    assert "one channel" in depth_problem(np.zeros((4, 4, 3), np.uint16))
    assert depth_problem(plane(1000), (480, 640, 3)) is None


def test_intrinsics_from_matrix_and_scaling():
    k = intrinsics_from_matrix([600, 0, 320, 0, 500, 240, 0, 0, 1])
    assert k == INTR
    assert intrinsics_from_matrix([[600, 0, 320], [0, 500, 240], [0, 0, 1]]) == INTR
    with pytest.raises(ValueError, match="3x3"):
        intrinsics_from_matrix([1, 2, 3])
    half = scale_intrinsics(INTR, (640, 480), (320, 240))
    assert half.fx == pytest.approx(300) and half.cx == pytest.approx(159.75)
