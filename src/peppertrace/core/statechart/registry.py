"""Which model class each statechart file is written for (its `model:` key)."""
import importlib
from pathlib import Path

import yaml

from .loader import StatechartError, load_chart

MODELS = {
    "DemonstrationModel": "peppertrace.core.demonstration:DemonstrationModel",
}


def model_class(name, path):
    target = MODELS.get(name)
    if target is None:
        raise StatechartError(f"{path}: model: unknown model '{name}'; known: {sorted(MODELS)} "
                              f"(add yours to peppertrace.core.statechart.registry.MODELS)")
    module, attr = target.split(":")
    return getattr(importlib.import_module(module), attr)


def load_any(path):
    """Load a chart file whose model is named inside it."""
    path = Path(path)
    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError):
        doc = None   # load_chart reports the problem with file and line
    name = doc.get("model") if isinstance(doc, dict) else None
    cls = model_class(name, path) if name else None
    if cls is None:
        from ..demonstration import DemonstrationModel as cls  # noqa: N813 - report via loader
    return load_chart(path, cls)
