"""How good one demonstration is as a gesture: figures from its recorded arm commands.

- duration_s: first to last command;
- tracked_share: share of the duration in which a person was tracked. From the frame counts
  when the recording has them (`peppertrace offline`'s summary.json), else from the commands
  themselves: the skeletal model commands every tracked frame and nothing while nobody is
  tracked, so a gap over GAP_FACTOR command periods is untracked time. Overall and per arm;
- clamped_commands: commands with a joint at (within LIMIT_TOL) or beyond one of its limits,
  which is where the retargeting and the safety stage clamp to;
- speed_limited_commands: commands that move some joint at (within SPEED_TOL) or above the
  safety stage's speed limit since the command before, i.e. the ones it held back;
- smoothness_ldlj: log dimensionless jerk of each joint's angular velocity (Balasubramanian,
  Melendez-Calderon, Roby-Brami, Burdet, "On the analysis of movement smoothness", J.
  NeuroEngineering Rehabil. 12:112, 2015): -ln(T^3 / v_peak^2 * integral of jerk^2); a
  minimum-jerk move scores -ln(204.8) = -5.32, jerkier motion lower. sparc likewise (spectral
  arc length, same paper; fc 10 Hz, amplitude threshold 0.05, zero padding 4);
- joints: per joint min, max, max_speed_rad_s (between consecutive commands) and
  time_at_limit_share.
"""
import bisect
import math

import numpy as np

from .pepper import LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS, joint_limits, max_velocity

GAP_FACTOR = 3.0
LIMIT_TOL = 1e-3      # rad: "at the limit"
SPEED_TOL = 0.99      # share of the speed limit that counts as speed-limited
ARMS = {"left": LEFT_ARM_JOINTS, "right": RIGHT_ARM_JOINTS}


def ldlj(t, q):
    """Log dimensionless jerk of one joint's samples (resampled evenly); None when still."""
    grid, v = _velocity(t, q)
    if grid is None:
        return None
    peak = float(np.max(np.abs(v)))
    if peak <= 1e-9:
        return None
    dt = grid[1] - grid[0]
    jerk = np.gradient(np.gradient(v, dt), dt)
    duration = grid[-1] - grid[0]
    dlj = duration ** 3 / peak ** 2 * float(np.sum(jerk ** 2) * dt)
    return -math.log(dlj) if dlj > 0 else None


def sparc(t, q, fc=10.0, amp_th=0.05, padlevel=4):
    """Spectral arc length of one joint's speed profile; None when still or too short."""
    grid, v = _velocity(t, q)
    if grid is None or np.max(np.abs(v)) <= 1e-9:
        return None
    fs = 1.0 / (grid[1] - grid[0])
    speed = np.abs(v)
    nfft = int(2 ** (math.ceil(math.log2(len(speed))) + padlevel))
    f = np.arange(nfft) * fs / nfft
    mag = np.abs(np.fft.fft(speed, nfft))
    mag = mag / np.max(mag)
    sel = f <= fc
    f, mag = f[sel], mag[sel]
    above = np.nonzero(mag >= amp_th)[0]
    f, mag = f[above[0]:above[-1] + 1], mag[above[0]:above[-1] + 1]
    if len(f) < 2:
        return None
    return -float(np.sum(np.sqrt((np.diff(f) / (f[-1] - f[0])) ** 2 + np.diff(mag) ** 2)))


def _velocity(t, q):
    """Angular velocity on an even grid at the commands' median period."""
    t = np.asarray(t, float)
    q = np.asarray(q, float)
    if len(t) < 4 or t[-1] <= t[0]:
        return None, None
    period = float(np.median(np.diff(t)))
    n = int(round((t[-1] - t[0]) / period)) + 1
    grid = t[0] + np.arange(n) * period
    return grid, np.gradient(np.interp(grid, t, q), period)


def tracked_share_from_gaps(times, duration):
    """1 - (time in gaps over GAP_FACTOR periods) / duration, for one stream of commands."""
    t = np.asarray(times, float)
    if len(t) < 2 or duration <= 0:
        return 1.0 if len(t) else 0.0
    gaps = np.diff(t)
    period = float(np.median(gaps))
    lost = float(np.sum(gaps[gaps > GAP_FACTOR * period] - period))
    return max(0.0, 1.0 - lost / duration)


def at_limit(name, q):
    """Mask of one joint's samples at (or beyond) one of its limits."""
    lo, hi = joint_limits(name)
    q = np.asarray(q, float)
    return (q <= lo + LIMIT_TOL) | (q >= hi - LIMIT_TOL)


def speed_limited(name, t, q, speed_fraction):
    """Mask of one joint's samples reached at the speed limit from the sample before."""
    t, q = np.asarray(t, float), np.asarray(q, float)
    mask = np.zeros(len(t), bool)
    if len(t) > 1:
        speed = np.abs(np.diff(q)) / np.maximum(np.diff(t), 1e-9)
        mask[1:] = speed >= SPEED_TOL * max_velocity(name) * speed_fraction
    return mask


