"""`peppertrace camera intrinsics` and `peppertrace camera record OUT.bag`.

``intrinsics`` reads the connected RealSense's colour intrinsics and writes them into the
skeletal model's configuration (camera_intrinsics, image_width, image_height; the rest of
the file and its comments stay as they are): the specification's set_camera_intrinsics step.
``record`` records colour and depth for the video driver and ``peppertrace offline``.
Without a camera both say so and exit with status 1.
"""
import re
import sys
import time
from pathlib import Path

from peppertrace.core.config import parse_yaml
from peppertrace.io.realsense import NoCameraError
from peppertrace.paths import config_dir

DEFAULT_CONFIG = config_dir() / "skeletal_model.yaml"


def add_parser(subparsers):
    p = subparsers.add_parser("camera", help="RealSense camera: intrinsics, recording",
                              description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="camera_command", required=True)
    i = sub.add_parser("intrinsics", help="write the camera's intrinsics into the config")
    i.add_argument("--config", default=str(DEFAULT_CONFIG), help="file to update (%(default)s)")
    i.add_argument("--width", type=int, default=1280)
    i.add_argument("--height", type=int, default=720)
    i.add_argument("--print-only", action="store_true", help="print, do not write the file")
    i.set_defaults(func=run_intrinsics)
    r = sub.add_parser("record", help="record colour + depth into a RealSense file")
    r.add_argument("out", help="output file (.bag; librealsense 2.56+ writes .db3)")
    r.add_argument("--seconds", type=float, default=10.0)
    r.add_argument("--width", type=int, default=1280)
    r.add_argument("--height", type=int, default=720)
    r.add_argument("--fps", type=int, default=15)
    r.set_defaults(func=run_record)
    return p


def update_config_text(text, intrinsics, size):
    """The config text with camera_intrinsics/image_width/image_height replaced."""
    fx, fy, cx, cy = intrinsics
    values = {
        "camera_intrinsics": f"[[{fx:.4f}, 0.0, {cx:.4f}], [0.0, {fy:.4f}, {cy:.4f}], [0.0, 0.0, 1.0]]",
        "image_width": str(size[0]), "image_height": str(size[1]),
    }
    for key, value in values.items():
        pattern = re.compile(rf"^{key}:.*$", re.MULTILINE)
        if pattern.search(text):
            text = pattern.sub(f"{key}: {value}", text, count=1)
        else:
            text = text.rstrip("\n") + f"\n{key}: {value}\n"
    return text


def run_intrinsics(args):
    from peppertrace.core import skeletal_config
    from peppertrace.io.realsense import color_intrinsics, start_pipeline
    try:
        pipe, profile = start_pipeline(args.width, args.height, 15, depth=False)
    except NoCameraError as exc:
        print(f"peppertrace camera intrinsics: {exc}", file=sys.stderr)
        return 1
    try:
        intr, size = color_intrinsics(profile)
    finally:
        pipe.stop()
    print(f"colour {size[0]}x{size[1]}: fx {intr.fx:.4f} fy {intr.fy:.4f} cx {intr.cx:.4f} "
          f"cy {intr.cy:.4f}")
    if args.print_only:
        return 0
    path = Path(args.config)
    text = update_config_text(path.read_text(), intr, size)
    skeletal_config.from_dict(parse_yaml(text, str(path)), source=str(path))
    path.write_text(text)
    print(f"wrote camera_intrinsics, image_width, image_height into {path}")
    return 0


def run_record(args):
    from peppertrace.io.realsense import start_pipeline
    try:
        pipe, _ = start_pipeline(args.width, args.height, args.fps, record_to=args.out)
    except NoCameraError as exc:
        print(f"peppertrace camera record: {exc}", file=sys.stderr)
        return 1
    except RuntimeError as exc:
        print(f"peppertrace camera record: cannot record to {args.out} ({exc}): librealsense "
              f"2.56+ writes only .db3 files; give OUT.db3", file=sys.stderr)
        return 1
    print(f"recording {args.seconds} s into {args.out}; Ctrl-C stops early", file=sys.stderr)
    try:
        end = time.monotonic() + args.seconds
        while time.monotonic() < end:
            pipe.wait_for_frames()
    except KeyboardInterrupt:
        pass
    finally:
        pipe.stop()
    print(f"wrote {args.out}", file=sys.stderr)
    return 0
