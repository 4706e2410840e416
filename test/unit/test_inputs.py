"""Input handlers: key bindings, terminal key decoding, foot pedal mapping and replugging."""
import os
import queue
import threading

import pytest

from peppertrace.core.interfaces import InterfaceError
from peppertrace.io.inputs import INPUT_HANDLERS, KeyBindings, KeyboardInput, PedalInput, make_input_handlers
from peppertrace.io.inputs.keyboard import decode_keys
from peppertrace.io.inputs.pedal import EV_KEY, PedalBindings, key_code


def collector():
    got = queue.Queue()
    return got, got.put


def drain(q, n, timeout=2.0):
    return [q.get(timeout=timeout) for _ in range(n)]


def test_default_bindings_and_gui_lookup():
    kb = KeyBindings()
    assert kb.command_for("space") == "TOGGLE_RECORD"
    assert kb.command_for("D") == "TOGGLE_DEMONSTRATE"
    assert kb.command_for("esc") == "STOP_ALL"
    assert kb.command_for("x") is None
    custom = KeyBindings({"F5": "REPLAY_LAST", "q": "STOP_ALL"})
    assert custom.as_dict() == {"f5": "REPLAY_LAST", "q": "STOP_ALL"}


@pytest.mark.parametrize("bindings, message", [
    ({"ctrl-x": "STOP_ALL"}, "not a key name"),
    ({"d": "toggle record"}, "not a command"),
    ({3: "STOP_ALL"}, "not a key name"),
])
def test_bad_bindings_name_the_fix(bindings, message):
    with pytest.raises(InterfaceError, match=message):
        KeyBindings(bindings)


def test_decode_keys():
    assert decode_keys(" d\x1b\x1b[A\x1b[1;5Cr\x1bOQ\n") == [
        "space", "d", "esc", "up", "r", "f2", "enter"]


def test_keyboard_reads_a_stream_and_stops_at_end():
    got, emit = collector()
    r, w = os.pipe()
    with os.fdopen(r, "rb", buffering=0) as stream:
        handler = KeyboardInput(emit, stream=stream, poll_s=0.02)
        handler.start()
        os.write(w, b" xr\x1b")
        assert drain(got, 3) == ["TOGGLE_RECORD", "REPLAY_LAST", "STOP_ALL"]
        os.close(w)
        handler._thread.join(2.0)
        assert not handler._thread.is_alive()
        handler.stop()


class FakePedal:
    """Event source with a plug: unplugged, reads and opens fail as evdev's do (OSError)."""

    def __init__(self):
        self.events = queue.Queue()
        self.plugged = threading.Event()
        self.plugged.set()
        self.opens = 0

    def open(self, spec):
        if not self.plugged.is_set():
            raise OSError(19, "No such device")
        self.opens += 1
        self.name = f"fake {spec}"
        return self

    def read(self, timeout):
        if not self.plugged.is_set():
            raise OSError(19, "No such device")
        try:
            return [self.events.get(timeout=timeout)]
        except queue.Empty:
            return []

    def close(self):
        pass


def test_pedal_maps_presses_and_survives_replug():
    got, emit = collector()
    logs = queue.Queue()
    fake = FakePedal()
    pedal = PedalInput(emit, lambda *a: logs.put(a), device="FootSwitch", retry_s=0.02,
                       poll_s=0.02, opener=fake.open)
    pedal.start()
    try:
        assert pedal.connected.wait(2)
        a, b = key_code("KEY_A"), key_code("KEY_B")
        for event in [(EV_KEY, a, 1), (EV_KEY, a, 2), (EV_KEY, a, 0), (4, 4, 1), (EV_KEY, b, 1)]:
            fake.events.put(event)
        assert drain(got, 2) == ["TOGGLE_RECORD", "TOGGLE_DEMONSTRATE"]
        fake.plugged.clear()
        texts = [logs.get(timeout=2)[2] for _ in range(2)]
        assert "unplugged" in texts[1]
        fake.plugged.set()
        assert pedal.connected.wait(2)
        fake.events.put((EV_KEY, b, 1))
        assert drain(got, 1) == ["TOGGLE_DEMONSTRATE"]
        assert "connected again" in logs.get(timeout=2)[2]
        assert fake.opens == 2 and got.empty()
    finally:
        pedal.stop()


def test_pedal_starts_unplugged_and_says_so():
    logs = queue.Queue()
    fake = FakePedal()
    fake.plugged.clear()
    pedal = PedalInput(lambda c: None, lambda *a: logs.put(a), device="/dev/input/event9",
                       retry_s=0.02, opener=fake.open)
    pedal.start()
    try:
        level, component, text = logs.get(timeout=2)
        assert level == "WARN" and "not found" in text and "plug it in" in text
        fake.plugged.set()
        assert pedal.connected.wait(2)
    finally:
        pedal.stop()


def test_pedal_bindings_and_config_errors():
    pb = PedalBindings({"BTN_LEFT": "STOP_ALL", 30: "TOGGLE_RECORD"})
    assert pb.command_for(EV_KEY, key_code("BTN_LEFT"), 1) == "STOP_ALL"
    assert pb.command_for(EV_KEY, 30, 1) == "TOGGLE_RECORD"
    with pytest.raises(InterfaceError, match="KEY_A"):
        PedalBindings({"KEY_NOPE": "STOP_ALL"})
    with pytest.raises(InterfaceError, match="no device"):
        PedalInput(lambda c: None)


def test_registry_builds_from_config():
    assert set(INPUT_HANDLERS) == {"keyboard", "pedal"}
    handlers = make_input_handlers({"keyboard": {"bindings": {"k": "STOP_ALL"}},
                                    "pedal": {"device": "x"}}, lambda c: None)
    assert [type(h) for h in handlers] == [KeyboardInput, PedalInput]
    with pytest.raises(InterfaceError, match="keyboard, pedal"):
        make_input_handlers({"mouse": {}}, lambda c: None)
    with pytest.raises(InterfaceError, match="wrong option"):
        make_input_handlers({"keyboard": {"colour": 1}}, lambda c: None)
