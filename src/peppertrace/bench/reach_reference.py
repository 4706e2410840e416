"""Reference for the closest reachable arm pose: a bounded numerical optimiser (scipy).

Not on the runtime path: the benchmark and the tests measure the project's analytic solver
(peppertrace.core.arm_reach) against it. For one left arm (the right is solved mirrored) and
unit target directions u (upper arm) and f (forearm) in the body frame, it looks for the pose
(ShoulderPitch, ShoulderRoll, ElbowYaw, bend = -ElbowRoll) that minimises the larger of the
two link-direction errors, over Pepper's feasible set: the joint limits with the elbow collision
limit, i.e. the union of two boxes (elbow yaw above -60 deg with the full bend, or yaw at or
below -60 deg with the bend cut at 78 deg). Both boxes are searched:

1. scipy.optimize.least_squares (bounded, analytic Jacobian) on the stacked chord residuals
   (e - u, w (F - f)) from several starts per box, for a few weights w (each weight is
   another trade-off between the links, so the starts cover the compromise curve);
2. the best of those polished by SLSQP on the min-max form: min t s.t. |e - u|^2 <= t,
   |F - f|^2 <= t (a chord is monotone in its angle, so the optimum is the same).

The result is scored by the true objective (larger angle, then their sum). The chain is
written out here in closed form (checked against peppertrace.core.pepper's forward kinematics
in the tests) so that the optimiser gets exact derivatives.
"""
import math

import numpy as np
from scipy.optimize import least_squares, minimize

from ..core.pepper import (COLLISION_ELBOW_ROLL, COLLISION_ELBOW_YAW, ELBOW_OFFSET,
                           FOREARM_PITCH, JOINT_LIMITS)

_A = np.array(ELBOW_OFFSET) / np.linalg.norm(ELBOW_OFFSET)
_P = JOINT_LIMITS["LShoulderPitch"]
_R = JOINT_LIMITS["LShoulderRoll"]
_Y = JOINT_LIMITS["LElbowYaw"]
_B = (-JOINT_LIMITS["LElbowRoll"][1], -JOINT_LIMITS["LElbowRoll"][0])
# The two boxes of (pitch, roll, elbow yaw, bend).
BOXES = (
    (np.array([_P[0], _R[0], -COLLISION_ELBOW_YAW, _B[0]]), np.array([_P[1], _R[1], _Y[1], _B[1]])),
    (np.array([_P[0], _R[0], _Y[0], _B[0]]),
     np.array([_P[1], _R[1], -COLLISION_ELBOW_YAW, COLLISION_ELBOW_ROLL])),
)
WEIGHTS = (0.3, 1.0, 3.0)
STARTS_PER_BOX = 4
_C9, _S9 = math.cos(FOREARM_PITCH), math.sin(FOREARM_PITCH)
_RY9 = np.array([[_C9, 0.0, _S9], [0.0, 1.0, 0.0], [-_S9, 0.0, _C9]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]), \
        np.array([[-s, 0.0, c], [0.0, 0.0, 0.0], [-c, 0.0, -s]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]), \
        np.array([[-s, -c, 0.0], [c, -s, 0.0], [0.0, 0.0, 0.0]])


def links(x):
    """(e, F, de/dx (3, 4), dF/dx (3, 4)): unit upper-arm and forearm directions of the left
    arm (torso frame) for x = (pitch, roll, elbow yaw, bend), with their derivatives."""
    p, r, y, b = x
    ry, dry = _ry(p)
    rz, drz = _rz(r)
    rot = ry @ rz
    cb, sb, cy, sy = math.cos(b), math.sin(b), math.cos(y), math.sin(y)
    fd = np.array([cb, -sb * cy, -sb * sy])
    fd_y = np.array([0.0, sb * sy, -sb * cy])
    fd_b = np.array([-sb, -cb * cy, -cb * sy])
    g = _RY9 @ fd
    e = rot @ _A
    f = rot @ g
    de = np.stack([dry @ rz @ _A, ry @ drz @ _A, np.zeros(3), np.zeros(3)], 1)
    m = rot @ _RY9
    df = np.stack([dry @ rz @ g, ry @ drz @ g, m @ fd_y, m @ fd_b], 1)
    return e, f, de, df


