"""Cross-checks: the benchmark's straightforward reference agrees with the core pipeline,
and the core modules of issue 3 import neither ROS nor Qt."""
import subprocess
import sys

import numpy as np

from peppertrace.bench.core import ReferencePipeline, reference_retarget
from peppertrace.core.filters import make_filter
from peppertrace.core.retargeting import landmarks_to_vector
from peppertrace.core.safety import SafetyStage
from peppertrace.core.synthetic import human_landmarks, random_poses


def test_reference_ik_agrees_on_well_conditioned_reachable_poses():
    q = random_poses(500, np.random.default_rng(21))
    ok = (np.abs(q[:, [1, 6]]).max(1) < 1.3) & (np.abs(q[:, [3, 8]]).min(1) > 0.1)
    lm = human_landmarks(q[ok], np.random.default_rng(22), noise_m=0.0, hands=False)
    for p, expect in zip(lm, q[ok]):
        ref = reference_retarget(p)
        ours = landmarks_to_vector(p)
        np.testing.assert_allclose(ref[[0, 1, 2, 3, 5, 6, 7, 8]], ours[[0, 1, 2, 3, 5, 6, 7, 8]],
                                   atol=1e-9)
        np.testing.assert_allclose(ours[[0, 1, 2, 3]], expect[[0, 1, 2, 3]], atol=1e-9)


def test_reference_pipeline_agrees_with_core_pipeline():
    q = random_poses(40, np.random.default_rng(23))
    q = q[(np.abs(q[:, [1, 6]]).max(1) < 1.3) & (np.abs(q[:, [3, 8]]).min(1) > 0.1)]
    lm = human_landmarks(q, np.random.default_rng(24), noise_m=0.0, hands=False)
    ref = ReferencePipeline()
    filt, safety = make_filter("one_euro", 30.0), SafetyStage(0.5)
    for k, p in enumerate(lm):
        t = k / 30.0
        expect = ref(p, t)
        got, _ = safety.apply(filt(landmarks_to_vector(p), t), t)
        np.testing.assert_allclose(got[[0, 1, 2, 3, 5, 6, 7, 8]], expect[[0, 1, 2, 3, 5, 6, 7, 8]],
                                   atol=1e-9)


def test_core_modules_import_no_ros_or_qt():
    code = ("import sys; import peppertrace.core.retargeting, peppertrace.core.filters, "
            "peppertrace.core.safety, peppertrace.core.trajectory, peppertrace.core.synthetic; "
            "bad = [m for m in ('rospy', 'rosbag', 'cv_bridge', 'PyQt5', 'pyqtgraph') "
            "if m in sys.modules]; print(bad); sys.exit(1 if bad else 0)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
