"""The `peppertrace` console command: tools around the ROS nodes.

    peppertrace statecharts export --out docs/statecharts
    peppertrace statecharts check
    peppertrace offline INPUT --out DIR [--filter NAME]
    peppertrace camera intrinsics | record OUT.bag
    peppertrace export SOURCE --format choregraphe|qianim|json|csv --out FILE [...]
    peppertrace report SOURCE --out DIR
"""
import argparse
import sys
from pathlib import Path

from peppertrace.paths import package_root

STATECHARTS = package_root() / "statecharts"
DIAGRAMS = package_root() / "docs" / "statecharts"
# The application's statechart models, by the name a chart's `model:` key gives; a chart
# without the key is the demonstration chart.
MODELS = {"DemonstrationModel": "peppertrace.core.demonstration:DemonstrationModel"}
DEFAULT_MODEL = "DemonstrationModel"


def _charts(directory):
    from peppertrace.core.statechart.registry import load_any

    files = sorted(Path(directory).glob("*.yaml"))
    if not files:
        raise SystemExit(f"peppertrace: no statecharts (*.yaml) in {directory}")
    return [load_any(f, MODELS, DEFAULT_MODEL) for f in files]


def cmd_statecharts(args):
    from peppertrace.core.statechart import export
    from peppertrace.core.statechart.loader import StatechartError

    try:
        charts = _charts(args.charts)
    except StatechartError as exc:
        print(f"peppertrace: {exc}", file=sys.stderr)
        return 2
    if args.action == "export":
        for chart in charts:
            for path in export.export(chart, args.out):
                print(f"wrote {path}")
        return 0
    problems = [p for chart in charts for p in export.stale(chart, args.out)]
    for p in problems:
        print(f"peppertrace: {p}", file=sys.stderr)
    if problems:
        print("peppertrace: regenerate with 'make docs' (or peppertrace statecharts export "
              f"--out {args.out}) and commit the result", file=sys.stderr)
        return 1
    print(f"statechart diagrams in {args.out} are up to date ({len(charts)} chart(s))")
    return 0


def build_parser():
    parser = argparse.ArgumentParser(prog="peppertrace", description="PepperTrace tools.")
    sub = parser.add_subparsers(dest="command", required=True)
    sc = sub.add_parser("statecharts", help="check and export the YAML statecharts")
    sc.add_argument("action", choices=["export", "check"],
                    help="export: write <name>.svg and <name>.mmd per chart; check: fail when "
                         "the committed diagrams differ from the YAML")
    sc.add_argument("--out", default=str(DIAGRAMS), help="diagram folder (default %(default)s)")
    sc.add_argument("--charts", default=str(STATECHARTS), help="statechart folder (default %(default)s)")
    sc.set_defaults(func=cmd_statecharts)
    from peppertrace.apps import camera as camera_cli, gesture, offline

    offline.add_parser(sub)
    camera_cli.add_parser(sub)
    gesture.add_parsers(sub)
    return parser


def main(argv=None):
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
