"""quality.json and quality.png of one demonstration, for `peppertrace report`, the GUI's
recording details (through that command) and `make demo`'s report."""
import json
from pathlib import Path

from peppertrace.core import skeletal_config
from peppertrace.core.quality import quality
from peppertrace.io.quality_plot import plot_quality
from peppertrace.paths import config_dir
from peppertrace.ros.gesture_source import load_motion, motion_of_paths


def recording_speed_fraction():
    """The speed limit the skeletal model's safety stage commands under."""
    return skeletal_config.load(config_dir() / "skeletal_model.yaml")["speed_fraction"]


def write(out_dir, motion, name, frames=None, topics=(), speed_fraction=None):
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    fraction = recording_speed_fraction() if speed_fraction is None else speed_fraction
    figures = {"source": name, "topics": list(topics), **quality(motion, fraction, frames)}
    (out / "quality.json").write_text(json.dumps(figures, indent=1) + "\n")
    plot_quality(out / "quality.png", motion, figures, name)
    return figures


def write_for_source(source, out_dir, data_dir, speed_fraction=None):
    """For a bag, an offline folder or a library reference (ros.gesture_source)."""
    motion, name, frames, topics = load_motion(source, data_dir)
    return write(out_dir, motion, name, frames, topics, speed_fraction)


def write_for_paths(paths, out_dir, name, speed_fraction=None):
    """For the bags of one recording."""
    motion, topics = motion_of_paths(paths)
    return write(out_dir, motion, name, None, topics, speed_fraction)
