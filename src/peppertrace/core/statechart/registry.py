"""Which model class each statechart file is written for (its `model:` key).

The registry is generic: the application passes its models in (apps/cli.py has the
demonstration model), so the statechart package knows no model of its own.
"""
import importlib
from pathlib import Path

import yaml

from .loader import StatechartError, load_chart


def model_class(name, path, models):
    """The class `models[name]` names ("module:attr" or a class)."""
    target = models.get(name)
    if target is None:
        raise StatechartError(f"{path}: model: unknown model '{name}'; known: {sorted(models)} "
                              "(register yours in the models the caller passes, e.g. "
                              "peppertrace.apps.cli.MODELS)")
    if not isinstance(target, str):
        return target
    module, attr = target.split(":")
    return getattr(importlib.import_module(module), attr)


def load_any(path, models, default=None):
    """Load a chart file whose model is named inside it (`model:`), else `default`'s model."""
    path = Path(path)
    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError):
        doc = None   # load_chart reports the problem with file and line
    name = doc.get("model") if isinstance(doc, dict) else None
    cls = model_class(name or default, path, models)
    return load_chart(path, cls)
