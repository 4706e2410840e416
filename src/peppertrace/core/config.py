"""Typed configuration files, checked once at start, documented from one place.

Every node describes its configuration as a *schema*: a dict ``key -> entry`` where an
entry is a tuple ``(type, default, description)`` or ``(type, default, description, check)``.

- ``type`` is a Python type or a tuple of them (``(int, type(None))`` for "int or null").
  ``float`` also accepts ints; ``bool`` is never accepted where a number is wanted, because
  ``true`` for a frame rate is a typo, not a value.
- ``default`` is used when the key is missing; ``REQUIRED`` makes the key mandatory.
- ``check`` (optional) is ``check(value) -> None | str``; a string is the problem, written
  as "what is wrong: what to do".

``load_config(path, schema)`` reads a YAML (or JSON, a subset of YAML) file and returns a
plain dict with every schema key present. Any problem raises ``ConfigError`` whose message
names the file, the key, what was expected and how to fix it; unknown keys are errors too
(with the closest valid key suggested), since a misspelt key would otherwise be silently
replaced by its default.

``describe(schema)`` renders the schema as a Markdown table for the README.
"""
import difflib
import os

import yaml


class ConfigError(ValueError):
    """A configuration file that cannot be used; the message says why and what to do."""


class _Required:
    def __repr__(self):
        return "REQUIRED"


REQUIRED = _Required()

_TYPE_NAMES = {str: "string", int: "integer", float: "number", bool: "true/false",
               list: "list", dict: "mapping", type(None): "null"}


def type_name(t):
    """Human name of a schema type (``(int, NoneType)`` -> ``integer or null``)."""
    if isinstance(t, tuple):
        return " or ".join(type_name(x) for x in t)
    return _TYPE_NAMES.get(t, getattr(t, "__name__", str(t)))


def _matches(value, t):
    types = t if isinstance(t, tuple) else (t,)
    for one in types:
        if one is float and isinstance(value, (int, float)) and not isinstance(value, bool):
            return True
        if one is int and isinstance(value, bool):
            continue
        if isinstance(value, one):
            return True
    return False


def _entry(schema, key):
    entry = schema[key]
    if len(entry) == 3:
        return entry + (None,)
    if len(entry) == 4:
        return entry
    raise TypeError(f"schema entry {key!r} must be (type, default, description[, check])")


def check_config(data, schema, source="<config>"):
    """Check a mapping against a schema; returns a new dict with defaults filled in."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: the file must hold a mapping of key: value pairs, "
                          f"not a {type(data).__name__}: write one 'key: value' per line")
    unknown = sorted(set(data) - set(schema), key=str)
    if unknown:
        hints = []
        for key in unknown:
            close = difflib.get_close_matches(str(key), list(schema), n=1)
            hints.append(f"{key!r}" + (f" (did you mean {close[0]!r}?)" if close else ""))
        raise ConfigError(f"{source}: unknown key {', '.join(hints)}: remove it or correct the "
                          f"spelling; valid keys are {', '.join(sorted(schema))}")
    out = {}
    for key in schema:
        t, default, description, check = _entry(schema, key)
        if key not in data:
            if default is REQUIRED:
                raise ConfigError(f"{source}: missing key {key!r} ({description}): add "
                                  f"'{key}: <{type_name(t)}>' to the file")
            out[key] = default
            continue
        value = data[key]
        if not _matches(value, t):
            raise ConfigError(f"{source}: key {key!r} must be {_article(type_name(t))} ({description}), "
                              f"got {value!r} ({type(value).__name__}): write e.g. "
                              f"'{key}: {_example(t, default)}'")
        wants_float = t is float or (isinstance(t, tuple) and float in t and int not in t)
        if wants_float and isinstance(value, int):
            value = float(value)
        if check is not None:
            problem = check(value)
            if problem:
                raise ConfigError(f"{source}: key {key!r} = {value!r}: {problem}")
        out[key] = value
    return out


def _article(name):
    return ("an " if name[0] in "aeiou" else "a ") + name


def _example(t, default):
    if default is not REQUIRED and default is not None:
        return yaml.safe_dump(default, default_flow_style=True).strip().removesuffix("...").strip()
    first = t[0] if isinstance(t, tuple) else t
    return {str: "text", int: "1", float: "1.0", bool: "true", list: "[]", dict: "{}"}.get(first, "...")


def load_config(path, schema):
    """Read and check a YAML/JSON configuration file; see the module docstring."""
    path = os.fspath(path)
    if not os.path.exists(path):
        raise ConfigError(f"{path}: configuration file not found: check the path, or copy the "
                          f"default from the package's config/ folder")
    try:
        with open(path, encoding="utf-8") as f:
            data = yaml.safe_load(f)
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read the configuration file ({exc.strerror}): "
                          f"check its permissions") from exc
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise ConfigError(f"{path}: not valid YAML/JSON{where} ({getattr(exc, 'problem', exc)}): "
                          f"fix the syntax there") from exc
    return check_config(data, schema, source=path)


def defaults(schema):
    """The schema's defaults (keys without a default are left out)."""
    return {k: _entry(schema, k)[1] for k in schema if _entry(schema, k)[1] is not REQUIRED}


def describe(schema):
    """A Markdown table of the schema: key, type, default, description."""
    rows = ["| key | type | default | description |", "|---|---|---|---|"]
    for key in schema:
        t, default, description, _ = _entry(schema, key)
        shown = "(required)" if default is REQUIRED else f"`{default!r}`"
        rows.append(f"| {key} | {type_name(t)} | {shown} | {description} |")
    return "\n".join(rows)


# Small checks shared by schemas.
def positive(value):
    return None if value > 0 else "must be greater than 0: use a positive value"


def non_negative(value):
    return None if value >= 0 else "must not be negative"


def one_of(*choices):
    def check(value):
        return None if value in choices else f"must be one of {', '.join(map(str, choices))}"
    return check


def ros_name(value):
    if not value or not value.startswith("/") or " " in value:
        return "must be an absolute ROS name starting with '/', without spaces (e.g. '/camera/color/image_raw')"
    return None
