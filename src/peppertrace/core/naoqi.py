"""What PepperTrace asks of NAOqi: the calls it may use, and commands (arms, head, hands:
HeadYaw, HeadPitch, LHand, RHand by their Pepper names) as ALMotion calls.

No qi here: the NAOqi robot handler (peppertrace.ros.naoqi_robot) performs the calls these
functions describe, as ``(service, method, args)`` tuples, and the simulated Pepper's NAOqi
face (peppertrace.io.naoqi_face) serves exactly these methods.

Commands reach this module after the one safety rule (peppertrace.core.command_rule), as
one JointTrajectory's checked ``[(positions, time_from_start)]``:
- one point is streaming: ``setAngles(names, angles, fractionMaxSpeed)``, non-blocking, with
  the fraction that reaches the point at its time_from_start from where the arm is;
- several points are a timed trajectory:
  ``angleInterpolation(names, angleLists, timeLists, True)``.
"""
import math

from .pepper import ARM_JOINTS, max_velocity

# The only NAOqi methods PepperTrace calls (present in NAOqi 2.5 and 2.9); docs/robot.md
# says which are used when.
NAOQI_CALLS = {
    "ALMotion": (
        "wakeUp", "rest", "robotIsWakeUp", "setStiffnesses", "getStiffnesses", "setAngles",
        "changeAngles", "angleInterpolation", "angleInterpolationWithSpeed",
        "angleInterpolationBezier", "getAngles", "getBodyNames", "getLimits", "stopMove",
        "killAll", "setBreathEnabled", "setIdlePostureEnabled",
        "setExternalCollisionProtectionEnabled", "setCollisionProtectionEnabled"),
    "ALRobotPosture": ("goToPosture", "getPosture"),
    "ALAutonomousLife": ("getState", "setState"),
    "ALBasicAwareness": ("setEnabled", "isEnabled", "pauseAwareness", "resumeAwareness"),
}

# Below this NAOqi barely moves; a still arm needs no speed, so the floor does no harm.
MIN_FRACTION = 0.01
# angleInterpolation refuses times <= 0 and times that do not increase.
MIN_TIME_S = 0.02


def streaming_fraction(names, current, target, seconds, cap=1.0):
    """fractionMaxSpeed that brings every joint from `current` to `target` in `seconds`.

    The slowest-needed joint sets it (setAngles moves every joint at the same fraction of its
    own maximum); never above `cap`, the safety rule's speed fraction.
    """
    need = 0.0
    for name, now, goal in zip(names, current, target):
        distance = abs(float(goal) - float(now))
        if distance == 0.0:
            continue
        need = max(need, distance / (max(float(seconds), 1e-6) * max_velocity(name)))
    if not math.isfinite(need):
        need = cap
    return min(max(need, MIN_FRACTION), cap)


def motion_call(names, points, current, cap=1.0):
    """The ALMotion call for one checked trajectory, as (method, args), or None if empty.

    `points`: ``[(positions, time_from_start)]`` from the safety rule; `current`: where the
    named joints are now (the measured angles, or the last command), same order as `names`.
    """
    names = [str(n) for n in names]
    if not points or not names:
        return None
    if len(points) == 1:
        positions, seconds = points[0]
        angles = [float(a) for a in positions]
        return "setAngles", (names, angles,
                             streaming_fraction(names, current, angles, seconds, cap))
    times, last = [], 0.0
    for _, seconds in points:
        last = max(float(seconds), last + MIN_TIME_S if times else MIN_TIME_S)
        times.append(last)
    angle_lists = [[float(p[0][j]) for p in points] for j in range(len(names))]
    time_lists = [list(times) for _ in names]
    return "angleInterpolation", (names, angle_lists, time_lists, True)


def prepare_plan(cfg):
    """The prepare sequence for the naoqi config section: [(key, service, method, args)].

    `key` names what the call's answer is kept as, to restore it later (None: nothing kept).
    What is restored is read first, before any step changes it (disabling Autonomous Life
    puts Pepper to rest, for one). The order is the one docs/robot.md documents.
    """
    plan = []
    if cfg["wake_up"]:
        plan.append(("awake", "ALMotion", "robotIsWakeUp", ()))
    plan.append(("stiffness", "ALMotion", "getStiffnesses", (list(ARM_JOINTS),)))
    if cfg["autonomous_life_state"]:
        plan.append(("life", "ALAutonomousLife", "getState", ()))
    if cfg["pause_awareness"]:
        plan.append(("awareness", "ALBasicAwareness", "isEnabled", ()))
    if cfg["autonomous_life_state"]:
        plan.append((None, "ALAutonomousLife", "setState", (cfg["autonomous_life_state"],)))
    if cfg["pause_awareness"]:
        plan.append((None, "ALBasicAwareness", "pauseAwareness", ()))
    if cfg["breath_off"]:
        plan.append((None, "ALMotion", "setBreathEnabled", ("Arms", False)))
    if cfg["idle_posture_off"]:
        plan.append((None, "ALMotion", "setIdlePostureEnabled", ("Arms", False)))
    if cfg["wake_up"]:
        plan.append((None, "ALMotion", "wakeUp", ()))
    if cfg["posture"]:
        plan.append((None, "ALRobotPosture", "goToPosture",
                     (cfg["posture"], float(cfg["posture_speed"]))))
    plan.append((None, "ALMotion", "setStiffnesses",
                 (list(ARM_JOINTS), float(cfg["arm_stiffness"]))))
    return plan


def restore_plan(cfg, saved):
    """What undoes the prepare sequence, given the answers it kept: [(service, method, args)].

    Motion stops first. A robot that was not awake goes back to rest (which also removes the
    stiffness, arms safely down); one that was keeps its stiffness as it was. Breathing and
    the idle posture have no getter among NAOqi_CALLS: they are turned back on, which is how
    NAOqi runs them with Autonomous Life.
    """
    plan = [("ALMotion", "stopMove", ())]
    if cfg["wake_up"] and saved.get("awake") is False:
        plan.append(("ALMotion", "rest", ()))
    elif "stiffness" in saved:
        plan.append(("ALMotion", "setStiffnesses",
                     (list(ARM_JOINTS), [float(s) for s in saved["stiffness"]])))
    if cfg["idle_posture_off"]:
        plan.append(("ALMotion", "setIdlePostureEnabled", ("Arms", True)))
    if cfg["breath_off"]:
        plan.append(("ALMotion", "setBreathEnabled", ("Arms", True)))
    if cfg["pause_awareness"] and saved.get("awareness"):
        plan.append(("ALBasicAwareness", "resumeAwareness", ()))
    if cfg["autonomous_life_state"] and saved.get("life") not in (None,
                                                                   cfg["autonomous_life_state"]):
        plan.append(("ALAutonomousLife", "setState", (saved["life"],)))
    return plan


def uses_only_listed_calls(plan):
    """True when every (service, method, ...) of `plan` is among NAOQI_CALLS."""
    return all(step[-2] in NAOQI_CALLS.get(step[-3], ()) for step in plan)
