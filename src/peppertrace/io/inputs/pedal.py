"""USB foot pedal input (python-evdev): a HID keyboard or generic input device.

The device is named in config by its name (as `evtest` shows it) or by its
/dev/input/eventN path. Unplugging is expected during a session: the handler says so,
keeps looking for the device every `retry_s` and carries on when it is back. Where events
come from is injectable (`opener`), so the mapping and the replug logic test without a
kernel input device.
"""
import os
import select
import threading
from types import MappingProxyType

from peppertrace.core.interfaces import InterfaceError
from peppertrace.io.inputs.base import InputHandler, check_command

EV_KEY = 1          # linux/input-event-codes.h
KEY_DOWN = 1        # 0 is release, 2 is auto-repeat: a held pedal acts once

# Common foot pedals (PCsensor, iKKEGOL) send letters; two pedals, two toggles.
DEFAULT_PEDAL_BINDINGS = MappingProxyType({
    "KEY_A": "TOGGLE_RECORD",
    "KEY_B": "TOGGLE_DEMONSTRATE",
})


def key_code(key):
    """`KEY_A`, `BTN_LEFT` or an integer code -> the integer code."""
    if isinstance(key, int) and not isinstance(key, bool) and 0 <= key < 0x300:
        return key
    if isinstance(key, str):
        if key.isdigit():
            return key_code(int(key))
        from evdev import ecodes
        code = ecodes.ecodes.get(key.upper())
        if code is not None and key.upper().startswith(("KEY_", "BTN_")):
            return code
    raise InterfaceError(f"pedal key {key!r} is unknown: use a name like KEY_A or BTN_LEFT "
                         "(see `evtest`) or the key's number")


class PedalBindings:
    def __init__(self, bindings=None):
        source = DEFAULT_PEDAL_BINDINGS if bindings is None else bindings
        self.names = dict(source)
        self._map = {key_code(k): check_command(c, f"pedal binding {k!r}")
                     for k, c in dict(source).items()}

    def command_for(self, event_type, code, value):
        """The command for one input event, or None (only key presses count)."""
        if event_type != EV_KEY or value != KEY_DOWN:
            return None
        return self._map.get(code)

    def describe(self):
        return ", ".join(f"{k}={c}" for k, c in self.names.items())


class EvdevSource:
    """A real input device; `read(timeout)` raises OSError once it is unplugged."""

    def __init__(self, device, grab=True):
        import evdev
        path = device if device.startswith("/") else None
        if path is None:
            for candidate in evdev.list_devices():
                try:
                    dev = evdev.InputDevice(candidate)
                except OSError:
                    continue
                if dev.name == device:
                    path = candidate
                    dev.close()
                    break
                dev.close()
        if path is None or not os.path.exists(path):
            raise LookupError(f"no input device named {device!r}")
        self.device = evdev.InputDevice(path)
        self.name, self.path = self.device.name, path
        if grab:
            # Without a grab a pedal that types 'a' also types into the focused window.
            try:
                self.device.grab()
            except OSError:
                pass

    def read(self, timeout):
        ready, _, _ = select.select([self.device.fd], [], [], timeout)
        if not ready:
            return []
        return [(e.type, e.code, e.value) for e in self.device.read()]

    def close(self):
        try:
            self.device.close()
        except OSError:
            pass


class PedalInput(InputHandler):
    component = "Foot Pedal"

    def __init__(self, emit, display=None, device=None, bindings=None, grab=True,
                 retry_s=1.0, poll_s=0.1, opener=None):
        super().__init__(emit, display)
        if not device or not isinstance(device, str):
            raise InterfaceError("the foot pedal has no device: set its `device` to the name "
                                 "`evtest` shows or to a /dev/input/eventN path")
        self.device = device
        self.bindings = bindings if isinstance(bindings, PedalBindings) else PedalBindings(bindings)
        self._opener = opener or (lambda spec: EvdevSource(spec, grab))
        self._retry_s, self._poll_s = retry_s, poll_s
        self._stop = threading.Event()
        self._thread = None
        self.connected = threading.Event()

    def describe(self):
        return self.bindings.describe()

    def start(self):
        if self._thread is None:
            self._stop.clear()
            self._thread = threading.Thread(target=self._run, name="pedal-input", daemon=True)
            self._thread.start()

    def stop(self):
        self._stop.set()
        if self._thread is not None:
            self._thread.join(1.0)
            self._thread = None

    def _run(self):
        source, was_connected, told_missing = None, False, False
        while not self._stop.is_set():
            if source is None:
                try:
                    source = self._opener(self.device)
                except (OSError, LookupError) as e:
                    if not told_missing:
                        self.display("WARN", self.component,
                                     f"foot pedal {self.device!r} not found ({e}): plug it in; "
                                     f"looking for it every {self._retry_s:g} s")
                        told_missing = True
                    self._stop.wait(self._retry_s)
                    continue
                told_missing = False
                self.connected.set()
                again = " again" if was_connected else ""
                self.display("INFO", self.component,
                             f"foot pedal connected{again}: {getattr(source, 'name', self.device)}"
                             f" ({self.describe()})")
                was_connected = True
            try:
                events = source.read(self._poll_s)
            except OSError:
                self.connected.clear()
                source.close()
                source = None
                self.display("WARN", self.component, "foot pedal unplugged: plug it back in, "
                             "it will be used again as soon as it is back")
                told_missing = True
                continue
            for event in events:
                command = self.bindings.command_for(*event)
                if command is not None:
                    self.emit(command)
        if source is not None:
            source.close()
        self.connected.clear()