def command_times(tracks):
    """The commands' times: one per command even when its parts came in separate messages.

    A recorder stamps each part's message on receipt, a little apart and not always in the
    same order. When every joint has as many samples, the k-th sample of each is the k-th
    command. Otherwise (a part not tracked all the time, or a start or stop cutting between
    a command's messages) the joint sampled most often is the clock: each of its samples is
    a command. Each other part's sample joins the nearest command within one command period
    that has none of that part yet (a part is in a command once), else it is a command of
    its own. So receipt jitter never splits a command (a loaded machine received one part
    over half a period late) nor merges two (the skeletal model's frame queue sends two
    commands a few ms apart when it catches up).
    """
    series = [np.asarray(t, dtype=float) for t, _ in tracks.values()]
    if len({len(t) for t in series}) == 1:
        return np.min(np.vstack(series), axis=0)
    series.sort(key=len, reverse=True)
    clock = np.sort(series[0])
    if len(clock) < 2:
        return np.unique(np.concatenate(series))
    period = float(np.median(np.diff(clock)))
    times = list(clock)
    joints = {}      # each distinct series (a part's joints share theirs) once
    for t in series[1:]:
        joints.setdefault(t.tobytes(), np.sort(t))
    for part in joints.values():
        taken = set()
        for t in part:
            i = bisect.bisect_left(times, t)
            free = [j for j in range(max(0, i - 2), min(len(times), i + 2))
                    if j not in taken and abs(times[j] - t) <= period]
            if free:
                taken.add(min(free, key=lambda j: abs(times[j] - t)))
                continue
            times.insert(i, float(t))
            taken = {j + (j >= i) for j in taken} | {i}
    return np.asarray(times)


def _commands_where(names, tracks, mask_of, times):
    """Times (from `times`) of the commands in which `mask_of(name, t, q)` holds somewhere."""
    same = len({len(tracks[n][0]) for n in names}) == 1 and len(times) == len(tracks[names[0]][0])
    hit = set()
    for n in names:
        t, q = tracks[n]
        mask = mask_of(n, t, q)
        if same:
            hit.update(np.nonzero(mask)[0].tolist())
        else:
            hit.update((np.searchsorted(times, t[mask] + 1e-9, side="right") - 1).tolist())
    return [float(times[i]) for i in sorted(hit) if i >= 0]


def commands_at_limit(names, tracks, times=None):
    """Times of commands with some joint at or beyond a limit."""
    times = command_times(tracks) if times is None else times
    return _commands_where(names, tracks, lambda n, t, q: at_limit(n, q), times)


def commands_speed_limited(names, tracks, speed_fraction, times=None):
    """Times of commands whose move from the previous command is at the speed limit."""
    times = command_times(tracks) if times is None else times
    return _commands_where(names, tracks,
                           lambda n, t, q: speed_limited(n, t, q, speed_fraction), times)


def quality(motion, speed_fraction, frames=None):
    """The report's figures for a core.gesture.Motion.

    `speed_fraction`: the safety stage's limit the recording was made under; `frames`:
    optional {"frames", "tracked_frames"} from the recording.
    """
    tracks, names = motion.tracks, motion.names
    duration = motion.duration
    times = command_times(tracks)
    clamped = commands_at_limit(names, tracks, times)
    limited = commands_speed_limited(names, tracks, speed_fraction, times)
    per_arm = {}
    for arm, joints in ARMS.items():
        present = [j for j in joints if j in tracks]
        if present:
            per_arm[arm] = tracked_share_from_gaps(tracks[present[0]][0], duration)
    if frames and frames.get("frames"):
        overall = frames["tracked_frames"] / frames["frames"]
        method = "frames tracked / frames (the recording's summary)"
    else:
        overall = tracked_share_from_gaps(times, duration)
        method = (f"commands: gaps over {GAP_FACTOR:g} command periods are untracked time")
    joints = {}
    for n in names:
        t, q = tracks[n]
        speeds = np.abs(np.diff(q)) / np.maximum(np.diff(t), 1e-9) if len(t) > 1 else [0.0]
        hold = np.diff(np.append(t, t[-1])) if len(t) > 1 else np.zeros(1)
        at = at_limit(n, q)
        joints[n] = {"min": float(np.min(q)), "max": float(np.max(q)),
                     "max_speed_rad_s": float(np.max(speeds)),
                     "time_at_limit_share": float(np.sum(hold[at]) / duration) if duration
                     else float(np.mean(at))}
    return {
        "duration_s": float(duration),
        "commands": int(len(times) if motion.commands is None else motion.commands),
        "tracked_share": float(overall),
        "tracked_share_per_arm": {a: float(v) for a, v in per_arm.items()},
        "tracked_share_method": method,
        "clamped_commands": len(clamped),
        "speed_limited_commands": len(limited),
        "speed_fraction": speed_fraction,
        "smoothness_ldlj": {n: ldlj(*tracks[n]) for n in names},
        "smoothness_sparc": {n: sparc(*tracks[n]) for n in names},
        "joints": joints,
        "clamped_times_s": clamped,
        "speed_limited_times_s": limited,
    }
