"""`peppertrace export` and `peppertrace report`: a demonstration as a gesture for Pepper
apps, and its quality figures.

    peppertrace export SOURCE --format choregraphe|qianim|json|csv --out FILE
                       [--start S] [--end S] [--speed X] [--keyframes auto|N]
                       [--tolerance DEG] [--speed-fraction F] [--data-dir DIR] [--play IP:PORT]
    peppertrace report SOURCE --out DIR [--data-dir DIR]

SOURCE: a bag with arm commands (a recording's arm-command bag, `peppertrace offline`'s
trajectory.bag), an offline output folder, or a recording in the library (`wave` = its
newest recording, `wave/demo_3`). Exit status 0, or 2 with one line naming the problem.
"""
import math
import sys
from pathlib import Path

from peppertrace.paths import config_dir


def _keyframes(text):
    import argparse
    if text == "auto":
        return None
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 2:
        raise argparse.ArgumentTypeError(f"{text!r}: expected auto or a number of keys per "
                                         "joint of at least 2")
    return n


def add_parsers(subparsers):
    from peppertrace.core.gesture import DEFAULT_TOLERANCE_DEG
    from peppertrace.core.gesture_formats import FORMATS

    p = subparsers.add_parser(
        "export", help="a recording as a gesture for Pepper apps (Choregraphe script, "
                       ".qianim, JSON, CSV)",
        description="Write a recorded demonstration as a gesture NAOqi plays: keys on "
                    "NAOqi's Bezier curve within --tolerance of the recording, inside "
                    "Pepper's limits and never faster than its maximum joint speeds.")
    p.add_argument("source", help="bag, offline output folder, or recording (wave, "
                                  "wave/demo_3)")
    p.add_argument("--format", required=True, choices=FORMATS)
    p.add_argument("--out", required=True, help="file to write")
    p.add_argument("--start", type=float, help="seconds from the first command (default 0)")
    p.add_argument("--end", type=float, help="seconds from the first command (default: the "
                                            "last command)")
    p.add_argument("--speed", type=float, default=1.0,
                   help="time scale: 2 = twice as fast (re-timed where too fast)")
    p.add_argument("--keyframes", type=_keyframes, default=None, metavar="auto|N",
                   help="auto: fewest keys within --tolerance (default); N: keys per joint")
    p.add_argument("--tolerance", type=float, default=DEFAULT_TOLERANCE_DEG, metavar="DEG",
                   help="largest distance of the curve from the recording (default "
                        "%(default)s deg)")
    p.add_argument("--speed-fraction", type=float, default=1.0, metavar="F",
                   help="fraction of Pepper's maximum joint speeds the gesture may use "
                        "(default %(default)s)")
    p.add_argument("--data-dir", help="the recordings' folder (default: the recorder's "
                                      "data_dir)")
    p.add_argument("--play", metavar="IP:PORT", help="then play it on this NAOqi")
    p.set_defaults(func=run_export)
    r = subparsers.add_parser(
        "report", help="quality figures of one demonstration (quality.json, quality.png)",
        description="Measure one demonstration: duration, tracked share, clamped and "
                    "speed-limited commands, smoothness (LDLJ, SPARC) and each joint's range, "
                    "speed and time at its limits.")
    r.add_argument("source", help="bag, offline output folder, or recording (wave, "
                                  "wave/demo_3)")
    r.add_argument("--out", required=True, help="folder for quality.json and quality.png")
    r.add_argument("--data-dir", help="the recordings' folder (default: the recorder's "
                                      "data_dir)")
    r.set_defaults(func=run_report)


def default_data_dir():
    from peppertrace.core import recorder_config
    return recorder_config.load(config_dir() / "demonstration_recorder.yaml")[
        "data_logger"]["data_dir"]


def _fail(command, message):
    print(f"peppertrace {command}: error: {message}", file=sys.stderr)
    return 2


def run_export(args):
    from peppertrace.core.gesture import GestureError

    try:
        return _export(args)
    except (GestureError, ValueError, OSError) as exc:
        return _fail("export", exc)


def _export(args):
    from peppertrace.core import gesture as gst
    from peppertrace.core import gesture_formats as fmt
    from peppertrace.ros.gesture_source import load_motion

    if not (math.isfinite(args.speed) and args.speed > 0):
        raise gst.GestureError(f"--speed {args.speed:g}: expected a number above 0 (2 = twice "
                               "as fast, 0.5 = half as fast)")
    if args.start is not None and args.end is not None and args.start >= args.end:
        raise gst.GestureError(f"--start {args.start:g} is not before --end {args.end:g}: the "
                               "part to export would be empty")
    if not math.isfinite(args.tolerance) or args.tolerance <= 0:
        raise gst.GestureError(f"--tolerance {args.tolerance:g}: expected degrees above 0")
    out = Path(args.out)
    if not out.parent.is_dir():
        raise gst.GestureError(f"--out {out}: the folder {out.parent} does not exist")
    url = None
    if args.play:
        from peppertrace.io.naoqi_play import url_of
        url = url_of(args.play)
    motion, name, _, _ = load_motion(args.source, args.data_dir or default_data_dir())
    part = gst.trim_and_scale(motion, args.start, args.end, args.speed)
    g = gst.build_gesture(part, math.radians(args.tolerance), args.keyframes,
                          args.speed_fraction)
    problems = gst.check(g)
    if problems:   # never write a gesture the robot should not play
        raise gst.GestureError("the gesture failed its safety check: " + "; ".join(problems))
    if args.format == "choregraphe":
        text = fmt.choregraphe(g, out.stem, source=name, file=out.name)
    else:
        text = fmt.render(g, args.format, title=f"{out.stem} from {name}")
    for w in g.warnings:
        print(f"peppertrace export: warning: {w}", file=sys.stderr)
    if motion.ignored:
        print(f"peppertrace export: warning: left out joints Pepper does not have: "
              f"{', '.join(motion.ignored)}", file=sys.stderr)
    out.write_text(text)
    print(f"peppertrace export: wrote {out}: {g.key_count()} keys for {len(g.names)} joints "
          f"over {g.duration:.2f} s (lead-in {g.lead_in_s:.2f} s, within "
          f"{math.degrees(max(g.errors.values())):.2f} deg of {name})", file=sys.stderr)
    if url:
        from peppertrace.io.naoqi_play import PlayError, play_bezier
        names = list(g.names)
        times = [[float(t) for t in ts] for ts in g.times]
        keys = [fmt.bezier_keys(g, i) for i in range(len(names))]
        try:
            play_bezier(url, names, times, keys)
        except PlayError as exc:
            return _fail("export", exc)
        print(f"peppertrace export: played it on {url}", file=sys.stderr)
    return 0


def run_report(args):
    from peppertrace.core.gesture import GestureError
    from peppertrace.ros import quality_report

    try:
        figures = quality_report.write_for_source(args.source, args.out,
                                                  args.data_dir or default_data_dir())
    except (GestureError, OSError) as exc:
        return _fail("report", exc)
    print(f"peppertrace report: wrote {Path(args.out) / 'quality.json'} and quality.png "
          f"({figures['duration_s']:.1f} s, tracked {figures['tracked_share']:.0%}, "
          f"{figures['clamped_commands']} clamped, {figures['speed_limited_commands']} "
          "speed-limited commands)", file=sys.stderr)
    return 0