def errors(x, u, f):
    """(upper-arm error, forearm error) in radians for left-arm pose x."""
    e, fa, _, _ = links(x)
    return (math.acos(min(1.0, max(-1.0, float(e @ u)))),
            math.acos(min(1.0, max(-1.0, float(fa @ f)))))


def _score(x, u, f):
    a, b = errors(x, u, f)
    return (max(a, b), a + b)


def _least_squares(x0, lo, hi, u, f, w):
    def res(x):
        e, fa, _, _ = links(x)
        return np.concatenate([e - u, w * (fa - f)])

    def jac(x):
        _, _, de, df = links(x)
        return np.vstack([de, w * df])

    return least_squares(res, x0, jac=jac, bounds=(lo, hi), method="trf", xtol=1e-10,
                         ftol=1e-10, max_nfev=60).x


def _minmax(x0, lo, hi, u, f):
    e, fa, _, _ = links(x0)
    t0 = max(float((e - u) @ (e - u)), float((fa - f) @ (fa - f)))
    z0 = np.append(x0, t0)

    def con(z):
        e, fa, _, _ = links(z[:4])
        return np.array([z[4] - (e - u) @ (e - u), z[4] - (fa - f) @ (fa - f)])

    def con_jac(z):
        e, fa, de, df = links(z[:4])
        return np.array([np.append(-2.0 * (e - u) @ de, 1.0), np.append(-2.0 * (fa - f) @ df, 1.0)])

    out = minimize(lambda z: z[4], z0, jac=lambda z: np.array([0, 0, 0, 0, 1.0]), method="SLSQP",
                   bounds=list(zip(np.append(lo, 0.0), np.append(hi, 4.0))),
                   constraints=[{"type": "ineq", "fun": con, "jac": con_jac}],
                   options={"maxiter": 100, "ftol": 1e-12})
    return np.clip(out.x[:4], lo, hi)


def solve(u, f, rng=None, starts=STARTS_PER_BOX, boxes=BOXES):
    """Best left-arm pose x = (pitch, roll, elbow yaw, bend) for unit targets u, f, and its
    (max error, sum of errors) in radians, searched over `boxes`. Deterministic for a given
    `rng` seed."""
    rng = np.random.default_rng(0) if rng is None else rng
    u, f = np.asarray(u, float), np.asarray(f, float)
    best, best_score = None, None
    for lo, hi in boxes:
        pool = []
        x0s = [0.5 * (lo + hi)] + [lo + (hi - lo) * rng.uniform(0.05, 0.95, 4)
                                   for _ in range(starts - 1)]
        for x0 in x0s:
            for w in WEIGHTS:
                x = _least_squares(x0, lo, hi, u, f, w)
                pool.append((_score(x, u, f), x))
        pool.sort(key=lambda s: s[0])
        for _, x in pool[:3]:
            xm = _minmax(x, lo, hi, u, f)
            pool.append((_score(xm, u, f), xm))
        score, x = min(pool, key=lambda s: s[0])
        if best_score is None or score < best_score:
            best, best_score = x, score
    return best, best_score


# --- the body frame and link targets of a frame of landmarks (independent of core) ---------

def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def body_targets(points):
    """(4, 3) unit targets in the body frame for one frame of (33, 3) landmarks:
    left upper arm, left forearm, and the right arm's two mirrored onto the left (y negated)."""
    p = np.asarray(points, float)
    y = _unit(p[11] - p[12])
    up = 0.5 * (p[11] + p[12]) - 0.5 * (p[23] + p[24])
    z = _unit(up - (up @ y) * y)
    rot = np.stack([np.cross(y, z), y, z])
    out = np.stack([_unit(rot @ (p[13] - p[11])), _unit(rot @ (p[15] - p[13])),
                    _unit(rot @ (p[14] - p[12])), _unit(rot @ (p[16] - p[14]))])
    out[2:, 1] *= -1.0
    return out


def left_pose(vector, side):
    """The (pitch, roll, elbow yaw, bend) of one arm of a 10-angle vector, mirrored onto the
    left for side 'R'."""
    v = np.asarray(vector, float)
    if side == "L":
        return np.array([v[0], v[1], v[2], -v[3]])
    return np.array([v[5], -v[6], -v[7], v[8]])
