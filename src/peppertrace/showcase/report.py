"""The `make demo` report: numbers and pictures from the bags of one run.

Inputs: `run.bag` (what the demo driver's own `rosbag record` heard for the whole run: arm
commands, /joint_states, /peppertrace/state, /skeletal_model/status, /pepper_sim/report) and
the bags of the recording the scripted sequence made. Everything is measured from them:

- latency: rosbag's receive time of each /peppertrace/joint_angles message minus its header
  stamp, which the skeletal model copies from the camera image (the video driver stamps an
  image when it publishes it): image publish -> transport -> inference -> command publish,
  plus one local hop to the recorder (well under a millisecond on one machine);
- replay tracking error: /joint_states during the replay against the ideal following of the
  replayed commands (peppertrace.core.tracking), RMS over every arm joint and sample, degrees;
  the replayed commands are checked to be the recorded ones.
"""
import json
import math
from pathlib import Path

import numpy as np

from peppertrace.io.angle_plot import plot_joint_angles
from peppertrace.core.pepper import ARM_JOINTS, LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS
from peppertrace.core.tracking import error_stats_deg, ideal_reference
from peppertrace.core import topics

ARMS = {"left": LEFT_ARM_JOINTS, "right": RIGHT_ARM_JOINTS}
TOPICS = {
    "left": topics.LEFT_ARM_COMMAND,
    "right": topics.RIGHT_ARM_COMMAND,
    "angles": topics.JOINT_ANGLES,
    "joint_states": topics.JOINT_STATES,
    "feed": topics.SKELETON_FEED,
    "state": topics.STATE,
    "status": topics.SKELETAL_STATUS,
    "sim_report": topics.SIM_REPORT,
}
RUN_BAG_TOPICS = [TOPICS[k] for k in ("left", "right", "angles", "joint_states", "state",
                                      "status", "sim_report")] + [topics.SYSTEM_LOGS,
                                                                  topics.GUI_COMMANDS]
SUMMARY_KEYS = ("frames", "tracked_frames", "fps", "latency_ms_p50", "latency_ms_p95",
                "commands_published", "commands_clamped", "commands_refused",
                "replay_tracking_error_deg")


class ReportError(RuntimeError):
    pass


# --- reading ---------------------------------------------------------------------------
def _trajectory(msg, joints):
    """(time_from_start of the last point, positions in `joints` order) or None."""
    index = {n: i for i, n in enumerate(msg.joint_names)}
    if not msg.points or not all(j in index for j in joints):
        return None
    p = msg.points[-1]
    return p.time_from_start.to_sec(), [p.positions[index[j]] for j in joints]


def read_run(path):
    """Series from the run bag: commands per arm, joint states, state changes, status."""
    import rosbag
    out = {"commands": {"left": [], "right": []}, "joint_states": [], "states": [],
           "status": [], "sim_report": [], "angles": []}
    arm_of = {TOPICS["left"]: "left", TOPICS["right"]: "right"}
    with rosbag.Bag(str(path)) as bag:
        for topic, msg, t in bag.read_messages():
            t = t.to_sec()
            if topic in arm_of:
                arm = arm_of[topic]
                got = _trajectory(msg, ARMS[arm])
                if got is not None:
                    out["commands"][arm].append((t, got[0], got[1]))
            elif topic == TOPICS["joint_states"]:
                index = {n: i for i, n in enumerate(msg.name)}
                if all(j in index for j in ARM_JOINTS):
                    out["joint_states"].append(
                        (msg.header.stamp.to_sec() or t,
                         [msg.position[index[j]] for j in ARM_JOINTS]))
            elif topic == TOPICS["state"]:
                out["states"].append((t, json.loads(msg.data)["states"]))
            elif topic == TOPICS["status"]:
                out["status"].append((t, json.loads(msg.data)))
            elif topic == TOPICS["sim_report"]:
                out["sim_report"].append((t, json.loads(msg.data)))
            elif topic == TOPICS["angles"]:
                arms = _arm_angles(msg)
                if arms is not None:
                    out["angles"].append((t, msg.header.stamp.to_sec(), arms))
    return out


