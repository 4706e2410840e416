"""pose.ThreadChooser: many XNNPACK threads on idle cores, one while the cores are busy."""
from peppertrace.io.pose import ThreadChooser


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def feed(chooser, clock, seconds_for, frames):
    """Frames whose time depends on the thread count in use; returns the counts used."""
    used = []
    for _ in range(frames):
        used.append(chooser.current)
        dt = seconds_for(chooser.current)
        clock.t += dt
        chooser.observe(dt)
    return used


def test_idle_cores_keep_many_threads_after_measuring_one():
    clock = Clock()
    ch = ThreadChooser(2, window=8, clock=clock)
    used = feed(ch, clock, {2: 0.022, 1: 0.038}.get, 200)
    assert used[:8] == [2] * 8 and used[8:16] == [1] * 8  # one window each at start
    assert set(used[16:]) == {2}
    assert ch.one_s == 0.038 and ch.baseline_many == 0.022


def test_busy_cores_switch_to_one_thread_and_probes_back_off():
    clock = Clock()
    ch = ThreadChooser(2, window=8, probe_s=(5.0, 60.0), clock=clock)
    feed(ch, clock, {2: 0.022, 1: 0.038}.get, 50)
    busy = {2: 0.8, 1: 0.06}.get  # another process holds a core
    used = feed(ch, clock, busy, 3)
    assert used == [2, 2, 2] and ch.current == 1  # three slow frames are enough
    used = feed(ch, clock, busy, 2000)
    # Probes of two threads fail at their first frame, and come ever more rarely.
    slow = sum(1 for u in used if u == 2)
    assert 0 < slow <= 10
    assert ch._probe_interval == 60.0
    # Idle again: the next probe finds two threads faster and keeps them.
    clock.t += 61.0
    used = feed(ch, clock, {2: 0.022, 1: 0.038}.get, 40)
    assert used[-10:] == [2] * 10


def test_one_thread_only_never_switches():
    clock = Clock()
    ch = ThreadChooser(1, clock=clock)
    assert feed(ch, clock, lambda n: 0.5, 50) == [1] * 50 and ch.switches == 0
