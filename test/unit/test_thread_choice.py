"""core.thread_choice.ThreadChooser: the faster of 1 and 2 threads, by measurement."""
import random

import pytest

from peppertrace.core.thread_choice import ThreadChooser

IDLE = {1: 0.038, 2: 0.022}     # full model 1280x720 on two idle cores
BUSY = {1: 0.060, 2: 0.800}     # another process holds a core: two threads wait at every layer


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def feed(chooser, clock, seconds_for, frames, noise=0.0, rng=None):
    """Frames whose time depends on the thread count in use; returns the counts used."""
    used = []
    for _ in range(frames):
        used.append(chooser.current)
        dt = seconds_for[chooser.current] if isinstance(seconds_for, dict) else \
            seconds_for(chooser.current)
        if noise:
            dt *= 1 + rng.uniform(-noise, noise)
        clock.t += dt
        chooser.observe(dt)
    return used


def chooser(**kw):
    clock = Clock()
    return ThreadChooser((1, 2), window=10, settle=2, clock=clock, **kw), clock


def test_idle_cores_measure_both_then_keep_two_threads_without_probing_again():
    ch, clock = chooser()
    used = feed(ch, clock, IDLE, 3000, noise=0.15, rng=random.Random(1))
    assert used[:12] == [1] * 12 and used[12:24] == [2] * 12   # settle + window each
    assert set(used[24:]) == {2}
    assert ch.switches == 1 and ch.checks == 1
    assert ch.measured[1] == pytest.approx(0.038, rel=0.1)
    assert ch.measured[2] == pytest.approx(0.022, rel=0.1)


def test_busy_cores_from_the_start_cost_one_slow_frame():
    ch, clock = chooser()
    used = feed(ch, clock, BUSY, 12 + 1)
    assert used[-1] == 2 and ch.current == 1   # the first two-thread frame gave the probe up
    used = feed(ch, clock, BUSY, 500)
    assert used.count(2) <= 6, "retries of a lost probe back off"
    assert ch.kept == 1


def test_load_that_comes_moves_to_one_thread_within_a_few_frames():
    ch, clock = chooser()
    feed(ch, clock, IDLE, 200)
    used = feed(ch, clock, BUSY, 30)
    assert used[:3] == [2, 2, 2] and 2 not in used[3:]   # three slow frames are enough
    assert ch.current == 1 and ch.kept == 1


def test_load_that_goes_brings_two_threads_back():
    ch, clock = chooser()
    feed(ch, clock, IDLE, 200)
    feed(ch, clock, BUSY, 400)
    assert ch.current == 1
    # One thread gets faster when the other process ends: that drift triggers a re-check.
    used = feed(ch, clock, IDLE, 200)
    assert used[-100:] == [2] * 100


def test_a_slower_steady_machine_rechecks_and_keeps_the_winner():
    """Both counts slower by the same factor (a warmer CPU, a bigger image): a re-check
    finds two threads still faster and changes nothing."""
    ch, clock = chooser()
    feed(ch, clock, IDLE, 200)
    checks = ch.checks
    used = feed(ch, clock, {n: 1.6 * s for n, s in IDLE.items()}, 300)
    assert ch.checks == checks + 1 and ch.current == 2 and used[-200:] == [2] * 200


def test_a_count_not_clearly_faster_is_not_switched_to():
    ch, clock = chooser(margin=0.05)
    feed(ch, clock, IDLE, 100)
    # Load makes two threads as slow as one: a re-check sees one thread at most 2% faster.
    used = feed(ch, clock, {1: 0.0385, 2: 0.039}, 300)
    assert ch.checks >= 2 and used[-100:] == [2] * 100


def test_noise_alone_never_flaps():
    ch, clock = chooser()
    rng = random.Random(7)
    feed(ch, clock, {1: 0.030, 2: 0.029}, 5000, noise=0.2, rng=rng)
    assert ch.switches <= 3


