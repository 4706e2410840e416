"""Pepper's left arm by analytic inverse kinematics: upper-arm and forearm directions
(body frame) -> five angles, the closest reachable pose.

peppertrace.core.retargeting builds the body frame from MediaPipe's landmarks and solves the
right arm as the mirror image of the left through this module.

The inverse kinematics follows the URDF (peppertrace.core.pepper): the elbow sits 0.015 m off
the shoulder's x axis and the forearm frame is pitched -9 deg, so the shoulder pitch/roll are
solved for the true shoulder->elbow vector and the elbow yaw/roll in the true forearm frame.
The right arm is solved as the mirror image of the left (reflecting y maps Pepper's right chain
onto its left one with roll and yaw negated).

"Closest reachable pose", precisely: the pose whose larger link-direction error (upper arm,
forearm) is smallest, then the smaller sum of the two, then the one nearest `previous`
(peppertrace.core.arm_reach, which refines this module's candidates when the pose is out of
reach). The candidates: the shoulder poses nearest the upper arm, each with the forearm as
close as the elbow can reach given that shoulder (joint limits and Aldebaran's elbow collision
limit). `previous` also fixes what the geometry leaves free: the elbow yaw of a straight arm,
the shoulder pitch with the upper arm on the shoulder axis (T-pose), and which side an
unreachable elbow yaw or wrist yaw is clamped to.

Wrist yaw follows the hand when MediaPipe's pinky and index landmarks are there: the palm's
normal, seen from the forearm, gives the angle (peppertrace.core.wrist: at WristYaw 0 the palm
faces the wrist frame's -z, as the URDF's fingers say).
"""
import math

from .pepper import (ARM_JOINTS, COLLISION_ELBOW_ROLL, COLLISION_ELBOW_YAW, ELBOW_OFFSET,
                     FOREARM_PITCH, JOINT_LIMITS)
from .wrist import wrist_yaw as _wrist_yaw

# Two candidate poses whose errors differ by less than this are a tie, settled by `previous`.
TIE_RAD = math.radians(0.5)
# Below this bend a previous elbow yaw is kept: the yaw of a near-straight arm is noise.
STRAIGHT_RAD = math.radians(2.0)
# With the upper arm this close to the shoulder axis (sine of the angle), the previous
# shoulder pitch is also tried: there pitch and elbow yaw trade places almost freely.
NEAR_POLE_SIN = math.sin(math.radians(10.0))

_AX, _AY, _AZ = ELBOW_OFFSET
_A = math.sqrt(_AX * _AX + _AY * _AY + _AZ * _AZ)
_RHO = math.hypot(_AX, _AY)
_PHI = math.atan2(_AY, _AX)
_C9, _S9 = math.cos(FOREARM_PITCH), math.sin(FOREARM_PITCH)
_PITCH_LO, _PITCH_HI = JOINT_LIMITS["LShoulderPitch"]
_ROLL_LO, _ROLL_HI = JOINT_LIMITS["LShoulderRoll"]
_EYAW_LO, _EYAW_HI = JOINT_LIMITS["LElbowYaw"]
_BEND_MIN = -JOINT_LIMITS["LElbowRoll"][1]
_BEND_MAX = -JOINT_LIMITS["LElbowRoll"][0]
_BEND_MAX_COLLISION = COLLISION_ELBOW_ROLL
_COLLISION_YAW = -COLLISION_ELBOW_YAW
_TWO_PI = 2.0 * math.pi
_LOWER = [JOINT_LIMITS[j][0] for j in ARM_JOINTS]
_UPPER = [JOINT_LIMITS[j][1] for j in ARM_JOINTS]
_POLE_PITCHES = [(_PITCH_LO + (_PITCH_HI - _PITCH_LO) * k / 24.0) for k in range(25)]
# Elbow-yaw/bend regions of the left forearm: the collision limit cuts the bend at 78 deg
# for yaw <= -60 deg, so the reachable set is the union of two lat-long rectangles.
_FOREARM_REGIONS = ((_COLLISION_YAW + 1e-9, _EYAW_HI, _BEND_MAX), (_EYAW_LO, _COLLISION_YAW, _BEND_MAX_COLLISION))