def _arm_angles(msg):
    """The ten arm angles (ARM_JOINTS order) of a joint-angles message, by name (it also
    carries the head and hands), or None when it lacks one."""
    index = {n: i for i, n in enumerate(msg.name)}
    if not all(j in index and index[j] < len(msg.position) for j in ARM_JOINTS):
        return None
    return [msg.position[index[j]] for j in ARM_JOINTS]


def read_recording(paths):
    """Commanded angles (receive time, image stamp, 10 angles), commands per arm, feed frames."""
    import rosbag
    angles, feed, commands = [], [], {"left": [], "right": []}
    arm_of = {TOPICS["left"]: "left", TOPICS["right"]: "right"}
    for p in paths:
        with rosbag.Bag(str(p)) as bag:
            for topic, msg, t in bag.read_messages():
                if topic == TOPICS["angles"]:
                    arms = _arm_angles(msg)
                    if arms is not None:
                        angles.append((t.to_sec(), msg.header.stamp.to_sec(), arms))
                elif topic in arm_of:
                    got = _trajectory(msg, ARMS[arm_of[topic]])
                    if got is not None:
                        commands[arm_of[topic]].append((t.to_sec(), got[0], got[1]))
                elif topic == TOPICS["feed"]:
                    feed.append((t.to_sec(), msg.header.stamp.to_sec(), msg))
    angles.sort(key=lambda a: a[0])
    feed.sort(key=lambda f: f[0])
    return {"angles": angles, "commands": commands, "feed": feed}


# --- analysis ----------------------------------------------------------------------------
def state_window(states, name):
    """(start, end) bag times of the first stretch in which `name` was active (end may be None)."""
    start = None
    for t, active in states:
        if name in active and start is None:
            start = t
        elif name not in active and start is not None:
            return start, t
    return (start, None) if start is not None else None


def latency_ms(angles):
    lat = np.array([(t - s) * 1000.0 for t, s, _ in angles if s > 0])
    if not lat.size:
        return None, None
    return float(np.percentile(lat, 50)), float(np.percentile(lat, 95))


def replay_tracking(run, recording):
    """Tracking error of /joint_states against the replayed commands, and the replay check."""
    window = state_window(run["states"], "Player_Replaying")
    if window is None:
        return {"error": "no replay in this run"}
    start, end = window
    end = end if end is not None else math.inf
    js = [(t, q) for t, q in run["joint_states"] if start <= t <= end]
    result = {"replay_start": start, "replay_s": (end - start) if end < math.inf else None}
    measured, vs_sent, vs_recorded, diffs = [], [], [], []
    for arm, joints in ARMS.items():
        sent = [c for c in run["commands"][arm] if start <= c[0] <= end]
        recorded = recording["commands"][arm]
        if not sent or not recorded:
            continue
        # The player first moves the arms to the recording's first pose (lead-in), then sends
        # the recorded commands at their recorded timing: the last ones sent are the recording.
        n = min(len(sent), len(recorded))
        lead_in, replayed, recorded = sent[:-n], sent[-n:], recorded[-n:]
        d = np.abs(np.array([c[2] for c in replayed]) - np.array([c[2] for c in recorded]))
        diffs.append(float(np.degrees(d.max())))
        first = replayed[0]
        # Replay time minus recording time, for plotting the replay on the recording's axis.
        result.setdefault("offset_s", first[0] - recorded[0][0])
        sel = [(t, q) for t, q in js if first[0] + first[1] <= t <= replayed[-1][0] + 0.5]
        if not sel:
            continue
        cols = [ARM_JOINTS.index(j) for j in joints]
        times = [t for t, _ in sel]
        t_cmd = [c[0] for c in sent]
        vs_sent.append(ideal_reference(t_cmd, [c[1] for c in sent], [c[2] for c in sent], times))
        # The recording itself, at the times the replay sent it.
        wanted = lead_in + [(r[0], o[1], o[2]) for r, o in zip(replayed, recorded)]
        vs_recorded.append(ideal_reference(t_cmd, [c[1] for c in wanted],
                                           [c[2] for c in wanted], times))
        measured.append(np.array([q for _, q in sel])[:, cols])
        result[f"replayed_commands_{arm}"] = n
    if not measured:
        return {**result, "error": "no replayed commands or joint states during the replay"}
    m = np.concatenate([x.ravel() for x in measured])
    rec = error_stats_deg(m, np.concatenate([x.ravel() for x in vs_recorded]))
    snt = error_stats_deg(m, np.concatenate([x.ravel() for x in vs_sent]))
    result.update({"rms_deg": rec["rms"], "p95_deg": rec["p95"], "max_deg": rec["max"],
                   "samples": rec["samples"],
                   "vs_replayed_commands_rms_deg": snt["rms"],
                   "vs_replayed_commands_p95_deg": snt["p95"],
                   "replay_vs_recorded_max_diff_deg": max(diffs) if diffs else None})
    return result


