"""A gesture (core.gesture) as the files Pepper developers play: text only, no I/O here.

- `choregraphe`: a Python 3 script in Choregraphe's "Export to Python" bezier layout; the
  lists are built at module level (an app can import them) and running it plays the gesture
  with one ALMotion.angleInterpolationBezier call over qi (its only dependency);
- `qianim`: NAOqi 2.9 / QiSDK animation XML as libalmath's almath/scenegraph/qianim.h reads
  it (typeVersion 2.0, integer frames, tangents in frames and in the curve's unit);
- `json`: {"names", "times", "angles"} for ALMotion.angleInterpolation (isAbsolute True);
- `csv`: one row per key, its handles included.
"""
import csv
import io
import json
import math
import xml.etree.ElementTree as ET

import numpy as np

from . import bezier
from .pepper import DIMENSIONLESS_JOINTS, max_velocity

FORMATS = ("choregraphe", "qianim", "json", "csv")
EXTENSIONS = {"choregraphe": ".py", "qianim": ".qianim", "json": ".json", "csv": ".csv"}
QIANIM_FPS = (25, 50, 100, 200, 500, 1000)
BEZIER = 3   # ALMotion's interpolation type of a Bezier handle


def render(gesture, fmt, title="gesture"):
    if fmt not in FORMATS:
        raise ValueError(f"format {fmt!r}: use one of {', '.join(FORMATS)}")
    return {"choregraphe": choregraphe, "qianim": qianim, "json": json_text,
            "csv": csv_text}[fmt](gesture, title)


def _num(x):
    x = round(float(x), 6)
    return "0.0" if x == 0 else repr(x)


def bezier_keys(gesture, i):
    """Joint i's keys as angleInterpolationBezier takes them: [angle, left, right] each."""
    left, right = gesture.handles(i)
    return [[float(a), [BEZIER, float(l[0]), float(l[1])], [BEZIER, float(r[0]), float(r[1])]]
            for a, l, r in zip(gesture.angles[i], left, right)]


_SCRIPT_HEAD = '''#!/usr/bin/env python3
"""{title}: a gesture exported by PepperTrace{source}.

Choregraphe's "Export to Python" (bezier) layout: `names`, `times` and `keys` are built at
module level, so an app can import them; run it to play the gesture on a Pepper:

    python3 {file} --ip 192.168.1.10 --port 9559

{count} keys over {duration:.2f} s (the first {lead:.2f} s move the arms from wherever they are
to the first pose); every key inside Pepper's limits, no joint over {fraction:g} x its maximum
speed. Needs only NAOqi's Python bindings (pip install qi).
"""
import argparse
import sys

names = list()
times = list()
keys = list()
'''

_SCRIPT_TAIL = '''

def main(argv=None):
    parser = argparse.ArgumentParser(description="Play this gesture on a Pepper over NAOqi.")
    parser.add_argument("--ip", default="127.0.0.1", help="the robot's address")
    parser.add_argument("--port", type=int, default=9559, help="NAOqi's port (9559)")
    parser.add_argument("--wake-up", action="store_true",
                        help="call ALMotion.wakeUp() first (stiff motors, standing posture)")
    args = parser.parse_args(argv)
    try:
        import qi
    except ImportError:
        print("this gesture needs NAOqi's Python bindings: pip install qi", file=sys.stderr)
        return 1
    url = "tcp://{}:{}".format(args.ip, args.port)
    session = qi.Session()
    try:
        session.connect(url)
        motion = session.service("ALMotion")
    except RuntimeError as err:
        print("cannot reach ALMotion at {}: {} (is the robot on, and the address right?)"
              .format(url, err), file=sys.stderr)
        return 1
    if args.wake_up:
        motion.wakeUp()
    motion.angleInterpolationBezier(names, times, keys)
    return 0


if __name__ == "__main__":
    sys.exit(main())
'''


def choregraphe(gesture, title="gesture", source=None, file="gesture.py"):
    text = [_SCRIPT_HEAD.format(title=title, source=f" from {source}" if source else "",
                                file=file, count=gesture.key_count(),
                                duration=gesture.duration, lead=gesture.lead_in_s,
                                fraction=gesture.speed_fraction)]
    for i, name in enumerate(gesture.names):
        keys = ", ".join(f"[{_num(a)}, [{BEZIER}, {_num(l[1])}, {_num(l[2])}], "
                         f"[{BEZIER}, {_num(r[1])}, {_num(r[2])}]]"
                         for a, l, r in bezier_keys(gesture, i))
        text.append(f'\nnames.append("{name}")\n'
                    f"times.append([{', '.join(_num(t) for t in gesture.times[i])}])\n"
                    f"keys.append([{keys}])\n")
    text.append(_SCRIPT_TAIL)
    return "".join(text)


def json_text(gesture, title="gesture"):
    doc = {"names": list(gesture.names),
           "times": [[round(float(t), 6) for t in ts] for ts in gesture.times],
           "angles": [[round(float(a), 6) for a in qs] for qs in gesture.angles],
           "isAbsolute": True, "title": title, "duration_s": round(gesture.duration, 6),
           "lead_in_s": gesture.lead_in_s, "speed_fraction": gesture.speed_fraction}
    return json.dumps(doc, indent=1) + "\n"


CSV_COLUMNS = ("joint", "key", "time_s", "value", "unit", "left_dt_s", "left_dvalue",
               "right_dt_s", "right_dvalue")