_acos, _asin, _atan2, _cos, _sin, _sqrt = math.acos, math.asin, math.atan2, math.cos, math.sin, math.sqrt
# Per region, its two edge yaws with (-cos, -sin) (the half-plane's direction) and (cos, sin).
_EDGES = tuple((lo, hi, bmax, tuple((y, -_cos(y), -_sin(y), _cos(y), _sin(y)) for y in (lo, hi)))
               for lo, hi, bmax in _FOREARM_REGIONS)
_TIE_DOT = 1.0 - _cos(TIE_RAD)


def _wrap(a):
    """Angle into (-pi, pi]."""
    if -math.pi < a <= math.pi:
        return a
    a = math.fmod(a + math.pi, _TWO_PI)
    if a <= 0.0:
        a += _TWO_PI
    return a - math.pi


def _clamp_arc(a, lo, hi, prefer=None):
    """The angle in [lo, hi] nearest `a` on the circle; `prefer` breaks a near-tie."""
    a = _wrap(a)
    if lo <= a <= hi:
        return a
    d_lo = abs(_wrap(a - lo))
    d_hi = abs(_wrap(a - hi))
    if prefer is not None and abs(d_lo - d_hi) < TIE_RAD:
        return lo if abs(prefer - lo) < abs(prefer - hi) else hi
    return lo if d_lo < d_hi else hi


def _dot_to_angle(d):
    return _acos(1.0 if d > 1.0 else (-1.0 if d < -1.0 else d))


# --- the left arm (the right is solved mirrored) -------------------------------------------

def _elbow_dir(p, r):
    """Unit shoulder->elbow direction for shoulder pitch p, roll r (left arm, torso frame)."""
    cp, sp, cr, sr = _cos(p), _sin(p), _cos(r), _sin(r)
    vx = _AX * cr - _AY * sr
    vy = _AX * sr + _AY * cr
    return ((cp * vx + sp * _AZ) / _A, vy / _A, (-sp * vx + cp * _AZ) / _A)


def _pitch_for(r, ux, uz):
    """Shoulder pitch that puts the elbow at the longitude of (ux, uz) for roll r."""
    vx = _AX * _cos(r) - _AY * _sin(r)
    return _wrap(_atan2(_AZ, vx) - _atan2(uz, ux))


def _best_roll(p, ux, uy, uz):
    """Roll in limits whose elbow direction is nearest u at fixed pitch p."""
    cp, sp = _cos(p), _sin(p)
    wx, wy, wz = cp * ux - sp * uz, uy, sp * ux + cp * uz  # Ry(p)^T u
    r = _atan2(_AX * wy - _AY * wx, _AX * wx + _AY * wy)
    return _clamp_arc(r, _ROLL_LO, _ROLL_HI)


def _shoulder_candidates(ux, uy, uz, prev):
    """(error, pitch, roll) shoulder poses nearest the upper-arm direction u, best first.

    Both roll branches (the elbow passes the shoulder axis at roll = 90 deg - 4.7 deg), each
    with the pitch that matches u's longitude; where that pitch is out of range, the boundary
    pitches; near the shoulder axis, the previous pitch.
    """
    s = _A * uy / _RHO
    s = 1.0 if s > 1.0 else (-1.0 if s < -1.0 else s)
    lat = _asin(s)
    horizontal = math.hypot(ux, uz)
    near_pole = horizontal < NEAR_POLE_SIN
    pitches = []
    out_of_range = False
    for r in (lat - _PHI, math.pi - lat - _PHI):
        r = _ROLL_LO if r < _ROLL_LO else (_ROLL_HI if r > _ROLL_HI else r)
        p = _pitch_for(r, ux, uz)
        if _PITCH_LO <= p <= _PITCH_HI:
            pitches.append((p, r))
        else:
            out_of_range = True
    extra = []
    if out_of_range:
        extra += [_PITCH_LO, _PITCH_HI]
    if near_pole and prev is not None:
        extra.append(prev[0])
    for p in extra:
        pitches.append((p, _best_roll(p, ux, uy, uz)))
    scored = []
    for p, r in pitches:
        ex, ey, ez = _elbow_dir(p, r)
        scored.append((_dot_to_angle(ex * ux + ey * uy + ez * uz), p, r))
    scored.sort()
    return scored, near_pole


