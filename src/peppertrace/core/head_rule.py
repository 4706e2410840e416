"""The head part of the command rule: HeadPitch within the range its HeadYaw allows.

core.head_limits holds Aldebaran's table; this applies it to the rule's {joint: angle} poses:
clamping a point, splitting a straight move where it passes a row of the table, and finding
where a sent move breaks it (for `command_rule.violations`).
"""
import math

from . import head_limits

HEAD_YAW, HEAD_PITCH = "HeadYaw", "HeadPitch"


def clamp_head(q, previous, yaw_limit):
    """Clamp the pose `q` (in place) into the head table; the pitch gives way, and the yaw
    only when `q` does not name the pitch (then the held pitch decides how far it may turn)."""
    yaw = q.get(HEAD_YAW, previous.get(HEAD_YAW))
    if HEAD_PITCH in q:
        q[HEAD_PITCH] = head_limits.clamp_pitch(yaw, q[HEAD_PITCH])
        return
    pitch = previous.get(HEAD_PITCH)
    # A held pitch outside every range (a measured pose) is no turn's fault: no yaw helps.
    if pitch is None or not head_limits.inside(0.0, pitch):
        return
    if yaw is not None and not head_limits.inside(yaw, pitch):
        reach = head_limits.max_abs_yaw(pitch, yaw_limit)
        q[HEAD_YAW] = math.copysign(min(abs(yaw), reach), yaw)


def split_head(a, legs, names):
    """`legs` with a waypoint wherever a straight head move would leave the head table where
    it passes a row (the pitch there clamped into its range): each leg then stays inside one
    convex piece of the allowed set, or runs inside it where it passes a row."""
    out, cur = [], a
    for b in legs:
        while HEAD_YAW in cur and HEAD_PITCH in cur:
            w = None
            for s in head_limits.crossings(cur[HEAD_YAW], b[HEAD_YAW]):
                w = {n: cur[n] + s * (b[n] - cur[n]) if n in cur else b[n] for n in names}
                if not head_limits.inside(w[HEAD_YAW], w[HEAD_PITCH]):
                    break
                w = None
            if w is None:
                break
            w[HEAD_PITCH] = head_limits.clamp_pitch(w[HEAD_YAW], w[HEAD_PITCH])
            out.append(w)
            cur = w
        out.append(b)
        cur = b
    return out


def head_problem(last, full, q, tol=1e-9):
    """(kind, detail) of the way the move last -> full breaks the head table, or None."""
    if HEAD_PITCH not in full or not (HEAD_YAW in q or HEAD_PITCH in q):
        return None
    yaw, pitch = full.get(HEAD_YAW), full[HEAD_PITCH]
    if HEAD_PITCH not in q and not head_limits.inside(0.0, pitch, tol):
        return None     # a held pitch outside every range: the turn did not put it there
    if not head_limits.inside(yaw, pitch, tol):
        lo, hi = head_limits.pitch_range(yaw)
        return ("head", f"{pitch:.4f} outside [{lo:.4f}, {hi:.4f}], the range at HeadYaw "
                f"{yaw if yaw is None else round(yaw, 4)}")
    if all(n in last for n in (HEAD_YAW, HEAD_PITCH)) and yaw is not None:
        # A move from a pose outside its range (a measured one) is outside until it enters:
        # only leaving the range again is the move's fault.
        entered = head_limits.inside(last[HEAD_YAW], last[HEAD_PITCH], 1e-7)
        for s in head_limits.crossings(last[HEAD_YAW], yaw):
            y = last[HEAD_YAW] + s * (yaw - last[HEAD_YAW])
            p = last[HEAD_PITCH] + s * (pitch - last[HEAD_PITCH])
            if head_limits.inside(y, p, 1e-7):
                entered = True
            elif entered:
                return ("head path", "the straight move from the previous point leaves the "
                        f"pitch range at HeadYaw {y:.4f}")
    return None