def fps_while(run, state):
    """Frames processed per second between the first and last skeletal model status (1 Hz)
    heard while `state` was active, from its `processed` counter; None when too short."""
    window = state_window(run["states"], state)
    if window is None:
        return None
    start, end = window[0], window[1] if window[1] is not None else math.inf
    inside = [(t, s["processed"]) for t, s in run["status"]
              if start <= t <= end and "processed" in s]
    if len(inside) < 2 or inside[-1][0] <= inside[0][0]:
        return None
    return (inside[-1][1] - inside[0][1]) / (inside[-1][0] - inside[0][0])


def summarise(run, recording, extra=None):
    status = run["status"][-1][1] if run["status"] else {}
    fps_values = [s.get("processing_fps") for _, s in run["status"] if s.get("processing_fps")]
    recording_fps = fps_while(run, "Logger_Recording")
    sim = run["sim_report"][-1][1] if run["sim_report"] else {}
    p50, p95 = latency_ms(recording["angles"])
    track = replay_tracking(run, recording)
    summary = {
        "frames": status.get("processed"),
        "tracked_frames": (status["processed"] - status.get("untracked", 0)) if status else None,
        "fps": (recording_fps if recording_fps is not None
                else float(np.median(fps_values)) if fps_values else None),
        "latency_ms_p50": p50,
        "latency_ms_p95": p95,
        "commands_published": status.get("published"),
        "commands_clamped": sim.get("clamped"),
        "commands_refused": sim.get("refused"),
        "replay_tracking_error_deg": track.get("rms_deg"),
        # How each figure was measured, and the figures beside them.
        "frames_received": status.get("received"),
        "frames_dropped_while_busy": status.get("dropped"),
        "skeletal_safety_clamped": status.get("clamped"),
        "skeletal_speed_limited": status.get("speed_limited"),
        "node_latency_ms_p50": _ms(status.get("latency_p50_s")),
        "node_latency_ms_p95": _ms(status.get("latency_p95_s")),
        "sim_speed_limited": sim.get("speed_limited"),
        "recorded_commands": len(recording["angles"]),
        "recorded_feed_frames": len(recording["feed"]),
        "replay": track,
        "method": {
            "frames": "skeletal model status: frames run through MediaPipe while demonstrating",
            "fps": "frames through the skeletal model per second while recording (its "
                   "status counters at the first and last status inside the recording; the "
                   "first seconds of demonstrating hold MediaPipe's first, slow inferences), "
                   "else the median of its processing_fps while demonstrating",
            "latency_ms": "rosbag receive time of /peppertrace/joint_angles minus its header "
                          "stamp (= the camera image's stamp) over the recording",
            "commands_clamped/refused": "the simulated Pepper's /pepper_sim/report at the end "
                                        "(live demonstration and replay)",
            "replay_tracking_error_deg": "RMS over the ten joints and every /joint_states "
                                         "sample of the replay, against an ideal follower of "
                                         "the recorded commands at the times the replay sent "
                                         "them (core/tracking.py); replay.vs_replayed_commands_* "
                                         "against what the player really sent (it speed-limits "
                                         "on receive-time jitter)",
        },
    }
    summary.update(extra or {})
    return summary


def _ms(s):
    return None if s is None else s * 1000.0