def _upper_frame(p, r):
    """Columns (x, y, z) of the elbow-yaw joint frame for shoulder pitch p and roll r."""
    cp, sp, cr, sr = _cos(p), _sin(p), _cos(r), _sin(r)
    c0 = (cp * cr, sr, -sp * cr)
    c1 = (-cp * sr, cr, sp * sr)
    c2 = (sp, 0.0, cp)
    # Times Ry(FOREARM_PITCH) on the right.
    x = (_C9 * c0[0] - _S9 * c2[0], _C9 * c0[1], _C9 * c0[2] - _S9 * c2[2])
    z = (_S9 * c0[0] + _C9 * c2[0], _S9 * c0[1], _S9 * c0[2] + _C9 * c2[2])
    return x, c1, z


def _forearm_dir(yaw, bend):
    """Forearm direction in the elbow-yaw frame for elbow yaw and bend (= -LElbowRoll)."""
    sb = _sin(bend)
    return _cos(bend), -sb * _cos(yaw), -sb * _sin(yaw)


def _solve_forearm(fx, fy, fz, prev_yaw):
    """(elbow yaw, bend, dot) nearest the forearm direction f given in the elbow-yaw frame."""
    bend = _dot_to_angle(fx)
    perp = math.hypot(fy, fz)
    if perp < 1e-12 or (prev_yaw is not None and bend < STRAIGHT_RAD):
        # Straight arm: the yaw is free; keep the last one and bend within its plane.
        yaw = prev_yaw if prev_yaw is not None else 0.0
        wy, wz = -_cos(yaw), -_sin(yaw)
        b = _atan2(fy * wy + fz * wz, fx)
        b = min(max(b, _BEND_MIN), _BEND_MAX_COLLISION if yaw <= _COLLISION_YAW else _BEND_MAX)
        dx, dy, dz = _forearm_dir(yaw, b)
        return yaw, b, dx * fx + dy * fy + dz * fz
    yaw = _atan2(-fz, -fy)
    bend_max = _BEND_MAX_COLLISION if yaw <= _COLLISION_YAW else _BEND_MAX
    if _EYAW_LO <= yaw <= _EYAW_HI and _BEND_MIN <= bend <= bend_max:
        return yaw, bend, 1.0
    # Out of reach (most refinement steps): _forearm_dir inlined, the region edges' sines and
    # cosines taken once at import (_EDGES), the same arithmetic.
    options = []
    for lo, hi, bmax, edges in _EDGES:
        if lo <= yaw <= hi:
            # Inside this region's yaw range: the nearest point keeps the yaw (a meridian).
            b = min(max(bend, _BEND_MIN), bmax)
            sb = _sin(b)
            options.append((yaw, b, _cos(b) * fx + -sb * _cos(yaw) * fy + -sb * _sin(yaw) * fz))
        else:
            for y0, wy, wz, cy, sy in edges:
                # The nearest point of the half-plane at yaw y0, clamped to its bend range.
                b = _atan2(fy * wy + fz * wz, fx)
                b = min(max(b, _BEND_MIN), bmax)
                sb = _sin(b)
                options.append((y0, b, _cos(b) * fx + -sb * cy * fy + -sb * sy * fz))
    best = None
    for y, b, d in options:
        if best is None or d > best[2] + 1e-12:
            best = (y, b, d)
        elif prev_yaw is not None and d > best[2] - _TIE_DOT and \
                abs(y - prev_yaw) < abs(best[0] - prev_yaw):
            best = (y, b, d)
    return best


