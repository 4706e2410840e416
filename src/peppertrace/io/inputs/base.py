"""The one small interface every user input device implements (spec 8.1).

An input handler polls its device in its own thread and turns what the user does into
command strings of the command grammar (core.commands) (``TOGGLE_RECORD``...), handed to `emit`.
The node turns those into statechart triggers exactly as it does for the GUI's commands,
so adding a device is one class here and one entry in `INPUT_HANDLERS`.
"""
import re
from abc import ABC, abstractmethod

from peppertrace.core.interfaces import InterfaceError

# Commands that suit a single key press; the node's grammar (core/commands.py) decides
# finally, this only catches typos in a bindings file at start.
_COMMAND = re.compile(r"^[A-Z][A-Z_]*(,[^\n]*)?$")


def check_command(command, where):
    if not isinstance(command, str) or not _COMMAND.match(command):
        raise InterfaceError(f"{where}: {command!r} is not a command: bind keys to commands "
                             "such as TOGGLE_RECORD or STOP_ALL (core.commands)")
    return command


def _quiet(level, component, text):
    pass


class InputHandler(ABC):
    """`emit(command)` sends a command; `display(level, component, text)` tells the user."""

    component = "Input"

    def __init__(self, emit, display=None):
        self.emit = emit
        self.display = display or _quiet

    @abstractmethod
    def start(self):
        """Start polling in a thread; returns at once."""

    @abstractmethod
    def stop(self):
        """Stop polling and release the device; returns within a fraction of a second."""

    def describe(self):
        """What the user can press, for the GUI and the log."""
        return ""
