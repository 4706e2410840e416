"""MediaPipe Pose's landmark indices that the arms are retargeted from (one list for everyone:
retargeting, the skeletal pipeline's checks, the skeleton drawing), and the one conversion
of a frame's landmarks to plain floats that the per-frame parts read (a numpy call on a
3-vector costs more than its arithmetic: FACTS.md section 6)."""
import numpy as np

L_SHOULDER, R_SHOULDER, L_ELBOW, R_ELBOW, L_WRIST, R_WRIST = 11, 12, 13, 14, 15, 16
L_PINKY, R_PINKY, L_INDEX, R_INDEX = 17, 18, 19, 20
L_HIP, R_HIP = 23, 24
REQUIRED_LANDMARKS = (L_SHOULDER, R_SHOULDER, L_ELBOW, R_ELBOW, L_WRIST, R_WRIST, L_HIP, R_HIP)
# Rows fetched per frame: the eight needed, then the hands (pinky, index; left, right).
RETARGET_ROWS = [L_SHOULDER, R_SHOULDER, L_ELBOW, R_ELBOW, L_WRIST, R_WRIST, L_HIP, R_HIP,
         L_PINKY, L_INDEX, R_PINKY, R_INDEX]


def landmark_rows(points):
    """(33, 3) landmarks as a list of [x, y, z] lists of floats (a ValueError naming the
    expected shape otherwise)."""
    pts = points if isinstance(points, np.ndarray) and points.dtype == np.float64 else \
        np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or pts.shape[0] < 25:
        raise ValueError(f"landmarks have shape {pts.shape}: expected (33, 3) MediaPipe Pose "
                         "landmarks (x, y, z per row, NaN rows for landmarks not found)")
    return pts.tolist()


def visibility_list(visibility):
    """MediaPipe's visibility (33,) as a list of floats, or None."""
    if visibility is None:
        return None
    return np.asarray(visibility, dtype=float).ravel().tolist()