def test_one_candidate_never_switches():
    clock = Clock()
    ch = ThreadChooser((1,), clock=clock)
    assert feed(ch, clock, lambda n: 0.5, 50) == [1] * 50 and ch.switches == 0
    assert not ch.measuring


def test_no_candidate_is_refused():
    with pytest.raises(ValueError, match="at least one thread"):
        ThreadChooser((0,))


def test_lost_probes_on_busy_cores_take_at_most_their_budget_of_the_time():
    ch, clock = chooser(probe_budget=0.02)
    feed(ch, clock, IDLE, 200)
    start = clock.t
    lost = 0.0
    for _ in range(20000):          # busy for a long while, one thread a little noisy
        threads = ch.current
        # One thread at 1.4x (the load when it was chosen) for 5 s, then lighter half the
        # time: each lighter spell looks like the load leaving, yet two threads stay hopeless.
        heavy = clock.t - start < 5.0 or clock.t % 1.0 > 0.5
        dt = BUSY[threads] * (1.0 if threads == 2 else 1 + 0.4 * heavy)
        clock.t += dt
        lost += dt if threads == 2 else 0.0
        ch.observe(dt)
    assert ch.checks >= 3, "still re-checked now and then"
    assert lost / (clock.t - start) <= 0.03


def test_a_slow_first_frame_after_a_switch_does_not_lose_a_faster_count():
    """The first frame at a new count runs colder: 2.8x one thread's usual frame here. Two threads are faster on every tracked
    frame after it, so they are kept."""
    ch, clock = chooser()
    switched_at = []

    def seconds(threads):
        switched_at.append(threads)
        fresh = len(switched_at) < 2 or switched_at[-2] != threads
        return IDLE[1] * 2.8 if threads == 2 and fresh else IDLE[threads]

    feed(ch, clock, seconds, 40)
    assert ch.kept == 2 and ch.current == 2
    assert ch.measured[2] == pytest.approx(IDLE[2])


def test_more_load_on_one_thread_never_probes_more_threads():
    """Kept at one thread on busy cores, the load grows: one thread gets twice as slow. More
    load never makes two threads win, so they are not probed (each probe would cost a
    hopeless frame)."""
    ch, clock = chooser()
    feed(ch, clock, IDLE, 200)
    feed(ch, clock, BUSY, 200)                  # measured: one thread kept, nothing lost
    assert ch.kept == 1
    checks = ch.checks
    used = feed(ch, clock, {1: 2 * BUSY[1], 2: 2 * BUSY[2]}, 2000)
    assert 2 not in used and ch.checks == checks


def test_two_threads_getting_faster_never_probe_one():
    ch, clock = chooser()
    feed(ch, clock, IDLE, 200)
    checks = ch.checks
    used = feed(ch, clock, {1: 0.5 * IDLE[1], 2: 0.5 * IDLE[2]}, 2000)
    assert 1 not in used and ch.checks == checks


def test_a_probe_clearly_slower_three_frames_in_a_row_ends_as_measured():
    """Busy cores where two threads are 1.8x one thread's time: not hopeless (2.5x) on any
    frame, but three in a row over 1.5x cannot win the median. The probe ends after three
    frames, counts as a measurement (no retry without a drift) and its frames are charged
    to the probe budget."""
    ch, clock = chooser(probe_budget=0.02)
    slow = {1: 0.050, 2: 0.090}
    used = feed(ch, clock, slow, 12 + 3)
    assert used[12:] == [2, 2, 2] and ch.current == 1 and ch.kept == 1
    assert ch.measured[2] == pytest.approx(0.090) and not ch.measuring
    used = feed(ch, clock, slow, 3000)
    assert 2 not in used and ch.checks == 1


def test_a_probe_with_one_slow_frame_goes_on():
    """One frame over 1.5x (a time slice lost) among faster ones does not end the probe."""
    ch, clock = chooser()
    times = iter([0.038] * 12 + [0.080, 0.022, 0.080] + [0.022] * 40)
    used = feed(ch, clock, lambda n: next(times), 50)
    assert ch.kept == 2 and used[-10:] == [2] * 10
