"""What the recording details panel runs, without Qt: `peppertrace report` / `export` command
lines for a selected recording, the checks on the panel's fields, the figures as text.

The panel runs the very commands a user types (in a QProcess, off the Qt thread), so the
GUI, the CLI and `make demo` show the same figures from the same code.
"""
import math
import sys
from pathlib import Path

from peppertrace.core.gesture_formats import EXTENSIONS, FORMATS

CLI = [sys.executable, "-m", "peppertrace.apps.cli"]


def local_source(entry):
    """(reference, data_dir) of a recording whose bags are on this machine; ValueError else.

    The recorder's list gives each bag's path; the data_dir is two folders up
    (<data_dir>/<demo>/demo_<N>_<what>.bag).
    """
    if entry.active:
        raise ValueError(f"{entry.ref} is still being recorded: press Record STOP first")
    paths = [Path(p) for p in entry.paths]
    if not paths or not all(p.is_file() for p in paths):
        raise ValueError(f"the bags of {entry.ref} are not on this computer (the recorder "
                         "runs elsewhere): run `peppertrace report` / `export` there")
    return entry.ref, str(paths[0].parent.parent)


def report_argv(entry, out_dir):
    ref, data_dir = local_source(entry)
    return CLI + ["report", ref, "--data-dir", data_dir, "--out", str(out_dir)]


def _seconds(text, what):
    text = (text or "").strip()
    if not text:
        return None
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or value < 0:
        raise ValueError(f"{what} {text!r}: expected seconds from the first command (>= 0), "
                         "or empty for the whole recording")
    return value


def export_argv(entry, fmt, out, start="", end="", speed="1"):
    """The `peppertrace export` command line, or ValueError naming the field to fix."""
    if fmt not in FORMATS:
        raise ValueError(f"format {fmt!r}: choose one of {', '.join(FORMATS)}")
    s = _seconds(start, "trim start")
    e = _seconds(end, "trim end")
    if s is not None and e is not None and s >= e:
        raise ValueError(f"trim start {s:g} s is not before trim end {e:g} s: the exported "
                         "part would be empty")
    try:
        x = float((speed or "1").strip())
    except ValueError:
        x = math.nan
    if not math.isfinite(x) or x <= 0:
        raise ValueError(f"speed {speed!r}: expected a number above 0 (2 = twice as fast)")
    if not str(out).strip():
        raise ValueError("choose a file to export to")
    ref, data_dir = local_source(entry)
    argv = CLI + ["export", ref, "--data-dir", data_dir, "--format", fmt, "--out", str(out),
                  "--speed", repr(x)]
    if s is not None:
        argv += ["--start", repr(s)]
    if e is not None:
        argv += ["--end", repr(e)]
    return argv


def default_file(entry, fmt, folder):
    return str(Path(folder) / f"{entry.demo}_demo{entry.index}{EXTENSIONS[fmt]}")


def summary(figures):
    """The quality figures as a few lines for the panel."""
    arms = ", ".join(f"{a} {v:.0%}" for a, v in figures.get("tracked_share_per_arm", {}).items())
    ldlj = [v for v in figures.get("smoothness_ldlj", {}).values() if v is not None]
    at_limit = max((j["time_at_limit_share"] for j in figures.get("joints", {}).values()),
                   default=0.0)
    fastest = max(figures.get("joints", {}).items(), key=lambda kv: kv[1]["max_speed_rad_s"],
                  default=(None, None))
    lines = [f"{figures['duration_s']:.1f} s, {figures['commands']} commands, tracked "
             f"{figures['tracked_share']:.0%}" + (f" ({arms})" if arms else ""),
             f"clamped {figures['clamped_commands']}, speed-limited "
             f"{figures['speed_limited_commands']} commands"]
    if ldlj:
        lines.append(f"smoothness LDLJ {min(ldlj):.1f} .. {max(ldlj):.1f} (higher is smoother)")
    if fastest[0]:
        lines.append(f"fastest {fastest[0]} {fastest[1]['max_speed_rad_s']:.2f} rad/s; at a "
                     f"limit up to {at_limit:.0%} of the time")
    return lines


def last_line(text):
    """The one line a failed command printed (its last non-empty line)."""
    lines = [line.strip() for line in str(text).splitlines() if line.strip()]
    return lines[-1] if lines else "no output"
