"""A JSON file with what the window shows (status line, which buttons are enabled, the log box),
for a test or a person to check a running GUI from outside (demonstration_gui ~report).

Written only when it changes, through a temporary file, so a reader never sees half of it.
"""
import json
import os

from PyQt5.QtCore import QTimer


def window_report(window):
    buttons = {name: widget.isEnabled() for name, widget in sorted(vars(window).items())
               if name.endswith("_button") and hasattr(widget, "isEnabled")}
    return {"status": window.statusBar().currentMessage(),
            "state_received": window.state.received,
            "buttons": buttons,
            "log": window.log_view.lines()}


def write_reports(window, path, interval_ms=250):
    """Rewrite `path` whenever the report changes; returns the timer."""
    last = {"text": None}

    def write():
        text = json.dumps(window_report(window), indent=1)
        if text == last["text"]:
            return
        tmp = f"{path}.tmp"
        try:
            with open(tmp, "w", encoding="utf-8") as f:
                f.write(text)
            os.replace(tmp, path)
        except OSError as exc:
            timer.stop()
            window.log_local("WARN", f"[GUI] cannot write the report {path} "
                                     f"({exc.strerror}): choose a writable ~report path")
            return
        last["text"] = text
    timer = QTimer(window)
    timer.timeout.connect(write)
    timer.start(interval_ms)
    return timer
