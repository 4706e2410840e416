"""A slot that can fail without ending the window.

PyQt5 aborts the whole process when an exception leaves a slot, and the window's message
slots run on whatever anyone on the ROS network publishes. `guarded` logs the failure in the
window's log box (once per kind of failure, not at the message rate) and returns.
"""
import functools
import sys
import traceback


def report(window, slot, exc):
    """Tell the user that `slot` failed; never raises."""
    text = f"{type(exc).__name__}: {str(exc)[:300]}"
    told = window.__dict__.setdefault("_slot_failures", {})
    if told.get(slot) == text:
        return
    told[slot] = text
    try:
        window.log_local("ERROR", f"[GUI] {slot} failed ({text}); the window goes on without it")
    except Exception:  # noqa: BLE001 -- the log box itself failed: the terminal is left
        traceback.print_exc(file=sys.stderr)


def guarded(method):
    """Decorate a window method connected to a signal: exceptions are reported, not raised.

    The wrapper passes on every argument the signal sends: use it on slots whose signal
    carries exactly the method's arguments (the message signals, the redraw timer).
    """
    @functools.wraps(method)
    def wrapper(self, *args):
        try:
            return method(self, *args)
        except Exception as exc:  # noqa: BLE001 -- see the module docstring
            report(self, method.__name__, exc)
            return None
    return wrapper
