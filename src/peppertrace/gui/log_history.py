"""The recorder's latched log history, merged into a log box that may already show some of it.

No Qt and no ROS here. The history (topics.log_history_topic) holds the recorder's recent
lines; the box may have received the newest of them live already, because the two
subscriptions connect at slightly different moments.
"""
import json


def parse_history(text):
    """The JSON list of log lines; ValueError naming the problem otherwise."""
    try:
        lines = json.loads(text)
    except ValueError as exc:
        raise ValueError(f"log history is not JSON ({exc}): the recorder publishes a JSON "
                         "list of lines") from None
    if not isinstance(lines, list) or not all(isinstance(x, str) for x in lines):
        raise ValueError("log history is not a list of text lines: the recorder publishes a "
                         "JSON list of lines")
    return lines


def earlier_lines(history, shown):
    """The history lines the box has not shown, oldest first, to go above `shown`.

    A line already shown arrived live, so it and everything after it in the history did too
    (one publisher, one ordered connection): keep only what comes before the first of them.
    """
    seen = set(shown)
    for i, line in enumerate(history):
        if line in seen:
            return list(history[:i])
    return list(history)
