"""`make demo`'s performance section: imitation beside MediaPipe alone, and each node's CPU.

- imitation: the demo's fps and latency p95 (showcase/report.py: the skeletal model's
  processing_fps while demonstrating; rosbag receive time of each command minus its image
  stamp) beside MediaPipe alone on the same frames fed at the same camera rate, measured
  right after the run (showcase/baseline.py); targets: fps >= 0.9x, p95 <= alone + 35 ms;
- CPU: % of one core of the video driver, skeletal model, simulated Pepper and GUI while
  demonstrating, and of the recorder node while it idles in the run: recording (the rosbag
  record children that write the bags are its only work then, and they are not counted),
  the last second cut off as that is where STOP_RECORD stops them; from /proc/<pid>/stat
  sampled during the run (ros/node_cpu.py), with the machine's load average.
"""
from peppertrace.showcase.baseline import targets

NODES = {"video_driver": "/video_driver", "skeletal_model": "/skeletal_model",
         "recorder": "/demonstration_recorder", "pepper_sim": "/pepper_sim",
         "gui": "/demonstration_gui"}
CPU_TARGETS = {"video_driver": 10.0, "recorder": 5.0, "pepper_sim": 5.0, "gui": 25.0}
DEMONSTRATING = "Robot_Connected_Demonstrating"


def demonstrating_window(states):
    """(start, end) bag times of the first stretch with Demonstrating (or a substate) active."""
    start = None
    for t, active in states:
        on = any(a == DEMONSTRATING or a.startswith(DEMONSTRATING + "_") for a in active)
        if on and start is None:
            start = t
        elif not on and start is not None:
            return start, t
    return (start, None) if start is not None else None


def idle_window(states, state="Logger_Recording", stopping_s=1.0):
    """(start, end) of the first `state` stretch, its last `stopping_s` cut off; or None."""
    start = end = None
    for t, active in states:
        if state in active and start is None:
            start = t
        elif state not in active and start is not None:
            end = t
            break
    if start is None or end is None or end - stopping_s <= start:
        return None
    return start, end - stopping_s


def cpu_section(sampler, window, idle=None):
    """{node: {percent_core, target, result, window}} over `window` (the recorder over
    `idle` when given), plus the load average over `window`."""
    start, end = window or (None, None)
    out = {}
    for key, name in NODES.items():
        w = idle if key == "recorder" and idle else (start, end)
        pct = sampler.share(name, *w)
        if pct is None:
            continue
        row = {"percent_core": pct,
               "window": "recording (idle)" if w is idle else
               ("demonstrating" if window else "whole run")}
        if key in CPU_TARGETS:
            row["target"] = f"<= {CPU_TARGETS[key]:g}"
            row["result"] = "MET" if pct <= CPU_TARGETS[key] else "MISSED"
        out[key] = row
    out["load_average_1min"] = sampler.load(start, end)
    out["window"] = "demonstrating" if window else "whole run"
    return out


def performance(summary, states, sampler, alone):
    """The section for summary.json (`alone`: baseline.mediapipe_alone's result or None)."""
    window = demonstrating_window(states)
    section = {"cpu": cpu_section(sampler, window, idle_window(states)) if sampler else None}
    if alone is not None:
        section["mediapipe_alone"] = alone
        section["imitation"] = targets(summary.get("fps"), summary.get("latency_ms_p95"),
                                       alone)
        section["comparison"] = (
            f"MediaPipe alone (solutions API, defaults, model {alone.get('model')}) on the "
            f"same frames as the demo (the clip as a {alone.get('rate'):g} fps camera, same "
            f"width), fed at {alone.get('rate'):g} fps for {alone.get('seconds'):g} s right "
            "after the run: when free it takes the newest frame that has arrived; fps = "
            "frames done per second, latency = arrival -> landmarks. The demo's fps is the "
            "skeletal model's processing_fps (frames done per second) while demonstrating, "
            "its latency the image stamp -> command receipt by rosbag")
    return section


def lines(section):
    """Printable lines for the end of `make demo`."""
    out = []
    imit = section.get("imitation")
    if imit:
        out.append(f"  imitation fps {imit['demo_fps']} vs MediaPipe alone "
                   f"{imit['mediapipe_alone_fps']}: ratio {imit['fps_ratio']} (target "
                   f"{imit['fps_ratio_target']}) {imit.get('fps_ratio_result', '')}")
        out.append(f"  latency p95 {_num(imit['demo_latency_ms_p95'])} ms vs MediaPipe alone "
                   f"{imit['mediapipe_alone_latency_ms_p95']} ms (target "
                   f"{imit['latency_p95_target_ms']}) {imit.get('latency_p95_result', '')}")
    cpu = section.get("cpu") or {}
    for key in NODES:
        row = cpu.get(key)
        if row:
            out.append(f"  cpu {key:15s} {row['percent_core']:5.1f} % core"
                       + (f" (target {row['target']}) {row['result']}" if "target" in row else "")
                       + ("" if row["window"] == cpu["window"] else f" ({row['window']})"))
    if cpu:
        out.append(f"  (cpu over the {cpu['window']} stretch, load average "
                   f"{cpu['load_average_1min']})")
    return out


def _num(v):
    return f"{v:.1f}" if isinstance(v, float) else v
