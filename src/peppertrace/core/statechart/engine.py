"""Run a checked statechart on one thread, refusing what the chart does not allow.

transitions' machine is the rulebook and the model holds the behaviour (the pattern of
transitions' own docs). This class is the one door to the machine: `fire()` from the owner
thread, `post()` from any thread (ROS callbacks, child-process watchers), `drain()` in the
owner's loop. A trigger the chart does not allow never raises: it is refused with a message
naming the state and what to do first, and the state does not change. Nor does a guard or an
action that fails in a way nobody foresaw: any exception becomes a refusal naming the command
and the reason, because commands arrive from anyone on the ROS network and the node that runs
the chart must outlive every one of them.
"""
import collections
import logging
import queue

from transitions import MachineError

from .loader import SEPARATOR, build_machine

log = logging.getLogger(__name__)


def _reason(exc):
    text = str(exc) or "no details"
    text = text if len(text) <= 300 else text[:297] + "..."
    return f"{type(exc).__name__}: {text}"


def describe_command(command, kwargs):
    """`DELETE_DEMO,<name>` as the user sent it, shortened, for a refusal message."""
    args = ",".join(str(v) for v in kwargs.values() if v is not None)
    shown = command + ("," + args if args else "")
    shown = "".join(c if c.isprintable() else "?" for c in shown)
    return shown if len(shown) <= 100 else shown[:97] + "..."


