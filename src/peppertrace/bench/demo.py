"""`make demo` as a benchmark: its imitation figures beside MediaPipe alone, and each node's CPU.

Runs the scripted demo (python -m peppertrace.showcase.run --headless, its own roscore) into
a temporary folder and prints its summary's performance section (showcase/performance.py):
fps and latency p95 against MediaPipe alone on the same frames at the same camera rate,
measured right after the run, and the % of one core of the video driver, the simulated
Pepper and the skeletal model while demonstrating and of the recorder while it idles
(recording), with the load average. On failure the launch log's end is shown.
"""
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[3]


def bench_demo():
    with tempfile.TemporaryDirectory(prefix="peppertrace-bench-demo-") as tmp:
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(
            p for p in (str(REPO / "src"), os.environ.get("PYTHONPATH")) if p))
        for k in [k for k in env if k.startswith("ROS_") and k != "ROS_PACKAGE_PATH"]:
            env.pop(k)
        out = Path(tmp) / "report"
        proc = subprocess.run([sys.executable, "-m", "peppertrace.showcase.run", "--headless",
                               "--out", str(out)], env=env, capture_output=True, text=True,
                              timeout=400, cwd=REPO)
        if proc.returncode != 0 or not (out / "summary.json").exists():
            log = out / "logs" / "launch.out"
            tail = log.read_text(errors="replace")[-1500:] if log.exists() else ""
            raise RuntimeError(f"make demo failed (exit {proc.returncode}): "
                               f"{proc.stdout[-800:]}\nlaunch log: {tail}")
        summary = json.loads((out / "summary.json").read_text())
    return rows(summary.get("performance") or {})


def rows(perf):
    """Benchmark rows from a summary's performance section."""
    out = []
    imit = perf.get("imitation") or {}
    alone = perf.get("mediapipe_alone") or {}
    cpu = perf.get("cpu") or {}
    load = f"load {cpu.get('load_average_1min')}"
    if imit:
        out += [("demo fps (skeletal model while demonstrating)", imit["demo_fps"], "fps", None),
                (f"demo MediaPipe alone, same frames fed at {alone.get('rate', 30):g} fps",
                 imit["mediapipe_alone_fps"], "fps", None),
                (f"demo fps / MediaPipe alone ({load})", imit["fps_ratio"], "ratio",
                 imit["fps_ratio_target"]),
                ("demo MediaPipe alone latency p95", imit["mediapipe_alone_latency_ms_p95"],
                 "ms", None)]
        limit = imit.get("latency_p95_target_ms")
        out.append(("demo latency p95 (image stamp -> command)", imit["demo_latency_ms_p95"],
                    "ms", limit.split(" (")[0] if limit else None))
    for key in ("video_driver", "recorder", "pepper_sim", "skeletal_model"):
        row = cpu.get(key)
        if row:
            out.append((f"demo cpu {key} while {row.get('window', 'demonstrating')} ({load})",
                        row["percent_core"], "% core", row.get("target")))
    return out
