"""Closest reachable pose when out of reach: min-max link error against a scipy reference,
on real motion capture; the collision limit's second box; ties by sum, then continuity."""
import math

import numpy as np
import pytest

from peppertrace.bench import reach
from peppertrace.bench import reach_reference as ref
from peppertrace.core import bvh
from peppertrace.core.arm_ik import solve_left
from peppertrace.core.pepper import COLLISION_ELBOW_ROLL, COLLISION_ELBOW_YAW, within_limits
from peppertrace.core.synthetic import arm_directions

MIRROR = np.array([1.0, -1.0, 1.0])
TINY_BVH = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
  JOINT Arm
  {
    OFFSET 1 0 0
    CHANNELS 3 Zrotation Yrotation Xrotation
    End Site
    {
      OFFSET 2 0 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.5
0 0 0 0 0 0 0 0 0
1 2 3 90 0 0 0 0 90
"""


def left_x(out):
    """(pitch, roll, elbow yaw, bend) of solve_left's five angles."""
    return np.array([out[0], out[1], out[2], -out[3]])


def test_reference_chain_is_peppers_forward_kinematics():
    q = np.random.default_rng(0).uniform(-1.5, 1.5, (20, 10))
    d = arm_directions(q)
    for k in range(len(q)):
        e, f, _, _ = ref.links(ref.left_pose(q[k], "L"))
        np.testing.assert_allclose(np.stack([e, f]), d[k, :2], atol=1e-12)
        e, f, _, _ = ref.links(ref.left_pose(q[k], "R"))
        np.testing.assert_allclose(np.stack([e, f]), d[k, 2:] * MIRROR, atol=1e-12)


def test_bvh_reader_forward_kinematics_and_errors():
    m = bvh.parse(TINY_BVH)
    assert m.names == ["Hips", "Arm", "Arm_end"] and m.frames == 2 and m.frame_time == 0.5
    pos = bvh.joint_positions(m)
    np.testing.assert_allclose(pos[0], [[0, 0, 0], [1, 0, 0], [3, 0, 0]], atol=1e-12)
    # Root moved to (1, 2, 3) and turned 90 deg about z: the arm points along +y.
    np.testing.assert_allclose(pos[1], [[1, 2, 3], [1, 3, 3], [1, 5, 3]], atol=1e-12)
    with pytest.raises(bvh.BvhError, match="HIERARCHY"):
        bvh.parse("MOTION\nFrames: 1\n")
    with pytest.raises(bvh.BvhError, match="MOTION"):
        bvh.parse(TINY_BVH.split("MOTION")[0])
    with pytest.raises(bvh.BvhError, match="outside a joint"):
        bvh.parse("HIERARCHY\nOFFSET 1 2 3\n")
    with pytest.raises(bvh.BvhError, match="cut short"):
        bvh.parse(TINY_BVH.split("JOINT")[0])
    with pytest.raises(bvh.BvhError, match="no joint for landmark 11"):
        bvh.to_landmarks(m)


@pytest.fixture(scope="module")
def mocap():
    return reach.load_mocap()


def test_mocap_is_a_real_person(mocap):
    assert mocap.shape == (7184, 33, 3)
    rows = [11, 12, 13, 14, 15, 16, 23, 24]
    assert np.isfinite(mocap[:, rows]).all()
    # Upper arms keep their length (a rigid skeleton) and shoulders sit above the hips.
    upper = np.linalg.norm(mocap[:, 13] - mocap[:, 11], axis=1)
    assert upper.std() < 1e-6 * upper.mean()
    up = 0.5 * (mocap[:, 11] + mocap[:, 12] - mocap[:, 23] - mocap[:, 24])
    assert (up[:, 1] > 0).mean() > 0.95  # y is up in this file


def test_regret_on_real_mocap_within_target(mocap):
    """The project against the bounded optimiser on 40 frames spread over the 4-minute clip."""
    vectors = reach.retarget_sequence(mocap)
    assert all(v is not None and within_limits(v) for v in vectors)
    # Continuity: at 30 fps no shoulder or elbow joint jumps between branches (upper arm
    # first jumped by up to 3.6 rad on this clip).
    assert reach.largest_steps(vectors).max() < 0.5
    idx = np.linspace(0, len(mocap) - 1, 40).astype(int)
    errs, targets = reach.project_errors(mocap[idx], [vectors[i] for i in idx])
    opt = np.degrees(reach.optima(targets))
    proj = np.degrees(errs.max(1))
    regret = proj - opt
    out = opt > 0.5
    assert out.mean() > 0.3, "the clip must exercise out-of-reach poses"
    assert np.median(regret) <= 0.5 and np.percentile(regret, 95) <= 2.0, regret
    # The reference is a true optimum (to its tolerance): never worse than the project.
    assert regret.min() > -0.05, regret.min()
    # Reachable arms are met exactly.
    assert np.all(proj[opt < 1e-3] < 0.01)


def test_pose_best_reached_in_the_collision_box():
    """Elbow yaw -90 deg (beyond -60: bend cut at 78 deg) with the forearm asked to bend on
    to 100 deg: the best compromise stays in that box, at its 78 deg edge."""
    e, _, _, _ = ref.links(np.array([0.3, 0.4, math.radians(-90), COLLISION_ELBOW_ROLL]))
    _, f, _, _ = ref.links(np.array([0.3, 0.4, math.radians(-90), math.radians(100)]))
    x = left_x(solve_left(tuple(e), tuple(f), None, None))
    assert x[2] <= -COLLISION_ELBOW_YAW and x[3] <= COLLISION_ELBOW_ROLL + 1e-12
    mx = max(ref.errors(x, e, f))
    _, (best, _) = ref.solve(e, f)
    _, (box_a_only, _) = ref.solve(e, f, boxes=ref.BOXES[:1])
    assert mx <= best + math.radians(0.05)
    assert box_a_only > best + math.radians(1.0)  # the second box is what makes it good
    # Reachable inside that box: exact.
    _, f70, _, _ = ref.links(np.array([0.3, 0.4, math.radians(-90), math.radians(70)]))
    x = left_x(solve_left(tuple(e), tuple(f70), None, None))
    assert max(ref.errors(x, e, f70)) < 1e-6 and x[2] == pytest.approx(math.radians(-90))


def test_out_of_reach_trades_the_links_not_upper_arm_first():
    """Upper arm reachable, forearm not (bent 100 deg in the open box): the shoulder gives up
    a little so the worse link gets much better than with the upper arm exact."""
    x0 = np.array([0.3, 0.4, 0.5, math.radians(89.5)])
    e, _, _, _ = ref.links(x0)
    _, f, _, _ = ref.links(np.array([0.3, 0.4, 0.5, math.radians(110)]))
    upper_first = max(ref.errors(x0, e, f))
    x = left_x(solve_left(tuple(e), tuple(f), None, None))
    a, b = ref.errors(x, e, f)
    _, (best, _) = ref.solve(e, f)
    assert max(a, b) <= best + math.radians(0.05)
    assert max(a, b) < upper_first - math.radians(3.0)
    assert abs(a - b) < math.radians(0.1)  # balanced: neither link could improve alone


def test_ties_go_by_sum_then_to_the_previous_pose():
    """Upper arm across the chest (-y): unreachable, and its error is the same for every
    shoulder pitch. The forearm along -y too can be met from any pitch (sum tie-break: the
    forearm is met), so the pitch stays where the previous pose had it (continuity)."""
    u = f = (0.0, -1.0, 0.0)
    for pitch in (-0.9, 0.2, 1.1):
        prev = (pitch, 0.2, 0.0, -1.0, 0.0)
        x = left_x(solve_left(u, f, None, prev))
        a, b = ref.errors(x, np.array(u), np.array(f))
        assert a == pytest.approx(math.radians(90) + math.asin(0.015 / math.hypot(0.1812, 0.015,
                                                                                     0.00013)),
                                  abs=math.radians(0.6))
        assert b < math.radians(1.0)
        assert x[0] == pytest.approx(pitch, abs=0.05)
