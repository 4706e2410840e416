"""Each arm on its own (issue 16 item 1): on the Pose2Sim sample's four camera views (cam01 ..
cam04, some side-on), the share of frames in which `peppertrace offline` imitated each arm
against MediaPipe's own share of frames with that arm's shoulder, elbow and wrist visible
(the pipeline's own visibility threshold, min_visibility), and their ratio. The figures are
the offline summary's `per_arm`, so the benchmark measures what the command reports."""
from pathlib import Path

from peppertrace.bench.offline import _convert
from peppertrace.paths import SOURCE_ROOT

VIDEOS = SOURCE_ROOT / ".cache" / "samples" / "pose2sim" / "videos"
VIEWS = ("cam01", "cam02", "cam03", "cam04")
TARGET_RATIO = ">= 0.95"


def bench_per_arm(views=VIEWS, folder=VIDEOS):
    rows = []
    for view in views:
        video = Path(folder) / f"{view}.mp4"
        if not video.exists():
            rows.append((f"per-arm {view}: sample video", "missing: run make setup", "", None))
            continue
        code, _, summary = _convert(video)
        if code != 0:
            rows.append((f"per-arm {view}: conversion", f"failed with exit code {code}", "",
                         None))
            continue
        # Before issue 16 a frame counted only with both arms in view: either arm now.
        rows.append((f"per-arm {view} frames with an arm imitated",
                     round(summary["tracked_frames"] / max(summary["frames"], 1), 3),
                     "fraction", None))
        for arm, v in summary["per_arm"].items():
            name = f"per-arm {view} {arm.replace('_', ' ')}"
            rows += [
                (f"{name} imitated share", round(v["imitated_share"], 3), "fraction", None),
                (f"{name} MediaPipe visible share", round(v["mediapipe_visible_share"], 3),
                 "fraction", None),
                (f"{name} imitated / visible", None if v["ratio"] is None else
                 round(v["ratio"], 3), "ratio", TARGET_RATIO),
            ]
    return rows
