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
import math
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
        if isinstance(value, float) and not math.isfinite(value):
            # .inf or .nan would switch a limit or a timeout off, and fail far from here.
            raise ConfigError(f"{source}: key {key!r} = {value!r}: must be a finite number "
                              f"({description}): write e.g. '{key}: {_example(t, default)}'")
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


class UniqueKeyLoader(yaml.SafeLoader):
    """yaml.SafeLoader that refuses a key given twice in one mapping (YAML's own rule, which
    PyYAML does not enforce: the later value would silently win)."""

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = {}
            for key_node, _ in node.value:
                try:
                    key = self.construct_object(key_node, deep=True)
                    hash(key)
                except (TypeError, yaml.YAMLError):
                    continue  # the base class reports an unusable key
                if key in seen:
                    raise ConfigError(
                        f"duplicate key {key!r} at line {key_node.start_mark.line + 1} (first "
                        f"at line {seen[key] + 1}): keep one of them")
                seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


def parse_yaml(text, source="<config>"):
    """yaml.safe_load with duplicate keys refused; ConfigError naming the source and line."""
    try:
        return yaml.load(text, Loader=UniqueKeyLoader)  # noqa: S506 -- a SafeLoader subclass
    except ConfigError as exc:
        raise ConfigError(f"{source}: {exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise ConfigError(f"{source}: not valid YAML/JSON{where} "
                          f"({getattr(exc, 'problem', None) or exc}): fix the syntax there") from None
    except RecursionError:
        raise ConfigError(f"{source}: nested too deeply to read: flatten it") from None


def read_yaml_file(path, what="configuration file"):
    """Read a UTF-8 YAML file; every failure is a ConfigError naming the file and the fix."""
    path = os.fspath(path)
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except FileNotFoundError:
        raise ConfigError(f"{path}: cannot read the {what}: file not found: check the path, "
                          "or copy the default from the package's config/ folder") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read the {what} ({exc.strerror or exc}): check "
                          "that it is a readable file") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        raise ConfigError(f"{path}: the {what} is not UTF-8 text (byte 0x{raw[exc.start]:02x} "
                          f"at line {line}): save it as UTF-8") from None
    return parse_yaml(text, source=path)


def load_config(path, schema):
    """Read and check a YAML/JSON configuration file; see the module docstring."""
    path = os.fspath(path)
    return check_config(read_yaml_file(path), schema, source=path)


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


# Small checks shared by schemas (non-finite floats are refused before these run).
def positive(value):
    return None if value > 0 else "must be greater than 0: use a positive value"


def non_negative(value):
    return None if value >= 0 else "must not be negative"


def fraction(value):
    """A fraction of a limit: more than 1 would lift the limit itself."""
    if not 0 < value <= 1:
        return "must be a fraction in (0, 1] of the limit: use e.g. 0.5"
    return None


def one_of(*choices):
    def check(value):
        return None if value in choices else f"must be one of {', '.join(map(str, choices))}"
    return check


def ros_name(value):
    if not value or not value.startswith("/") or " " in value:
        return "must be an absolute ROS name starting with '/', without spaces (e.g. '/camera/color/image_raw')"
    return None
