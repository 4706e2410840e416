"""The best compromise when an arm pose is out of Pepper's reach (min-max link error).

peppertrace.core.arm_ik finds the analytic candidates: shoulder poses that point the upper arm
as close as it can to the human's, each with the forearm as close as the elbow then reaches.
When the whole pose is reachable one of them is exact. When it is not, "upper arm first" can
leave the forearm far off although a small turn of the shoulder would bring it much closer:
what a person sees is the worse of the two links. So the pose chosen here minimises the larger
of the upper-arm and forearm direction errors; ties (within TIE_MAX) go to the smaller sum of
the two, then (within arm_ik.TIE_RAD of that sum) to the pose nearest the previous one.

The search is over the shoulder (pitch, roll) only: for a given shoulder the forearm's best
reachable direction is arm_ik's exact projection onto the elbow's feasible set, the union of
its two boxes (elbow yaw above -60 deg with the full bend, or at or below -60 deg with the
bend cut at 78 deg by the collision limit). From the best candidates a few bounded
prox-linear steps (the Gauss-Newton step for a max of two functions) move the shoulder: both
errors are linearised (the forearm's by the envelope theorem, its projection held fixed) and
the step minimises the larger linearised error plus a trust term, inside the joint limits.
"""
import math

from . import arm_ik as _ik

# Poses whose larger error differs by less than this are a tie, settled by the sum.
TIE_MAX = math.radians(0.25)
# Prox-linear iterations from each start, and the starts (best candidates) refined: on the
# real mocap of the benchmark, fewer iterations or one start leave regrets of degrees.
ITERATIONS = 14
STARTS = 2
# A step that lowers the larger error by less than this (rad, 0.0006 deg) ends the refinement.
TOLERANCE = 1e-5
_STEP_MIN = 1e-7

_cos, _sin = math.cos, math.sin
_AX, _AY, _AZ, _A = _ik._AX, _ik._AY, _ik._AZ, _ik._A
_C9, _S9 = _ik._C9, _ik._S9
_PLO, _PHI = _ik._PITCH_LO, _ik._PITCH_HI
_RLO, _RHI = _ik._ROLL_LO, _ik._ROLL_HI


def _rot_and_derivatives(p, r, vx, vy, vz):
    """R v, dR/dp v, dR/dr v for R = Ry(p) Rz(r) (the shoulder) and a vector v."""
    cp, sp, cr, sr = _cos(p), _sin(p), _cos(r), _sin(r)
    zx, zy, zz = cr * vx - sr * vy, sr * vx + cr * vy, vz
    dx, dy = -sr * vx - cr * vy, cr * vx - sr * vy
    return ((cp * zx + sp * zz, zy, -sp * zx + cp * zz),
            (-sp * zx + cp * zz, 0.0, -cp * zx - sp * zz),
            (cp * dx, dy, -sp * dx))


def _angle_and_gradient(w, wp, wr, t):
    """Angle between unit w and unit t, and its derivatives given dw/dp, dw/dr."""
    d = w[0] * t[0] + w[1] * t[1] + w[2] * t[2]
    ang = _ik._dot_to_angle(d)
    s = _sin(ang)
    if s < 1e-9:
        return ang, 0.0, 0.0
    return (ang, -(wp[0] * t[0] + wp[1] * t[1] + wp[2] * t[2]) / s,
            -(wr[0] * t[0] + wr[1] * t[1] + wr[2] * t[2]) / s)


def _state_reference(p, r, u, f, prev_yaw):
    """`_state` written with the primitives (test/unit/test_fast_parts.py checks they agree)."""
    e, ep, er = _rot_and_derivatives(p, r, _AX / _A, _AY / _A, _AZ / _A)
    a, ap, ar = _angle_and_gradient(e, ep, er, u)
    fr = _ik._upper_frame(p, r)
    x, y, z = fr
    fx = x[0] * f[0] + x[1] * f[1] + x[2] * f[2]
    fy = y[0] * f[0] + y[1] * f[1] + y[2] * f[2]
    fz = z[0] * f[0] + z[1] * f[1] + z[2] * f[2]
    yaw, bend, _ = _ik._solve_forearm(fx, fy, fz, prev_yaw)
    s0, s1, s2 = _ik._forearm_dir(yaw, bend)
    # The chosen forearm direction in the shoulder's frame: Ry(FOREARM_PITCH) s.
    w, wp, wr = _rot_and_derivatives(p, r, _C9 * s0 + _S9 * s2, s1, -_S9 * s0 + _C9 * s2)
    b, bp, br = _angle_and_gradient(w, wp, wr, f)
    return a, ap, ar, b, bp, br


_EX, _EY, _EZ = _AX / _A, _AY / _A, _AZ / _A
_acos, _solve_forearm = _ik._dot_to_angle, _ik._solve_forearm


