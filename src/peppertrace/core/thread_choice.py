"""Which inference thread count is fastest right now, decided by measuring each.

XNNPACK (MediaPipe's CPU inference) splits every layer over its threads and waits for the
slowest: two threads on two idle cores take the full model at 1280x720 from ~38 ms to ~22 ms,
but when other processes hold the cores each layer waits for a time slice and a two-thread
frame can take far longer than a one-thread one. Which count wins depends on what else the
machine runs at the moment, so it is measured, never guessed from the load:

- measure: each candidate count runs ``window`` frames, one thread first (the first
  ``settle`` after a switch are left out: they run colder); the median frame time of each
  is compared and the fastest is kept (another count only when it is faster by more than
  ``margin``);
- steady: the kept count runs on; when the median of its latest ``window`` frames has
  drifted from the median it was chosen with by more than ``drift``, or three frames in a
  row take over ``give_up`` times it, the counts that could now win are measured again:
  fewer threads when it got slower (load came), more when it got faster (load went); more
  load never makes more threads win. A steady machine is never probed, so the steady state
  pays nothing;
- a probe of another count gives up at its first frame slower than ``give_up`` times the
  best median so far (twice that for the ``settle`` frames), so a hopeless probe on busy
  cores costs one frame; three frames in a row slower than ``slower`` times it end the
  probe as measured (it cannot win the median). A probe that gave up is tried again later without a drift (one
  spike must not rule a count out for good); checks that change nothing come ever more
  rarely (``recheck_s``: the first and the longest gap), and never so often that lost
  probes (all their frames) take more than ``probe_budget`` of the time (one hopeless
  two-thread frame on busy cores can take a second: 30 frames dropped).

Nothing here times anything: the caller reports each frame's seconds (``observe``) and
switches to ``current`` when it changes. Pure logic, tested with synthetic timings.
"""
import time
from statistics import median


class ThreadChooser:
    def __init__(self, candidates=(1, 2), window=10, settle=2, drift=0.3, give_up=2.5,
                 margin=0.03, slower=1.5, recheck_s=(2.0, 60.0), probe_budget=0.02,
                 clock=time.monotonic):
        self.candidates = tuple(sorted({int(n) for n in candidates if int(n) >= 1}))
        if not self.candidates:
            raise ValueError("ThreadChooser needs at least one thread count >= 1")
        self.window, self.settle = int(window), int(settle)
        self.drift, self.give_up, self.margin, self.slower = drift, give_up, margin, slower
        self._probe_s = 0.0          # seconds of the running probe's frames so far
        self._slow = []              # its latest frames in a row over ``slower`` times the best
        self._gap_min, self._gap_max = recheck_s
        self._gap = self._gap_min
        self.probe_budget = probe_budget
        self._clock = clock
        self._next_check = 0.0
        self.measured = {}           # count -> median seconds in the latest measurement
        self.baseline = None         # the kept count's median when it was chosen
        self.kept = None             # the count chosen by the latest measurement
        self.switches = 0
        self.checks = 0              # measurements of the candidates, the first included
        self._times = []
        self._skip = self.settle
        self._retry = False          # a probe gave up: try it again after the gap
        # One thread first: its time is predictable on any load, so a probe of more threads
        # has something to give up against.
        self.current = self.candidates[0]
        self._queue = list(reversed(self.candidates[1:]))   # counts still to measure
        self.measuring = len(self.candidates) > 1
        if self.measuring:
            self.checks = 1

    def observe(self, seconds):
        """One frame's inference time at ``current`` threads -> the count for the next."""
        if len(self.candidates) == 1:
            return self.current
        # The frames right after a switch run colder: they give up only when far slower
        # still, or one slow first frame would lose a count that is faster on the rest.
        give_up = self.give_up * (2.0 if self._skip > 0 else 1.0)
        probing = self.measuring and self.measured
        if probing:
            best = min(self.measured.values())
            self._probe_s += seconds
            self._slow = self._slow + [seconds] if seconds > self.slower * best else []
            if seconds > give_up * best:   # hopeless: stop at once (the whole probe charged)
                return self._decide(lost=self.current, cost=self._probe_s)
            if len(self._slow) >= 3:
                # Clearly slower three frames in a row: it cannot win the median, and each
                # more frame costs. Measured, not lost to a spike: no retry without a drift.
                self.measured[self.current] = median(self._slow)
                self._queue = []
                return self._decide(cost=self._probe_s)
        if self._skip > 0:
            self._skip -= 1
            return self.current
        self._times.append(seconds)
        del self._times[:-self.window]
        if self.measuring:
            if len(self._times) < self.window:
                return self.current
            self.measured[self.current] = median(self._times)
            return self._switch(self._queue.pop()) if self._queue else self._decide()
        # Steady: three frames in a row far too slow need no full window to be believed.
        fewer = [n for n in self.candidates if n < self.current]
        more = [n for n in self.candidates if n > self.current]
        if fewer and len(self._times) >= 3 and \
                min(self._times[-3:]) > self.give_up * self.baseline:
            return self._recheck(median(self._times[-3:]), fewer)
        if len(self._times) < self.window or self._clock() < self._next_check:
            return self.current
        med = median(self._times)
        if self._retry:
            return self._recheck(med, fewer + more)
        if med > (1 + self.drift) * self.baseline and fewer:
            return self._recheck(med, fewer)
        if med < self.baseline / (1 + self.drift) and more:
            return self._recheck(med, more)
        return self.current

    def _recheck(self, med, counts):
        self.checks += 1
        self.measured = {self.current: med}
        self._queue = sorted(counts, reverse=True)   # popped from the end: fewest first
        self.measuring = True
        return self._switch(self._queue.pop())

    def _decide(self, lost=None, cost=0.0):
        if lost is not None:
            self.measured[lost] = float("inf")
            self._queue = []
        previous = self.kept
        best = min(self.measured, key=self.measured.get)
        if previous in self.measured and best != previous and \
                self.measured[best] > (1 - self.margin) * self.measured[previous]:
            best = previous   # not clearly faster: no switch for noise
        self.measuring = False
        self._retry = lost is not None
        self.kept = best
        self.baseline = self.measured[best]
        # A check that kept the count it started from backs off; one that changed it (the
        # load really changed) allows the next one soon.
        self._gap = min(2 * self._gap, self._gap_max) if best == previous else self._gap_min
        self._gap = max(self._gap, cost / self.probe_budget)
        self._next_check = self._clock() + self._gap
        return self.current if best == self.current else self._switch(best)

    def _switch(self, threads):
        self._probe_s, self._slow = 0.0, []
        self.current = threads
        self.switches += 1
        self._skip = self.settle
        self._times = []
        return threads
