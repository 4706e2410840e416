"""User input handlers (spec 8.1): each turns a device's input into command strings (core.commands).

`INPUT_HANDLERS` maps a config name to the class; `make_input_handlers` builds the ones a
config enables, e.g. ``{"keyboard": {}, "pedal": {"device": "PCsensor FootSwitch"}}``.
"""
from peppertrace.core.interfaces import InterfaceError
from peppertrace.io.inputs.base import InputHandler
from peppertrace.io.inputs.keyboard import KeyBindings, KeyboardInput
from peppertrace.io.inputs.pedal import PedalInput

INPUT_HANDLERS = {
    "keyboard": KeyboardInput,
    "pedal": PedalInput,
}


def make_input_handlers(config, emit, display=None):
    """`config`: {handler name: {its keyword arguments}}; returns the handlers, not started."""
    handlers = []
    for name, options in (config or {}).items():
        if name not in INPUT_HANDLERS:
            raise InterfaceError(f"unknown input {name!r}: use one of {', '.join(INPUT_HANDLERS)}")
        try:
            handlers.append(INPUT_HANDLERS[name](emit, display, **(options or {})))
        except TypeError as e:
            raise InterfaceError(f"input {name!r} has a wrong option ({e}): see "
                                 f"peppertrace.io.inputs.{name} for its options") from None
    return handlers


__all__ = ["INPUT_HANDLERS", "InputHandler", "KeyBindings", "KeyboardInput", "PedalInput",
           "make_input_handlers"]
