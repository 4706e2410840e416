"""Filters on joint vectors (the ten arm joints; head and hands in a second instance), chosen by
name at run time.

Every filter is called as ``f(vector10, t) -> vector10`` (t in seconds) and has
``reset(start_vector)`` and ``ready`` (False while it is still filling its window; it then
passes its input through, and says so once through `logging` and its `notice` attribute).
Parameters come from config keys ``filter.<name>.<param>``; each class documents its
defaults in ``DEFAULTS``. Adding a filter is one class here and one entry in FILTERS.

No filter turns finite input into NaN, and a non-finite input never enters a filter's state:
its bad joints hold the last output (before any output it is returned as it is, and the
safety stage refuses it).
"""
import logging
import math
from collections import deque

import numpy as np
from scipy import signal

LOG = logging.getLogger(__name__)
_isfinite = math.isfinite
N_JOINTS = 10


class Filter:
    """Base: subclasses implement `_step(x, t)` and `_reset(x)`; inputs are float arrays."""

    name = "base"
    DEFAULTS = {}

    def __init__(self, rate_hz=30.0, size=N_JOINTS, **params):
        unknown = set(params) - set(self.DEFAULTS)
        if unknown:
            raise ValueError(f"filter '{self.name}' has no parameter(s) {sorted(unknown)}: "
                             f"its parameters are {sorted(self.DEFAULTS)} "
                             f"(config keys filter.{self.name}.<param>)")
        self.params = {**self.DEFAULTS, **params}
        for key, value in self.params.items():
            if not (isinstance(value, (int, float)) and math.isfinite(value)) or value < 0:
                raise ValueError(f"filter.{self.name}.{key} = {value!r}: expected a finite "
                                 "number >= 0")
        if not (isinstance(rate_hz, (int, float)) and math.isfinite(rate_hz) and rate_hz > 0):
            raise ValueError(f"frame rate {rate_hz!r} Hz: expected a positive number")
        self.rate_hz = float(rate_hz)
        if not (isinstance(size, int) and size > 0):
            raise ValueError(f"filter vector size {size!r}: expected a positive integer")
        self.size = size
        self.notice = None
        self._noticed = False
        self.last = None
        self._started = False

    @property
    def ready(self):
        return True

    def reset(self, start_vector=None):
        """Forget the past; with `start_vector`, continue from it as if it had been the output."""
        self._noticed = False
        self.notice = None
        x = None if start_vector is None else np.array(start_vector, dtype=float)
        if x is not None and not np.all(np.isfinite(x)):
            x = None
        self.last = x
        self._started = x is not None
        self._reset(x)

    def __call__(self, vector, t):
        x = np.array(vector, dtype=float)
        if x.shape != (self.size,):
            raise ValueError(f"filter input has shape {x.shape}: expected ({self.size},)")
        # A list test: for one short vector it costs a third of np.isfinite(x).any().
        if not all(map(_isfinite, x.tolist())):
            bad = ~np.isfinite(x)
            # Never into the state. Joints with an output so far hold it; without one the
            # input goes back as it is, for the safety stage to refuse.
            if self.last is not None:
                x[bad] = self.last[bad]
                self.last = x
            return x
        if not self._started:
            self._started = True
            self._start(x)
        y = self._step(x, float(t))
        if not self.ready:
            if not self._noticed:
                self._noticed = True
                self.notice = (f"filter '{self.name}' is filling its window: passing the "
                               "input through until it is full")
                LOG.info(self.notice)
            y = x
        self.last = y
        return y

    def _reset(self, x):
        pass

    def _start(self, x):
        """First input after a reset without a start vector."""
        self._reset(x)

    def _step(self, x, t):
        return x


class NoFilter(Filter):
    """Passes the input through."""

    name = "none"


