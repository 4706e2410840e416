"""The command rule applied to one replay: the lead-in, the recorded commands, the slow-down.

A replay sends to the arms, the head and the hands only what `peppertrace.core.command_rule` lets through. Recorded
commands that ask for more speed than `replay.speed_fraction` allows are re-timed, and the
replay's clock waits for them: every later message (arm command or any other topic) is sent
that much later, so the recording plays slower but whole and in step with itself. What was
re-timed, refused or routed round the collision zone is told once, at the end (`summary`).

The lead-in is a minimum-jerk move from the measured pose to the recording's first pose
(clamped), through the collision zone's corner when the straight move would cut the zone,
each sample checked by the same rule at `lead_in_speed_fraction`.
"""
import math

import numpy as np

from .command_rule import CommandRule, RuleResult
from .pepper import ARM_JOINTS, HEAD_JOINTS, LEFT_ARM_JOINTS, RIGHT_ARM_JOINTS
from .trajectory import min_jerk_duration, minimum_jerk

ARMS = {"left": LEFT_ARM_JOINTS, "right": RIGHT_ARM_JOINTS}
# Every part a replay drives, each on its own controller topic: the arms, the head, the hands.
PARTS = {**ARMS, "head": HEAD_JOINTS, "left_hand": ("LHand",), "right_hand": ("RHand",)}


def lead_in_legs(q_now, q_first, rule):
    """The poses the lead-in passes: [q_now, (collision-zone corner,) q_first] as {joint: angle}.

    `q_first` is clamped by `rule`'s limits first: the lead-in ends where the replay starts.
    """
    start = dict(q_now)
    names = list(q_first)
    end = rule.clamp(dict(q_first), start)
    return [start] + rule.route(start, end, names)


def plan_lead_in(q_now, q_first, rule, rate_hz, min_duration):
    """(times, [{joint: angle}]) of the lead-in samples, about 1/rate_hz apart, last = first pose.

    Every arm (every joint of `q_first`) shares one timeline so they arrive together; each
    leg is a minimum-jerk move slow enough for `rule.speed_fraction`.
    """
    legs = lead_in_legs(q_now, q_first, rule)
    names = list(q_first)
    vmax = [rule.max_speed[n] / rule.speed_fraction for n in names]
    durations = []
    for a, b in zip(legs, legs[1:]):
        qa = [a.get(n, b[n]) for n in names]
        qb = [b[n] for n in names]
        durations.append(min_jerk_duration(qa, qb, rule.speed_fraction, max_velocity=vmax))
    total = sum(durations)
    if total < min_duration:
        durations = ([d * min_duration / total for d in durations] if total > 0 else
                     [min_duration / len(durations)] * len(durations))
    # Each leg sampled on its own, so that the corner is a sample: a straight line between
    # samples on either side of it would cut the zone again.
    times, samples, offset = [], [], 0.0
    for (a, b), d in zip(zip(legs, legs[1:]), durations):
        n = max(1, math.ceil(d * rate_hz - 1e-9))
        qa = np.array([a.get(j, b[j]) for j in names])
        qb = np.array([b[j] for j in names])
        for k in range(1, n + 1):
            q = minimum_jerk(qa, qb, d, k * d / n)
            times.append(offset + k * d / n)
            samples.append(dict(zip(names, (float(x) for x in q))))
        samples[-1] = dict(b)
        offset += d
    return np.array(times), samples


class ReplaySafety:
    """One replay's rule, clock offset and account of what the rule changed."""

    def __init__(self, speed_fraction, lead_in_speed_fraction, pose):
        self.speed_fraction = speed_fraction
        self.rule = CommandRule(speed_fraction)
        self.lead_rule = CommandRule(lead_in_speed_fraction)
        self.rule.seed(pose)
        self.lead_rule.seed(pose)
        self.delay_s = 0.0
        self._pending = []          # (bag time, delay from then on)
        self.commands = 0
        self.retimed = 0
        self.waypoints = 0
        self.refused = {}           # topic -> (count, first reason)

    # --- the lead-in ---------------------------------------------------------------------
    def lead_in(self, first, rate_hz, min_duration):
        """(times, [{part: RuleResult}]) for first = {part: vector} (PARTS); all move together."""
        q_first = {}
        for arm, q in first.items():
            q_first.update(zip(PARTS[arm], (float(x) for x in q)))
        times, samples = plan_lead_in(self.lead_rule.last, q_first, self.lead_rule, rate_hz,
                                      min_duration)
        out = []
        for sample, gap in zip(samples, np.diff(np.concatenate([[0.0], times]))):
            step = {}
            for arm in first:
                joints = list(PARTS[arm])
                step[arm] = self.lead_rule.apply(joints, [([sample[j] for j in joints], gap)])
            out.append(step)
        # The replay's speed counts from where the lead-in left the arms.
        self.rule.seed(self.lead_rule.last)
        return times, out

    # --- the recorded commands -----------------------------------------------------------
    def delay_at(self, t):
        """Seconds the message at bag time `t` waits beyond its recorded time."""
        while self._pending and self._pending[0][0] < t:
            self.delay_s = max(self.delay_s, self._pending.pop(0)[1])
        return self.delay_s

    def command(self, topic, names, points, t, joints=ARM_JOINTS):
        """RuleResult for one recorded message (bag time t) on `topic` naming `names`."""
        self.commands += 1
        extra = [n for n in names if n not in joints]
        if extra:
            res = RuleResult(refused=True, reason=f"joints {', '.join(map(str, extra[:5]))} "
                             f"do not belong on {topic}: refused, nothing sent")
        else:
            res = self.rule.apply(names, points)
        if res.refused:
            count, reason = self.refused.get(topic, (0, res.reason))
            self.refused[topic] = (count + 1, reason)
            return res
        if res.retimed:
            self.retimed += 1
        self.waypoints += res.waypoints
        if res.added_s > 0:
            self._pending.append((t, self.delay_at(t) + res.added_s))
        return res

    def summary(self, duration_s):
        """One line for the log about what the rule changed, or None when nothing."""
        parts = []
        delay = max([self.delay_s] + [d for _, d in self._pending])
        if self.retimed:
            longer = f" (+{100 * delay / duration_s:.0f} %)" if duration_s > 0 else ""
            parts.append(f"{self.retimed} of {self.commands} robot commands asked for more than "
                         f"{self.speed_fraction:g} of Pepper's maximum speed (replay."
                         f"speed_fraction) and were slowed: the replay played {delay:.2f} s "
                         f"slower{longer}")
        if self.waypoints:
            parts.append(f"{self.waypoints} move(s) went through a waypoint (round the elbow "
                         "collision zone, or where the head pitch range bends)")
        for topic, (count, reason) in sorted(self.refused.items()):
            parts.append(f"{count} command(s) on {topic} refused (first: {reason})")
        return "; ".join(parts) + "." if parts else None
