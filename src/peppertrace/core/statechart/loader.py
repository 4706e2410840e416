"""Load a YAML statechart, check it against its model, and build the machine.

A statechart file is data (``yaml.safe_load``) in the vocabulary of transitions'
HierarchicalMachine: states with ``children`` or ``parallel`` regions, ``initial``,
``on_enter`` / ``on_exit``, and per-state ``transitions`` whose names are relative to that
state (as transitions scopes them). On top of that vocabulary a chart declares its
``triggers``; a trigger with a ``command`` is one a user can send.

Everything is checked before transitions sees it, so a mistake fails at load with the file,
the YAML path and the name, never as a traceback from inside the library.
"""
import copy
import logging
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from transitions.extensions import HierarchicalMachine

from ..config import ConfigError, UniqueKeyLoader

SEPARATOR = "_"
STATE_KEYS = {"name", "children", "parallel", "initial", "on_enter", "on_exit", "transitions",
              "description"}
TRANSITION_KEYS = {"trigger", "source", "dest", "conditions", "unless", "before", "after",
                   "prepare"}
CALLBACK_KEYS = ("conditions", "unless", "before", "after", "prepare")
TOP_KEYS = {"name", "model", "initial", "triggers", "states"}
TRIGGER_KEYS = {"command", "label", "hints"}


class StatechartError(ValueError):
    """A statechart file that cannot be used; the message is one line: file: path: problem."""


@dataclass
class Transition:
    trigger: str
    sources: tuple   # full state names
    dest: object     # full state name, or None for an internal transition
    conditions: tuple = ()
    unless: tuple = ()
    callbacks: dict = field(default_factory=dict)


@dataclass
class Chart:
    """A checked statechart: what the machine is built from and what tools read."""
    path: Path
    name: str
    model: str
    initial: str
    triggers: dict          # trigger -> {"command", "label", "hints"}
    states: list            # the YAML's state tree, as loaded
    state_names: tuple      # every full state name, parents before children
    regions: tuple          # full names of the parallel regions, in handling order
    transitions: tuple      # Transition, full names

    def user_triggers(self):
        return [t for t, spec in self.triggers.items() if spec.get("command")]

    def command_to_trigger(self):
        return {spec["command"]: t for t, spec in self.triggers.items() if spec.get("command")}


def _as_list(value):
    if value is None:
        return []
    return list(value) if isinstance(value, (list, tuple)) else [value]


class _Checker:
    def __init__(self, path, model_cls):
        self.path = path
        self.model_cls = model_cls
        self.state_names = []
        self.regions = []
        self.transitions = []
        self.children_of = {}
        self.triggers = {}

    def fail(self, where, problem):
        raise StatechartError(f"{self.path}: {where}: {problem}")

    def callback(self, where, key, name):
        if not isinstance(name, str) or not name:
            self.fail(where, f"{key} must name a method of {self.model_cls.__name__}, got {name!r}")
        if name in self.triggers:
            # transitions binds each trigger as a model method and would skip this one.
            self.fail(where, f"{key} '{name}' is also a trigger name: rename the callback")
        if not callable(getattr(self.model_cls, name, None)):
            self.fail(where, f"{key} '{name}' is not a method of {self.model_cls.__name__}")

    def states(self, states, prefix, where):
        if not isinstance(states, list) or not states:
            self.fail(where, "expected a non-empty list of states")
        names = []
        for state in states:
            if not isinstance(state, dict) or not isinstance(state.get("name"), str):
                self.fail(where, f"each state needs a 'name', got {state!r}")
            name = state["name"]
            here = f"{where}.{name}"
            if SEPARATOR in name or not name.isidentifier():
                self.fail(here, f"state name '{name}' must be CamelCase letters and digits "
                                f"('{SEPARATOR}' separates nesting levels)")
            if name in names:
                self.fail(here, f"state '{name}' is declared twice")
            names.append(name)
            unknown = set(state) - STATE_KEYS
            if unknown:
                self.fail(here, f"unknown key(s) {sorted(unknown)}; a state has {sorted(STATE_KEYS)}")
            for key in ("on_enter", "on_exit"):
                for cb in _as_list(state.get(key)):
                    self.callback(here, key, cb)
            full = SEPARATOR.join(prefix + [name])
            self.state_names.append(full)
            if "children" in state and "parallel" in state:
                self.fail(here, "a state has either 'children' or 'parallel' regions, not both")
            kids_key = "parallel" if "parallel" in state else "children"
            kids = state.get(kids_key)
            if kids is not None:
                kid_names = self.states(kids, prefix + [name], f"{here}.{kids_key}")
                self.children_of[full] = kid_names
                if kids_key == "parallel":
                    if "initial" in state:
                        self.fail(here, "a parallel state enters all its regions; drop 'initial'")
                    self.regions.extend(f"{full}{SEPARATOR}{k}" for k in kid_names)
                elif state.get("initial") not in kid_names:
                    self.fail(here, f"initial '{state.get('initial')}' is not one of its "
                                    f"children {kid_names}")
            elif "initial" in state:
                self.fail(here, "'initial' needs 'children'")
        return names

    def resolve(self, where, key, name, scope):
        """Resolve a state name as transitions does: relative to the declaring state."""
        if not isinstance(name, str):
            self.fail(where, f"{key} must be a state name, got {name!r}")
        full = f"{scope}{SEPARATOR}{name}" if scope else name
        if full not in self.state_names:
            known = self.children_of.get(scope, [])
            self.fail(where, f"{key} '{name}' is not a state here (known: {known})")
        return full

    def state_transitions(self, states, prefix, where, triggers):
        for state in states:
            name = state["name"]
            here = f"{where}.{name}"
            full = SEPARATOR.join(prefix + [name])
            for i, t in enumerate(state.get("transitions") or []):
                tw = f"{here}.transitions[{i}]"
                if not isinstance(t, dict):
                    self.fail(tw, f"a transition is a mapping, got {t!r}")
                unknown = set(t) - TRANSITION_KEYS
                if unknown:
                    self.fail(tw, f"unknown key(s) {sorted(unknown)}; a transition has "
                                  f"{sorted(TRANSITION_KEYS)}")
                trig = t.get("trigger")
                if trig not in triggers:
                    self.fail(tw, f"trigger '{trig}' is not declared under 'triggers'")
                if "source" not in t or "dest" not in t:
                    self.fail(tw, "a transition needs 'source' and 'dest' (dest: null for internal)")
                sources = tuple(self.resolve(tw, "source", s, full) for s in _as_list(t["source"]))
                dest = None if t["dest"] is None else self.resolve(tw, "dest", t["dest"], full)
                cbs = {}
                for key in CALLBACK_KEYS:
                    names = _as_list(t.get(key))
                    for cb in names:
                        self.callback(tw, key, cb)
                    cbs[key] = tuple(names)
                self.transitions.append(Transition(trig, sources, dest, cbs.pop("conditions"),
                                                   cbs.pop("unless"), cbs))
            kids = state.get("parallel") or state.get("children")
            if kids:
                key = "parallel" if "parallel" in state else "children"
                self.state_transitions(kids, prefix + [name], f"{here}.{key}", triggers)