class MeanFilter(Filter):
    """Moving average over the last `window` frames (the original PepperTrace's default)."""

    name = "mean"
    DEFAULTS = {"window": 5}

    def __init__(self, rate_hz=30.0, size=N_JOINTS, **params):
        super().__init__(rate_hz, size, **params)
        self.window = max(1, int(self.params["window"]))
        self._buf = deque(maxlen=self.window)
        self._sum = np.zeros(self.size)

    @property
    def ready(self):
        return len(self._buf) >= self.window

    def _reset(self, x):
        self._buf.clear()
        self._sum = np.zeros(self.size)
        if x is not None:
            # Continuing from an output: a full window of it, so the mean starts there.
            for _ in range(self.window):
                self._buf.append(x)
            self._sum = x * self.window

    def _start(self, x):
        self._reset(None)  # a cold start fills the window from real frames

    def _step(self, x, t):
        if len(self._buf) == self.window:
            self._sum = self._sum - self._buf[0]
        self._buf.append(x)
        self._sum = self._sum + x
        self._steps = getattr(self, "_steps", 0) + 1
        if self._steps % 1000 == 0:
            # A running sum drifts by rounding over hours: re-sum now and then.
            self._sum = np.sum(self._buf, axis=0)
        return self._sum / len(self._buf)


class ButterworthFilter(Filter):
    """Causal low-pass Butterworth per joint, designed from `cutoff_hz` and the frame rate.

    The design uses `rate_hz`, the rate frames really arrive at (a filter designed for one rate
    and run at another cuts elsewhere, FACTS.md section 2). Its state starts at steady state
    on the first input (or the start vector), so there is no start-up transient.
    """

    name = "butterworth"
    DEFAULTS = {"cutoff_hz": 2.0, "order": 2}

    def __init__(self, rate_hz=30.0, size=N_JOINTS, **params):
        super().__init__(rate_hz, size, **params)
        cutoff = float(self.params["cutoff_hz"])
        order = int(self.params["order"])
        nyquist = self.rate_hz / 2.0
        if not 0 < cutoff < nyquist:
            raise ValueError(f"filter.butterworth.cutoff_hz = {cutoff}: must be between 0 and "
                             f"half the frame rate ({nyquist:g} Hz)")
        if order < 1:
            raise ValueError(f"filter.butterworth.order = {order}: must be at least 1")
        self.sos = signal.butter(order, cutoff, btype="low", fs=self.rate_hz, output="sos")
        self._zi_unit = signal.sosfilt_zi(self.sos)  # (sections, 2) for a unit step
        self._zi = None

    def _reset(self, x):
        self._zi = None if x is None else self._zi_unit[:, :, None] * x[None, None, :]

    def _step(self, x, t):
        # Transposed direct form II per second-order section, as scipy.signal.sosfilt, but
        # without its per-call overhead (this runs once a frame on a 10-vector).
        if self._zi is None:
            self._reset(x)
        zi = self._zi
        y = x
        for k, (b0, b1, b2, _, a1, a2) in enumerate(self.sos):
            z0, z1 = zi[k, 0], zi[k, 1]
            out = b0 * y + z0
            zi[k, 0] = b1 * y - a1 * out + z1
            zi[k, 1] = b2 * y - a2 * out
            y = out
        return y


class BiologicalFilter(Filter):
    """Minimum-jerk motion toward each new target over `duration_s` (FACTS.md section 2).

    Each new input becomes the target of a fresh minimum-jerk segment that starts from the
    current output with its current velocity and acceleration (a quintic with matched start
    state), so the output stays continuous in position, velocity and acceleration.
    """

    name = "biological"
    DEFAULTS = {"duration_s": 0.3}

    def __init__(self, rate_hz=30.0, size=N_JOINTS, **params):
        super().__init__(rate_hz, size, **params)
        self.duration = float(self.params["duration_s"])
        if self.duration <= 0:
            raise ValueError("filter.biological.duration_s must be > 0 (seconds)")
        self._seg = None

    def _reset(self, x):
        self._seg = None if x is None else (None, x, None)

    def _state(self, t):
        """Position, velocity, acceleration of the current segment at time t."""
        t0, p1, coef = self._seg
        if t0 is None:
            z = np.zeros(self.size)
            return p1, z, z
        tau = t - t0
        if tau >= self.duration:
            z = np.zeros(self.size)
            return p1, z, z
        tau = max(tau, 0.0)
        c0, c1, c2, c3, c4, c5 = coef
        p = c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5))))
        v = c1 + tau * (2.0 * c2 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5)))
        a = 2.0 * c2 + tau * (6.0 * c3 + tau * (12.0 * c4 + 20.0 * c5 * tau))
        return p, v, a

    def _step(self, x, t):
        if self._seg is None:
            self._reset(x)
        p, v, a = self._state(t)
        # Quintic from (p, v, a) to x at rest after `duration` (trajectory.quintic_state's
        # coefficients, computed once per segment).
        T = self.duration
        h = x - p
        c3 = (20.0 * h - 12.0 * v * T - 3.0 * a * T * T) / (2.0 * T ** 3)
        c4 = (-30.0 * h + 16.0 * v * T + 3.0 * a * T * T) / (2.0 * T ** 4)
        c5 = (12.0 * h - 6.0 * v * T - a * T * T) / (2.0 * T ** 5)
        self._seg = (t, x, (p, v, 0.5 * a, c3, c4, c5))
        return p