# --- pictures ----------------------------------------------------------------------------
def plot_angles(path, recording, run=None):
    """The ten commanded joints over the recording against Pepper's limits (shaded)."""
    angles = recording["angles"]
    if not angles:
        raise ReportError("the recording holds no /peppertrace/joint_angles: nothing to plot")
    # One time axis: the recorder's receive times, from the first recorded command.
    t0 = angles[0][0]
    t = np.array([a[0] - t0 for a in angles])
    q = np.array([a[2] for a in angles])
    measured = None
    if run is not None:
        track = replay_tracking(run, recording)
        if track.get("offset_s") is not None:
            start = track["replay_start"]
            end = start + (track["replay_s"] or math.inf)
            js = [(tt, qq) for tt, qq in run["joint_states"] if start <= tt <= end]
            if js:
                measured = (np.array([tt - track["offset_s"] - t0 for tt, _ in js]),
                            np.array([qq for _, qq in js]))
    plot_joint_angles(path, t, q, "PepperTrace demo: the ten commanded arm joints (green: "
                                  "Pepper's limits)", xlabel="t (s) from the first recorded command",
                      command_label="commanded (recorded)", steps=True, measured=measured,
                      measured_label="simulated Pepper during the replay")


def contact_sheet(path, recording, moments=8, height=320):
    """`moments` camera frames with the skeleton overlay beside Pepper's commanded pose."""
    import cv2
    from cv_bridge import CvBridge
    from peppertrace.io.stick_figure import render_angles

    feed, angles = recording["feed"], recording["angles"]
    if not feed or not angles:
        raise ReportError("the recording holds no skeleton feed or no commanded angles: record "
                          "skeleton_feed and estimated_angles")
    bridge = CvBridge()
    stamps = np.array([a[1] for a in angles])
    picks = np.unique(np.linspace(0, len(feed) - 1, min(moments, len(feed))).round().astype(int))
    t0 = angles[0][1]
    tiles = []
    for k in picks:
        _, stamp, msg = feed[k]
        img = bridge.imgmsg_to_cv2(msg, "bgr8")
        img = cv2.resize(img, (max(1, round(img.shape[1] * height / img.shape[0])), height),
                         interpolation=cv2.INTER_AREA)
        # The command made from this very frame shares its stamp; else the nearest one.
        j = int(np.argmin(np.abs(stamps - stamp))) if stamp > 0 else 0
        fig = render_angles(dict(zip(ARM_JOINTS, angles[j][2])), 2 * height, height)
        tile = np.hstack([img, fig])
        cv2.putText(tile, f"t = {angles[j][1] - t0:4.1f} s", (6, height - 10),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1, cv2.LINE_AA)
        tiles.append(tile)
    width = max(t.shape[1] for t in tiles)
    tiles = [np.pad(t, ((0, 0), (0, width - t.shape[1]), (0, 0))) for t in tiles]
    if len(tiles) % 2:
        tiles.append(np.zeros_like(tiles[0]))
    rows = [np.hstack([tiles[i], np.full((height, 8, 3), 255, np.uint8), tiles[i + 1]])
            for i in range(0, len(tiles), 2)]
    sep = np.full((8, rows[0].shape[1], 3), 255, np.uint8)
    sheet = np.vstack([x for r in rows for x in (r, sep)][:-1])
    cv2.imwrite(str(path), sheet)
    return len(picks)


def quality_summary(out, recording_paths):
    """quality.json and quality.png of the recording (as `peppertrace report` writes them);
    the headline figures for summary.json."""
    from peppertrace.core.gesture import GestureError
    from peppertrace.ros.quality_report import write_for_paths

    try:
        q = write_for_paths(recording_paths, out, "the demo's recording")
    except GestureError as exc:
        return {"error": str(exc)}
    ldlj = [v for v in q["smoothness_ldlj"].values() if v is not None]
    return {"file": "quality.json", "duration_s": q["duration_s"],
            "tracked_share": q["tracked_share"], "clamped_commands": q["clamped_commands"],
            "speed_limited_commands": q["speed_limited_commands"],
            "smoothness_ldlj_median": float(np.median(ldlj)) if ldlj else None}


def write_report(out, run_bag, recording_paths, extra=None):
    """Write angles.png, contact_sheet.png, quality.json, quality.png and summary.json into
    `out`; return the summary."""
    out = Path(out)
    run = read_run(run_bag)
    recording = read_recording(recording_paths)
    summary = summarise(run, recording, extra)
    plot_angles(out / "angles.png", recording, run)
    summary["contact_sheet_moments"] = contact_sheet(out / "contact_sheet.png", recording)
    summary["quality"] = quality_summary(out, recording_paths)
    rewrite_summary(out, summary)
    return summary


def rewrite_summary(out, summary):
    (Path(out) / "summary.json").write_text(json.dumps(summary, indent=2, default=_json) + "\n")


def _json(value):
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON")
