"""`make demo`'s performance section: the comparison with MediaPipe alone and the CPU shares
(showcase/baseline.py, showcase/performance.py, ros/node_cpu.py), without a master."""
import time

import pytest

from peppertrace.ros.node_cpu import CpuSampler, cpu_seconds
from peppertrace.showcase.baseline import fed_like_a_camera, targets
from peppertrace.showcase.performance import cpu_section, demonstrating_window


def test_fed_like_a_camera_takes_the_newest_frame_and_drops_the_rest():
    taken = []

    def slow(frame):       # longer than two camera periods, whatever the machine
        taken.append(frame)
        time.sleep(0.075)

    frames = list(range(1000))
    r = fed_like_a_camera(slow, frames, rate=30.0, seconds=1.0, warmup=2)
    ks = taken[2:]
    assert r["frames_done"] == len(ks) > 0
    assert all(b - a >= 2 for a, b in zip(ks, ks[1:])), ks      # older frames were dropped
    assert r["fps"] <= 30.0 / 2 + 1e-9
    assert r["latency_ms_p50"] >= 75.0 and r["latency_ms_p95"] >= r["latency_ms_p50"]


def test_a_fast_process_gets_every_frame_once_at_the_camera_rate():
    taken = []
    r = fed_like_a_camera(taken.append, list(range(1000)), rate=30.0, seconds=0.5, warmup=0)
    # In arrival order, each once (a busy machine may make it skip some, never repeat one).
    assert taken[0] == 0 and all(b > a for a, b in zip(taken, taken[1:]))
    assert r["frames_done"] <= 0.5 * 30 + 1


def test_targets_say_met_and_missed():
    alone = {"fps": 20.0, "latency_ms_p95": 80.0}
    ok = targets(19.0, 110.0, alone)
    assert ok["fps_ratio"] == 0.95 and ok["fps_ratio_result"] == "MET"
    assert ok["latency_p95_result"] == "MET" and ok["latency_p95_target_ms"].startswith("<= 115.0")
    bad = targets(12.0, 120.0, alone)
    assert bad["fps_ratio_result"] == "MISSED" and bad["latency_p95_result"] == "MISSED"
    none = targets(None, None, {})
    assert none["fps_ratio"] is None and "fps_ratio_result" not in none


def test_the_demonstrating_window_takes_its_substates():
    states = [(1.0, ["Robot_Connected_Idle"]), (2.0, ["Robot_Connected_Demonstrating_PersonLost"]),
              (3.0, ["Robot_Connected_Demonstrating_Tracking", "Logger_Recording"]),
              (9.0, ["Robot_Connected_Idle"])]
    assert demonstrating_window(states) == (2.0, 9.0)
    assert demonstrating_window(states[:3]) == (2.0, None)
    assert demonstrating_window(states[:1]) is None


def test_cpu_shares_per_process_and_against_targets():
    s = CpuSampler(["/video_driver", "/pepper_sim"])
    # 10 s at 5% of a core, then pepper_sim restarted (another pid): each process its own.
    s.samples["/video_driver"] = [(t, 0.05 * t, 7) for t in range(11)]
    s.samples["/pepper_sim"] = [(0, 0.0, 8), (5, 0.1, 8), (6, 50.0, 9), (11, 50.4, 9)]
    s.loads = [(t, 2.0) for t in range(11)]
    assert s.share("/video_driver") == pytest.approx(5.0)
    assert s.share("/pepper_sim") == pytest.approx(5.0)   # (0.1 + 0.4) s over 10 s
    assert s.share("/video_driver", 20, 30) is None
    section = cpu_section(s, (0, 10))
    assert section["video_driver"] == {"percent_core": 5.0, "target": "<= 10", "result": "MET",
                                       "window": "demonstrating"}
    assert section["load_average_1min"] == 2.0 and "recorder" not in section


def test_cpu_seconds_of_this_process_grow_and_a_gone_pid_is_none():
    import os
    before = cpu_seconds(os.getpid())
    sum(i * i for i in range(300000))
    assert cpu_seconds(os.getpid()) >= before
    assert cpu_seconds(2 ** 22 + 12345) is None


def test_the_demo_fps_counts_frames_processed_while_recording():
    from peppertrace.showcase.report import fps_while
    states = [(0.0, ["Logger_NotRecording"]), (10.0, ["Logger_Recording"]),
              (20.0, ["Logger_NotRecording"])]
    # Slow first inferences before the recording, then 25 frames a second.
    status = [(t, {"processed": 2 * t if t < 10 else 20 + 25 * (t - 10)}) for t in range(25)]
    run = {"states": states, "status": status}
    assert fps_while(run, "Logger_Recording") == pytest.approx(25.0)
    assert fps_while({"states": states[:1], "status": status}, "Logger_Recording") is None


def test_the_recorder_is_measured_while_it_idles_recording():
    from peppertrace.showcase.performance import idle_window
    states = [(0.0, ["Logger_NotRecording"]), (4.0, ["Logger_Recording"]),
              (12.0, ["Logger_NotRecording"])]
    assert idle_window(states) == (4.0, 11.0)
    assert idle_window(states[:2]) is None and idle_window(states[:1]) is None
    s = CpuSampler(["/demonstration_recorder"])
    # Busy (starting the recording) before 4 s, 3% of a core while recording.
    s.samples["/demonstration_recorder"] = [(t, (0.5 * t if t <= 4 else 2 + 0.03 * (t - 4)), 3)
                                            for t in range(13)]
    row = cpu_section(s, (0, 12), idle_window(states))["recorder"]
    assert row["percent_core"] == pytest.approx(3.0) and row["window"] == "recording (idle)"
    assert row["result"] == "MET"