def csv_text(gesture, title="gesture"):
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for i, name in enumerate(gesture.names):
        unit = _unit(name)
        for k, (a, l, r) in enumerate(bezier_keys(gesture, i)):
            w.writerow([name, k, _num(gesture.times[i][k]), _num(a), unit, _num(l[1]),
                        _num(l[2]), _num(r[1]), _num(r[2])])
    return out.getvalue()


def _unit(name):
    return "dimensionless" if name in DIMENSIONLESS_JOINTS else "radian"


# Moving keys onto whole frames may move the curve by this share of the tolerance at most.
QIANIM_SHIFT_SHARE = 0.1


def qianim_frames(gesture):
    """(fps, frames per joint): the lowest of QIANIM_FPS at which each joint's keys fall on
    distinct integer frames after 0, the curve on those frames stays under the speed limit
    and within QIANIM_SHIFT_SHARE of the tolerance of the gesture's own curve."""
    for fps in QIANIM_FPS:
        frames = [np.round(np.asarray(t) * fps).astype(int) for t in gesture.times]
        if all(_fits(gesture, i, f / fps) for i, f in enumerate(frames)):
            return fps, frames
    raise ValueError("the gesture's keys are too close for a .qianim (under 1 ms apart)")


def _fits(gesture, i, t):
    if len(t) > 1 and np.any(np.diff(t) <= 0):
        return False
    if t[0] <= 0:
        return False
    q, m = gesture.angles[i], gesture.slopes[i]
    vmax = max_velocity(gesture.names[i]) * gesture.speed_fraction
    if np.any(bezier.segment_peak_speeds(t, q, m) > vmax):
        return False
    probe = np.linspace(gesture.times[i][0], gesture.times[i][-1], 50 * len(t))
    shift = np.max(np.abs(bezier.evaluate(t, q, m, probe)
                          - bezier.evaluate(gesture.times[i], q, m, probe)))
    return shift <= QIANIM_SHIFT_SHARE * gesture.tolerance


def qianim(gesture, title="gesture"):
    fps, frames = qianim_frames(gesture)
    root = ET.Element("Animation", typeVersion="2.0")
    for i, name in enumerate(gesture.names):
        curve = ET.SubElement(root, "ActuatorCurve", actuator=name, fps=str(fps),
                              mute="false", unit=_unit(name))
        f = frames[i]
        # Tangents from the frames really written: the curve between two keys is the same
        # Bezier as the script's, on the .qianim's time grid.
        left, right = bezier.handles(f / fps, gesture.slopes[i])
        for k, value in enumerate(gesture.angles[i]):
            key = ET.SubElement(curve, "Key", frame=str(int(f[k])), value=_num(value))
            for side, (dt, dv) in (("left", left[k]), ("right", right[k])):
                ET.SubElement(key, "Tangent", side=side, abscissaParam=_num(dt * fps),
                              ordinateParam=_num(dv))
    ET.indent(root, space="  ")
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            f"<!-- {_xml_comment(title)}: exported by PepperTrace -->\n"
            + ET.tostring(root, encoding="unicode") + "\n")


def _xml_comment(text):
    return str(text).replace("--", "- -")


def read_qianim(text):
    """{actuator: {"fps", "unit", "frames", "values", "left", "right"}} of a .qianim, checked
    as libalmath checks it (version 2.0, increasing frames, tangents within their interval)."""
    root = ET.fromstring(text)
    if root.tag != "Animation" or root.get("typeVersion") != "2.0":
        raise ValueError("not a qianim 2.0 document (<Animation typeVersion=\"2.0\">)")
    curves = {}
    for curve in root.findall("ActuatorCurve"):
        fps = int(curve.get("fps"))
        if fps <= 0 or curve.get("unit") not in ("dimensionless", "radian", "degree", "meter"):
            raise ValueError(f"{curve.get('actuator')}: bad fps or unit")
        frames, values, left, right = [], [], [], []
        for key in curve.findall("Key"):
            frames.append(int(key.get("frame")))
            values.append(float(key.get("value")))
            tangents = {t.get("side"): (float(t.get("abscissaParam")),
                                        float(t.get("ordinateParam")))
                        for t in key.findall("Tangent")}
            left.append(tangents.get("left"))
            right.append(tangents.get("right"))
        for k in range(len(frames) - 1):
            gap = frames[k + 1] - frames[k]
            if gap <= 0:
                raise ValueError(f"{curve.get('actuator')}: frames do not increase")
            if not (0 <= right[k][0] <= gap and -gap <= left[k + 1][0] <= 0):
                raise ValueError(f"{curve.get('actuator')}: tangent outside its interval")
        curves[curve.get("actuator")] = {"fps": fps, "unit": curve.get("unit"),
                                         "frames": frames, "values": values, "left": left,
                                         "right": right}
    return curves


def evaluate_qianim_curve(curve, t):
    """A read-back .qianim curve at time(s) t (s), as a Bezier between its keys.

    Only for thirds-of-the-gap tangents (what PepperTrace writes): then time is linear in the
    Bezier parameter and the slope at a key is ordinate / abscissa.
    """
    fps = curve["fps"]
    kt = np.array(curve["frames"], float) / fps
    slopes = np.array([(r[1] / (r[0] / fps)) if r and r[0] else 0.0 for r in curve["right"]])
    if not math.isclose(abs(curve["left"][0][0]), kt[0] * fps / 3, rel_tol=1e-3, abs_tol=1e-3):
        raise ValueError("the first key's left tangent is not a third of its gap")
    return bezier.evaluate(kt, np.array(curve["values"]), slopes, t)