class Statechart:
    def __init__(self, chart, model, refuse=None, trace_length=1000):
        """`refuse(text)` receives each refusal message (default: log a warning)."""
        self.chart = chart
        self.model = model
        self._refuse = refuse or (lambda text: log.warning(text))
        self._posted = queue.Queue()
        self._root = chart.initial + SEPARATOR
        self.trace = collections.deque(maxlen=trace_length)
        self.machine = build_machine(chart, model)
        for name in chart.state_names:
            state = self.machine.get_state(name)
            state.add_callback("enter", lambda *a, _n=name, **k: self.trace.append(("enter", _n)))
            state.add_callback("exit", lambda *a, _n=name, **k: self.trace.append(("exit", _n)))
        self._by_trigger = collections.defaultdict(list)
        for t in chart.transitions:
            self._by_trigger[t.trigger].append(t)

    # --- state ---------------------------------------------------------------------------
    def active(self):
        """Full names of the active leaf states, one per parallel region."""
        state = self.model.state
        return list(state) if isinstance(state, (list, tuple)) else [state]

    def short(self, full):
        return full[len(self._root):] if full.startswith(self._root) else full

    def is_in(self, short_name):
        """True when `short_name` (e.g. 'Robot_Connected') or one of its substates is active."""
        full = self._root + short_name if not short_name.startswith(self._root) else short_name
        return any(a == full or a.startswith(full + SEPARATOR) for a in self.active())

    def snapshot(self):
        allowed = {}
        for t in self.chart.user_triggers():
            try:
                allowed[self.chart.triggers[t]["command"]] = self.why_not(t)
            except Exception as exc:  # noqa: BLE001 -- a failing guard must not stop the loop
                allowed[self.chart.triggers[t]["command"]] = f"cannot tell now ({_reason(exc)})"
        return {"states": [self.short(a) for a in self.active()], "allowed": allowed}

    # --- triggers ------------------------------------------------------------------------
    def _candidates(self, trigger):
        active = self.active()

        def applies(source):
            return any(a == source or a.startswith(source + SEPARATOR) for a in active)

        return [t for t in self._by_trigger.get(trigger, ()) if any(applies(s) for s in t.sources)]

    def _guards_pass(self, transition, kwargs):
        self.model.refusal = None
        for name in transition.conditions:
            if not getattr(self.model, name)(**kwargs):
                return False
        for name in transition.unless:
            if getattr(self.model, name)(**kwargs):
                return False
        return True

    def why_not(self, trigger, _probe=True, **kwargs):
        """None when `trigger` would be taken now, else the reason it would be refused.

        Without the trigger's arguments (for the GUI's "allowed" map) guards are asked with
        ``probe=True``, so a guard that needs them answers for what it can know now.
        """
        spec = self.chart.triggers.get(trigger, {})
        candidates = self._candidates(trigger)
        label = spec.get("label", trigger.replace("_", " "))
        if not candidates:
            return self._refusal_text(trigger, label)
        reasons = []
        for t in candidates:
            if self._guards_pass(t, {"probe": True} if _probe and not kwargs else kwargs):
                return None
            reasons.append(self.model.refusal)
        reason = next((r for r in reasons if r), None)
        return f"cannot {label}: {reason or 'not allowed now'}"

    def _refusal_text(self, trigger, label):
        spec = self.chart.triggers.get(trigger, {})
        hints = spec.get("hints") or {}
        active = [self.short(a) for a in self.active()]
        best = None
        for key, text in hints.items():
            for a in active:
                if (a == key or a.startswith(key + SEPARATOR) or key == self.chart.initial) and \
                        (best is None or len(key) > len(best[0])):
                    best = (key, text, a)
        sources = sorted({self.short(s) for t in self._by_trigger.get(trigger, ()) for s in t.sources})
        if best and best[0] == self.chart.initial:
            return f"cannot {label}: {best[1]}"
        if best:
            where = best[2].split(SEPARATOR, 1)[-1].replace(SEPARATOR, " ")
            return f"cannot {label} while {where}: {best[1]}"
        where = ", ".join(a.split(SEPARATOR, 1)[-1].replace(SEPARATOR, " ") for a in active)
        return f"cannot {label} while {where}: possible only in {', '.join(sources)}"

    def fire(self, trigger, **kwargs):
        """Take `trigger` now (owner thread). Returns True if the machine moved or acted.

        Never raises an Exception: whatever goes wrong is refused (see the module docstring).
        """
        try:
            return self._fire(trigger, **kwargs)
        except Exception as exc:  # noqa: BLE001 -- the one place every failure is caught
            log.debug("trigger %s failed", trigger, exc_info=True)
            spec = self.chart.triggers.get(trigger) or {}
            # An action may have failed half-way: say so rather than claim nothing happened.
            self._refuse(f"{describe_command(spec.get('command') or trigger, kwargs)} failed "
                         f"({_reason(exc)}): it may be partly done; the state shown is the "
                         "recorder's real one")
            return False

    def _fire(self, trigger, **kwargs):
        spec = self.chart.triggers.get(trigger)
        if spec is None:
            self._refuse(f"unknown trigger '{trigger}'")
            return False
        user = bool(spec.get("command"))
        if not self._candidates(trigger):
            if user:
                self._refuse(self._refusal_text(trigger, spec.get("label", trigger)))
            else:
                log.debug("event %s ignored in %s", trigger, self.active())
            return False
        # A queued machine reports success even when every guard said no, so the guards are
        # asked here first (they are queries) and a refusal never reaches the machine.
        reason = self.why_not(trigger, _probe=False, **kwargs)
        if reason is not None:
            if user:
                self._refuse(reason)
            else:
                log.debug("event %s not taken: %s", trigger, reason)
            return False
        try:
            self.model.trigger(trigger, **kwargs)
        except MachineError as exc:
            # The chart and our candidate search disagree: report, never raise to the caller.
            self._refuse(f"cannot {spec.get('label', trigger)} now: {exc}")
            return False
        return True

    def post(self, trigger, **kwargs):
        """Queue a trigger from any thread; `drain()` takes it on the owner thread."""
        self._posted.put((trigger, kwargs))

    def drain(self, timeout=None):
        """Fire everything posted so far; with `timeout`, wait that long for the first one."""
        fired = 0
        try:
            item = self._posted.get(timeout=timeout) if timeout else self._posted.get_nowait()
        except queue.Empty:
            return 0
        while True:
            self.fire(item[0], **item[1])
            fired += 1
            try:
                item = self._posted.get_nowait()
            except queue.Empty:
                return fired
