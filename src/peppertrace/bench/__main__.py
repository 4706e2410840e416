"""`make bench`: run every benchmark and print one table, each figure beside its target.

Each module under peppertrace.bench has `bench_*()` functions returning rows
`(name, value, unit, target)`; target is a text such as "<= 50" or None. A benchmark
that cannot run here (no display, no model) reports why instead of a number.
"""
import argparse
import importlib
import os
import inspect
import pkgutil
import sys
import time
import traceback

import peppertrace.bench as package


def _benches(only):
    for info in sorted(pkgutil.iter_modules(package.__path__), key=lambda m: m.name):
        if info.name.startswith("_") or (only and info.name not in only):
            continue
        module = importlib.import_module(f"{package.__name__}.{info.name}")
        for name, fn in inspect.getmembers(module, inspect.isfunction):
            if name.startswith("bench_") and fn.__module__ == module.__name__:
                yield f"{info.name}.{name}", fn


def _target_text(target):
    """A bare number as a target is a ceiling (times, CPU): written '<= N'."""
    if isinstance(target, (int, float)) and not isinstance(target, bool):
        return f"<= {target:g}"
    return target


def _meets(value, target):
    if target is None or not isinstance(value, (int, float)):
        return ""
    op, _, number = target.partition(" ")
    try:
        limit = float(number)
    except ValueError:
        return ""
    ok = {"<=": value <= limit, "<": value < limit, ">=": value >= limit, ">": value > limit}.get(op)
    return "" if ok is None else ("MET" if ok else "MISSED")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="peppertrace.bench", description=__doc__)
    parser.add_argument("only", nargs="*", help="benchmark modules to run (default: all)")
    args = parser.parse_args(argv)
    # MediaPipe's C++ INFO and WARNING lines would bury the table.
    os.environ.setdefault("GLOG_minloglevel", "2")
    rows = []
    for name, fn in _benches(set(args.only)):
        print(f"running {name} ...", file=sys.stderr, flush=True)
        start = time.monotonic()
        try:
            for name_, value, unit, target in fn() or []:
                rows.append((name_, value, unit, _target_text(target)))
        except Exception as exc:  # noqa: BLE001 - one broken benchmark must not hide the rest
            traceback.print_exc()
            rows.append((name, f"failed: {exc}", "", None))
        print(f"  {name}: {time.monotonic() - start:.1f} s", file=sys.stderr, flush=True)
    width = max([len(r[0]) for r in rows] + [10])
    print()
    print(f"{'benchmark':<{width}}  {'value':>12}  {'unit':<10}  {'target':<10}  result")
    print("-" * (width + 48))
    for name, value, unit, target in rows:
        shown = f"{value:12.3f}" if isinstance(value, float) else f"{value!s:>12}"
        print(f"{name:<{width}}  {shown}  {unit:<10}  {target or '':<10}  {_meets(value, target)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