def _evaluate(p, r, u, f, prev, prev_yaw, uerr=None):
    """(total error, p, r, elbow yaw, bend, upper frame, upper error, forearm error) for
    shoulder (p, r)."""
    if uerr is None:
        ex, ey, ez = _elbow_dir(p, r)
        uerr = _dot_to_angle(ex * u[0] + ey * u[1] + ez * u[2])
    fr = _upper_frame(p, r)
    if f is None:
        yaw, bend, ferr = (prev[2], -prev[3], 0.0) if prev is not None else (0.0, _BEND_MIN, 0.0)
    else:
        fx = fr[0][0] * f[0] + fr[0][1] * f[1] + fr[0][2] * f[2]
        fy = fr[1][0] * f[0] + fr[1][1] * f[1] + fr[1][2] * f[2]
        fz = fr[2][0] * f[0] + fr[2][1] * f[1] + fr[2][2] * f[2]
        yaw, bend, fdot = _solve_forearm(fx, fy, fz, prev_yaw)
        ferr = 0.0 if fdot >= 1.0 else _dot_to_angle(fdot)
    return (uerr + ferr, p, r, yaw, bend, fr, uerr, ferr)


def solve_left(u, f, n, prev):
    """Five left-arm angles for unit upper-arm u, forearm f, palm normal n (body frame).

    The pose minimises the larger of the upper-arm and forearm direction errors, then their
    sum, then the distance to `prev` (peppertrace.core.arm_reach.choose).
    """
    ux, uy, uz = u
    prev_yaw = prev[2] if prev is not None else None
    options = []
    best_total = math.inf
    scored, near_pole = _shoulder_candidates(ux, uy, uz, prev)
    for uerr, p, r in scored:
        if uerr > best_total + TIE_RAD:
            break  # sorted by upper-arm error: no later candidate can come within the tie
        cand = _evaluate(p, r, u, f, prev, prev_yaw, uerr)
        best_total = min(best_total, cand[0])
        options.append(cand)
    if near_pole and f is not None and best_total > TIE_RAD:
        # Near the shoulder axis the pitch barely moves the elbow but turns the forearm's
        # plane: when the forearm is out of reach, search the pitch range (coarse, then fine).
        for p in _POLE_PITCHES:
            options.append(_evaluate(p, _best_roll(p, ux, uy, uz), u, f, prev, prev_yaw))
        top = min(options, key=lambda o: o[0])
        step = (_PITCH_HI - _PITCH_LO) / 24.0
        for _ in range(3):
            step *= 0.4
            for p in (top[1] - step, top[1] + step):
                if _PITCH_LO <= p <= _PITCH_HI:
                    cand = _evaluate(p, _best_roll(p, ux, uy, uz), u, f, prev, prev_yaw)
                    options.append(cand)
                    if cand[0] < top[0]:
                        top = cand
        best_total = min(best_total, top[0])
    best = _reach.choose(options, u, f, prev, prev_yaw,
                         lambda p, r: _evaluate(p, r, u, f, prev, prev_yaw))
    p, r, yaw, bend, fr = best[1:6]
    wyaw = _wrist_yaw(fr[0], fr[1], fr[2], yaw, bend, n, prev[4] if prev is not None else None)
    return p, r, yaw, -bend, wyaw


def _distance(cand, prev):
    return abs(cand[1] - prev[0]) + abs(cand[2] - prev[1]) + abs(cand[3] - prev[2]) + \
        abs(-cand[4] - prev[3])


def clamp_list(v):
    """clamp_to_limits on a list of 10 floats (numpy costs more than the solve for one frame)."""
    out = [lo if x < lo else (hi if x > hi else x) for x, lo, hi in zip(v, _LOWER, _UPPER)]
    if out[2] <= _COLLISION_YAW and out[3] < -_BEND_MAX_COLLISION:
        out[3] = -_BEND_MAX_COLLISION
    if out[7] >= -_COLLISION_YAW and out[8] > _BEND_MAX_COLLISION:
        out[8] = _BEND_MAX_COLLISION
    return out


# arm_reach refines these candidates with the primitives above (it imports this module).
from . import arm_reach as _reach  # noqa: E402
