"""Strict reading of the JSON the window subscribes to (/peppertrace/state, /peppertrace/demos,
/skeletal_model/status), pure Python.

Anyone on the ROS network can publish on those topics, so every failure is a ValueError that
names the topic and the problem: not JSON, nested too deeply, a number out of range (1e400 is
infinity to `json`), a field of the wrong type. The view model turns the checked values into
what the window shows; the window logs the ValueError and keeps its last good state.
"""
import json
import math

MAX_TEXT = 4 * 1024 * 1024     # characters; a demo list of thousands of recordings fits
MAX_DEPTH = 20                 # the real messages nest 4 deep


def _refuse_constant(name):
    raise ValueError(f"{name} is not a number JSON allows")


def _finite_float(text):
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"the number {text[:30]} is out of range")
    return value


def _depth(value, limit):
    """Nesting depth of `value`, stopping (with limit + 1) as soon as it is over `limit`."""
    stack = [(value, 1)]
    deepest = 0
    while stack:
        item, depth = stack.pop()
        deepest = max(deepest, depth)
        if deepest > limit:
            return deepest
        if isinstance(item, dict):
            stack.extend((v, depth + 1) for v in item.values())
        elif isinstance(item, list):
            stack.extend((v, depth + 1) for v in item)
    return deepest


def _float_or_none(text):
    value = float(text)
    return value if math.isfinite(value) else None


def load_json(text, topic, non_finite_as_null=False):
    """The decoded JSON value of one message, or ValueError naming `topic` and the problem.

    NaN, Infinity and numbers out of range are refused, or read as null with
    `non_finite_as_null` (for status counters the window does not use, which a node may
    legitimately publish as NaN while it has no figure yet).
    """
    if not isinstance(text, str):
        raise ValueError(f"{topic}: the message is not text")
    if len(text) > MAX_TEXT:
        raise ValueError(f"{topic}: a message of {len(text)} characters is over {MAX_TEXT}")
    try:
        if non_finite_as_null:
            data = json.loads(text, parse_constant=lambda _: None, parse_float=_float_or_none)
        else:
            data = json.loads(text, parse_constant=_refuse_constant, parse_float=_finite_float)
    except RecursionError:
        raise ValueError(f"{topic}: the JSON is nested too deeply") from None
    except ValueError as exc:  # JSONDecodeError, and ours above (json keeps their messages)
        raise ValueError(f"{topic} is not JSON ({str(exc)[:200]})") from None
    if _depth(data, MAX_DEPTH) > MAX_DEPTH:
        raise ValueError(f"{topic}: the JSON is nested more than {MAX_DEPTH} deep")
    return data


def _show(value):
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def text_field(data, key, topic, optional=True):
    """`data[key]` as a str (None when missing or null and `optional`)."""
    value = data.get(key)
    if value is None and optional:
        return None
    if not isinstance(value, str):
        raise ValueError(f"{topic}: '{key}' must be text, got {_show(value)}")
    return value


def text_list(data, key, topic):
    """`data[key]` as a list of str ([] when missing or null)."""
    value = data.get(key)
    if value is None:
        return []
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise ValueError(f"{topic}: '{key}' must be a list of text, got {_show(value)}")
    return list(value)


def int_field(data, key, topic):
    value = data.get(key)
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < 2 ** 31:
        raise ValueError(f"{topic}: '{key}' must be a whole number, got {_show(value)}")
    return value


def number_field(data, key, topic):
    """A finite number, or None when missing or null."""
    value = data.get(key)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or \
            not math.isfinite(value) or abs(value) > 1e12:
        raise ValueError(f"{topic}: '{key}' must be a number, got {_show(value)}")
    return float(value)


def bool_field(data, key, topic):
    value = data.get(key, False)
    if not isinstance(value, bool):
        raise ValueError(f"{topic}: '{key}' must be true or false, got {_show(value)}")
    return value
