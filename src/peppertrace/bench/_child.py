"""Benchmark rows measured in a fresh Python process: MediaPipe, ROS or a timing loop then
starts from nothing, not from whatever an earlier benchmark left in this one."""
import json
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[3]
ROWS_MARK = "ROWS "


def print_rows(rows):
    """The child's side: its rows on one marked line of stdout."""
    print(ROWS_MARK + json.dumps(rows), flush=True)


def rows_in_child(module, args, what, timeout=600):
    """Run ``python -m module *args`` and return the rows it printed with print_rows;
    RuntimeError with the end of its stderr when it printed none."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        p for p in (str(REPO / "src"), os.environ.get("PYTHONPATH")) if p))
    proc = subprocess.run([sys.executable, "-m", module, *args], env=env,
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          timeout=timeout)
    for line in reversed(proc.stdout.splitlines()):
        if line.startswith(ROWS_MARK):
            return [tuple(r) for r in json.loads(line[len(ROWS_MARK):])]
    raise RuntimeError(f"{what} benchmark failed (exit {proc.returncode}): "
                       f"{proc.stderr[-2000:]}")