def _yaml_error(path, exc):
    mark = getattr(exc, "problem_mark", None)
    where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "YAML"
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    return StatechartError(f"{path}: {where}: {problem} (check the indentation and the "
                           f"':' after each key)")


def load_chart(path, model_cls):
    """Read and check a statechart file against `model_cls`; returns a Chart."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise StatechartError(f"{path}: cannot read the statechart: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise StatechartError(f"{path}: cannot read the statechart: not UTF-8 text (byte "
                              f"{exc.start}): save it as UTF-8") from None
    try:
        # safe_load's rules, plus: a key given twice (a transition silently lost) is an error.
        doc = yaml.load(text, Loader=UniqueKeyLoader)  # noqa: S506 -- a SafeLoader subclass
    except ConfigError as exc:
        raise StatechartError(f"{path}: {exc}") from None
    except yaml.YAMLError as exc:
        raise _yaml_error(path, exc) from None
    check = _Checker(path, model_cls)
    if not isinstance(doc, dict):
        check.fail("top level", "expected a mapping with 'name', 'model', 'initial', "
                                "'triggers' and 'states'")
    unknown = set(doc) - TOP_KEYS
    if unknown:
        check.fail("top level", f"unknown key(s) {sorted(unknown)}; expected {sorted(TOP_KEYS)}")
    if doc.get("model") != model_cls.__name__:
        check.fail("model", f"the chart is written for '{doc.get('model')}', "
                            f"not {model_cls.__name__}")
    triggers = doc.get("triggers")
    if not isinstance(triggers, dict) or not triggers:
        check.fail("triggers", "declare every trigger as a mapping name -> {command, label, hints}")
    for trig, spec in triggers.items():
        spec = {} if spec is None else spec
        if not isinstance(trig, str) or not trig.isidentifier() or not isinstance(spec, dict):
            check.fail(f"triggers.{trig}", "a trigger is an identifier mapped to {command, label, hints}")
        unknown = set(spec) - TRIGGER_KEYS
        if unknown:
            check.fail(f"triggers.{trig}", f"unknown key(s) {sorted(unknown)}; "
                                           f"expected {sorted(TRIGGER_KEYS)}")
        triggers[trig] = spec
    check.triggers = triggers
    check.states(doc.get("states"), [], "states")
    if doc.get("initial") not in [s["name"] for s in doc["states"]]:
        check.fail("initial", f"'{doc.get('initial')}' is not a top-level state")
    check.state_transitions(doc["states"], [], "states", triggers)
    for trig, spec in triggers.items():
        # Hints name states without the top-level state: 'Robot_Connected' for
        # 'PepperTrace_Robot_Connected'.
        for state in spec.get("hints") or {}:
            if state != doc["initial"] and f"{doc['initial']}{SEPARATOR}{state}" not in check.state_names:
                check.fail(f"triggers.{trig}.hints", f"'{state}' is not a state (names below "
                                                     f"'{doc['initial']}', joined by '{SEPARATOR}')")
    used = {t.trigger for t in check.transitions}
    unused = [t for t in triggers if t not in used]
    if unused:
        check.fail("triggers", f"declared but used by no transition: {unused}")
    return Chart(path, doc.get("name", path.stem), doc["model"], doc["initial"], triggers,
                 doc["states"], tuple(check.state_names), tuple(check.regions),
                 tuple(check.transitions))


class _SkipBindingNoise(logging.Filter):
    """A trigger handled in several regions is bound once per region; transitions warns on
    each repeat. We fire triggers by name (`model.trigger`), so the repeats are harmless."""

    def filter(self, record):
        return "Skip binding of" not in record.getMessage()


logging.getLogger("transitions.core").addFilter(_SkipBindingNoise())


def build_machine(chart, model):
    """A queued HierarchicalMachine for `model`, run from the caller's thread."""
    # Checked already; transitions raises its own errors only for what we did not foresee.
    def plain(states):
        # 'description' documents a state for people; transitions does not know the key.
        return [{k: (plain(v) if k in ("children", "parallel") else v)
                 for k, v in s.items() if k != "description"} for s in states]

    return HierarchicalMachine(
        model=model,
        states=plain(copy.deepcopy(chart.states)),
        initial=chart.initial,
        queued=True,
        auto_transitions=False,
        ignore_invalid_triggers=False,
    )
