"""Keyboard input: keys of the terminal that runs the node (and, via `KeyBindings`, the GUI).

The terminal is put in cbreak mode only while it is a TTY, so Ctrl-C still stops the node,
and its settings are restored when the handler stops or the process exits.
"""
import atexit
import os
import select
import sys
import threading
from types import MappingProxyType

from peppertrace.core.interfaces import InterfaceError
from peppertrace.io.inputs.base import InputHandler, check_command

DEFAULT_KEY_BINDINGS = MappingProxyType({
    "space": "TOGGLE_RECORD",
    "d": "TOGGLE_DEMONSTRATE",
    "r": "REPLAY_LAST",
    "esc": "STOP_ALL",
})

NAMED_KEYS = {" ": "space", "\x1b": "esc", "\r": "enter", "\n": "enter", "\t": "tab",
              "\x7f": "backspace", "\x08": "backspace"}
_ARROWS = {"A": "up", "B": "down", "C": "right", "D": "left"}
KEY_NAMES = frozenset(NAMED_KEYS.values()) | frozenset(_ARROWS.values()) | {
    f"f{i}" for i in range(1, 13)}


def check_key(name):
    if not isinstance(name, str):
        raise InterfaceError(f"key {name!r} is not a key name: use one character or one of "
                             f"{', '.join(sorted(KEY_NAMES))}")
    key = name if len(name) == 1 else name.lower()
    if len(key) == 1 and key.isprintable() and key != " ":
        return key
    if key in KEY_NAMES:
        return key
    raise InterfaceError(f"key {name!r} is not a key name: use one character or one of "
                         f"{', '.join(sorted(KEY_NAMES))}")


class KeyBindings:
    """Key name -> command. Key names: one character (``d``) or ``space``, ``esc``, ``up``..."""

    def __init__(self, bindings=None):
        source = DEFAULT_KEY_BINDINGS if bindings is None else bindings
        self._map = {check_key(k): check_command(c, f"key binding {k!r}")
                     for k, c in dict(source).items()}

    def command_for(self, key):
        """The command bound to `key`, or None. Letters fall back to their lower case."""
        if key in self._map:
            return self._map[key]
        if isinstance(key, str) and len(key) == 1:
            return self._map.get(key.lower())
        return None

    def as_dict(self):
        return dict(self._map)

    def describe(self):
        return ", ".join(f"{k}={c}" for k, c in self._map.items())


def decode_keys(text):
    """Terminal input -> key names; escape sequences other than arrows are dropped."""
    keys, i = [], 0
    while i < len(text):
        ch = text[i]
        if ch == "\x1b" and i + 1 < len(text) and text[i + 1] in "[O":
            j = i + 2
            while j < len(text) and not (text[j].isalpha() or text[j] == "~"):
                j += 1
            final = text[j] if j < len(text) else ""
            if final in _ARROWS and j == i + 2:
                keys.append(_ARROWS[final])
            elif text[i + 1] == "O" and final in "PQRS" and final:
                keys.append(f"f{'PQRS'.index(final) + 1}")
            i = j + 1
            continue
        if ch in NAMED_KEYS:
            keys.append(NAMED_KEYS[ch])
        elif ch.isprintable():
            keys.append(ch)
        i += 1
    return keys


class KeyboardInput(InputHandler):
    """Reads keys from `stream` (default stdin: a TTY, a pipe, anything with a descriptor)."""

    component = "Keyboard"

    def __init__(self, emit, display=None, bindings=None, stream=None, poll_s=0.1):
        super().__init__(emit, display)
        self.bindings = bindings if isinstance(bindings, KeyBindings) else KeyBindings(bindings)
        self._stream = stream
        self._poll_s = poll_s
        self._stop = threading.Event()
        self._thread = None
        self._saved_tty = None

    def describe(self):
        return self.bindings.describe()

    def start(self):
        if self._thread is not None:
            return
        stream = sys.stdin if self._stream is None else self._stream
        try:
            fd = stream if isinstance(stream, int) else stream.fileno()
        except (AttributeError, ValueError, OSError):
            self.display("WARN", self.component, "no terminal input to read keys from: "
                         "use the GUI or another input")
            return
        self._fd = fd
        if os.isatty(fd):
            self._enter_cbreak(fd)
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name="keyboard-input", daemon=True)
        self._thread.start()
        self.display("INFO", self.component, f"keys: {self.describe()}")

    def stop(self):
        self._stop.set()
        if self._thread is not None:
            self._thread.join(1.0)
            self._thread = None
        self._restore_tty()

    def _enter_cbreak(self, fd):
        import termios
        import tty
        try:
            self._saved_tty = (fd, termios.tcgetattr(fd))
            tty.setcbreak(fd)
        except termios.error:
            self._saved_tty = None
            return
        atexit.register(self._restore_tty)

    def _restore_tty(self):
        saved, self._saved_tty = self._saved_tty, None
        if saved is not None:
            import termios
            try:
                termios.tcsetattr(saved[0], termios.TCSADRAIN, saved[1])
            except termios.error:
                pass

    def _run(self):
        while not self._stop.is_set():
            try:
                ready, _, _ = select.select([self._fd], [], [], self._poll_s)
                if not ready:
                    continue
                data = os.read(self._fd, 256)
            except (OSError, ValueError):
                return
            if not data:
                return  # end of input (e.g. stdin is /dev/null under roslaunch)
            for key in decode_keys(data.decode("utf-8", "ignore")):
                command = self.bindings.command_for(key)
                if command is not None:
                    self.emit(command)