def _state(p, r, u, f, prev_yaw):
    """(upper error, its gradient, forearm error, its gradient, yaw, bend) at shoulder (p, r).

    The refinement's inner loop (most of an out-of-reach frame's cost): `_state_reference`
    with the primitives inlined and each sine and cosine taken once, the same arithmetic."""
    cp, sp, cr, sr = _cos(p), _sin(p), _cos(r), _sin(r)
    u0, u1, u2 = u
    f0, f1, f2 = f
    # The elbow direction e = R (_EX, _EY, _EZ) and its derivatives; the angle to u.
    zx, zy = cr * _EX - sr * _EY, sr * _EX + cr * _EY
    dx, dy = -sr * _EX - cr * _EY, cr * _EX - sr * _EY
    d = (cp * zx + sp * _EZ) * u0 + zy * u1 + (-sp * zx + cp * _EZ) * u2
    a = _acos(d)
    sa = _sin(a)
    if sa < 1e-9:
        ap = ar = 0.0
    else:
        ap = -((-sp * zx + cp * _EZ) * u0 + 0.0 * u1 + (-cp * zx - sp * _EZ) * u2) / sa
        ar = -((cp * dx) * u0 + dy * u1 + (-sp * dx) * u2) / sa
    # The elbow-yaw frame (arm_ik._upper_frame) and f in it.
    c00, c01, c02 = cp * cr, sr, -sp * cr
    c10, c11, c12 = -cp * sr, cr, sp * sr
    x0, x1, x2 = _C9 * c00 - _S9 * sp, _C9 * c01, _C9 * c02 - _S9 * cp
    z0, z1, z2 = _S9 * c00 + _C9 * sp, _S9 * c01, _S9 * c02 + _C9 * cp
    fx = x0 * f0 + x1 * f1 + x2 * f2
    fy = c10 * f0 + c11 * f1 + c12 * f2
    fz = z0 * f0 + z1 * f1 + z2 * f2
    yaw, bend, _ = _solve_forearm(fx, fy, fz, prev_yaw)
    sb = _sin(bend)
    s0, s1, s2 = _cos(bend), -sb * _cos(yaw), -sb * _sin(yaw)
    vx, vy, vz = _C9 * s0 + _S9 * s2, s1, -_S9 * s0 + _C9 * s2
    zx, zy = cr * vx - sr * vy, sr * vx + cr * vy
    dx, dy = -sr * vx - cr * vy, cr * vx - sr * vy
    d = (cp * zx + sp * vz) * f0 + zy * f1 + (-sp * zx + cp * vz) * f2
    b = _acos(d)
    sb = _sin(b)
    if sb < 1e-9:
        return a, ap, ar, b, 0.0, 0.0
    return (a, ap, ar, b, -((-sp * zx + cp * vz) * f0 + 0.0 * f1 + (-cp * zx - sp * vz) * f2) / sb,
            -((cp * dx) * f0 + dy * f1 + (-sp * dx) * f2) / sb)


def _clamp(v, lo, hi):
    return lo if v < lo else (hi if v > hi else v)


def _step(a, ap, ar, b, bp, br, mu, p, r):
    """Prox-linear step (dp, dr): min over d of max(a + ga.d, b + gb.d) + |d|^2 / (2 mu),
    with the coordinates that sit at a limit and would leave it held."""
    free_p = free_r = True
    for _ in range(3):
        gap, gar = (ap if free_p else 0.0), (ar if free_r else 0.0)
        gbp, gbr = (bp if free_p else 0.0), (br if free_r else 0.0)
        dp_, dr_ = gap - gbp, gar - gbr
        nd = dp_ * dp_ + dr_ * dr_
        if nd < 1e-18:
            theta = 1.0 if a > b else 0.0
        else:
            theta = (a - b - mu * (gbp * dp_ + gbr * dr_)) / (mu * nd)
            theta = 0.0 if theta < 0.0 else (1.0 if theta > 1.0 else theta)
        sp = -mu * (gbp + theta * dp_)
        sr = -mu * (gbr + theta * dr_)
        again = False
        if free_p and ((p <= _PLO and sp < 0.0) or (p >= _PHI and sp > 0.0)):
            free_p, again = False, True
        if free_r and ((r <= _RLO and sr < 0.0) or (r >= _RHI and sr > 0.0)):
            free_r, again = False, True
        if not again:
            return sp, sr
    return 0.0, 0.0


def refine(p, r, u, f, prev_yaw, iterations=None):
    """Shoulder (pitch, roll) that lowers the larger link error from the start (p, r)."""
    a, ap, ar, b, bp, br = _state(p, r, u, f, prev_yaw)
    cur = a if a > b else b
    mu = 0.5
    for _ in range(ITERATIONS if iterations is None else iterations):
        sp, sr = _step(a, ap, ar, b, bp, br, mu, p, r)
        if abs(sp) + abs(sr) < _STEP_MIN:
            break
        np_, nr = _clamp(p + sp, _PLO, _PHI), _clamp(r + sr, _RLO, _RHI)
        st = _state(np_, nr, u, f, prev_yaw)
        new = st[0] if st[0] > st[3] else st[3]
        if new < cur - 1e-12:
            done = new > cur - TOLERANCE
            p, r, cur = np_, nr, new
            if done:
                break
            a, ap, ar, b, bp, br = st
            mu *= 2.0
        else:
            mu *= 0.25
    return p, r


def _key(o):
    return (o[6] if o[6] > o[7] else o[7]), o[6] + o[7]


def choose(options, u, f, prev, prev_yaw, evaluate):
    """The best of arm_ik's candidate tuples (total, p, r, yaw, bend, frame, uerr, ferr), after
    refining the shoulder when no candidate is exact; `evaluate(p, r)` makes a candidate."""
    best = min(options, key=_key)
    mx = _key(best)[0]
    # Nothing to trade when the upper arm is the worse link and at its own optimum (the
    # candidates are sorted by upper-arm error, so options[0] holds that optimum).
    if f is not None and mx > 1e-9 and mx > options[0][6] + 1e-12:
        starts = sorted(options, key=_key)[:STARTS]
        for o in starts:
            p, r = refine(o[1], o[2], u, f, prev_yaw)
            options.append(evaluate(p, r))
        best = min(options, key=_key)
        mx = _key(best)[0]
    near = [o for o in options if _key(o)[0] <= mx + TIE_MAX]
    if len(near) == 1:
        return near[0]
    low = min(o[6] + o[7] for o in near)
    near = [o for o in near if o[6] + o[7] <= low + _ik.TIE_RAD]
    if prev is None:
        return min(near, key=_key)
    return min(near, key=lambda o: _ik._distance(o, prev))