class OneEuroFilter(Filter):
    """One Euro filter (Casiez, Roussel, Vogel, CHI 2012), per joint.

    Cutoff = `min_cutoff_hz` + `beta` * |speed| (rad/s, itself low-passed at `d_cutoff_hz`):
    low jitter when still, low lag when moving. The time step comes from `t`.
    """

    name = "one_euro"
    DEFAULTS = {"min_cutoff_hz": 1.0, "beta": 0.5, "d_cutoff_hz": 1.0}

    def __init__(self, rate_hz=30.0, size=N_JOINTS, **params):
        super().__init__(rate_hz, size, **params)
        self.min_cutoff = float(self.params["min_cutoff_hz"])
        self.beta = float(self.params["beta"])
        self.d_cutoff = float(self.params["d_cutoff_hz"])
        if self.min_cutoff <= 0 or self.d_cutoff <= 0:
            raise ValueError("filter.one_euro.min_cutoff_hz and d_cutoff_hz must be > 0")
        self._x = None
        self._dx = None
        self._t = None

    def _reset(self, x):
        self._x = x
        self._dx = np.zeros(self.size)
        self._t = None

    def _step(self, x, t):
        if self._x is None:
            self._reset(x)
        if self._t is None or not t > self._t:
            # First sample, or time did not advance: assume the nominal frame period.
            dt = 1.0 / self.rate_hz
        else:
            dt = t - self._t
        self._t = t
        # alpha = 1 / (1 + tau / dt) with tau = 1 / (2 pi cutoff), written as w / (1 + w).
        k = 2.0 * math.pi * dt
        delta = x - self._x
        wd = k * self.d_cutoff
        self._dx = self._dx + (wd / (1.0 + wd)) * (delta / dt - self._dx)
        w = k * (self.min_cutoff + self.beta * np.abs(self._dx))
        self._x = self._x + (w / (1.0 + w)) * delta
        return self._x


FILTERS = {cls.name: cls for cls in (NoFilter, MeanFilter, ButterworthFilter, BiologicalFilter,
                                     OneEuroFilter)}


def filter_names():
    return tuple(FILTERS)


def _check_name(name):
    if name not in FILTERS:
        raise ValueError(f"unknown filter {name!r}: choose one of {', '.join(FILTERS)}")


def make_filter(name, rate_hz=30.0, size=N_JOINTS, **params):
    """A new filter by registry name for vectors of `size` joints, with parameters over its
    DEFAULTS."""
    _check_name(name)
    return FILTERS[name](rate_hz, size, **params)


def defaults():
    """Config key -> default for every filter parameter (``filter.<name>.<param>``)."""
    return {f"filter.{n}.{k}": v for n, cls in FILTERS.items() for k, v in cls.DEFAULTS.items()}


class SwitchableFilter:
    """The filter in use, switchable at run time without a jump in the output.

    `params` maps filter names to their parameter dicts (missing ones use DEFAULTS).
    """

    def __init__(self, name="mean", rate_hz=30.0, params=None, size=N_JOINTS):
        self.rate_hz = rate_hz
        self.size = size
        self.params = dict(params or {})
        self.last = None
        self.filter = None
        self.set_filter(name)

    @property
    def name(self):
        return self.filter.name

    @property
    def ready(self):
        return self.filter.ready

    @property
    def notice(self):
        return self.filter.notice

    def set_filter(self, name, **params):
        """Switch to filter `name`; it starts from the last output, so nothing jumps."""
        _check_name(name)
        merged = {**self.params.get(name, {}), **params}
        new = make_filter(name, self.rate_hz, self.size, **merged)
        new.reset(self.last)
        self.filter = new
        return new

    def reset(self, start_vector=None):
        self.last = None if start_vector is None else np.array(start_vector, dtype=float)
        self.filter.reset(self.last)

    def __call__(self, vector, t):
        y = self.filter(vector, t)
        if all(map(_isfinite, np.ravel(y).tolist())):
            self.last = y
        return y
