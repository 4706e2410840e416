"""The simulated Pepper as NAOqi shows it: ALMotion, ALRobotPosture, ALAutonomousLife and
ALBasicAwareness, backed by the simulated arm controllers (peppertrace.core.sim_controller).

Plain Python objects with NAOqi's method names and arguments; peppertrace.io.naoqi_face
serves them over a real qi session. Behaviour follows NAOqi's documentation where it matters
to a client: angles beyond the joint limits or into the elbow collision zone are clamped (and
counted), no joint moves faster than its maximum, a joint without stiffness does not move,
``setState("disabled")`` puts the robot to rest, the interpolations block until done (or until
a newer command takes their joints over). The arms, the head and the hands move (the head
pitch within the range its yaw allows, core.head_limits: the face checks the same table as
the command rule); the hip and knee answer with their rest angles and ignore commands. Every call is recorded (``SimPepper.calls``) so tests
can assert on what a client really sent.
"""
import functools
import math
import threading
import time


from peppertrace.core.command_rule import CommandRule
from peppertrace.core.naoqi import NAOQI_CALLS
from peppertrace.core.pepper import (ALL_JOINT_LIMITS, ALL_MAX_VELOCITY, ARM_JOINTS,
                                     LEFT_ARM_JOINTS, OTHER_JOINTS_AT_REST, REST_POSTURE,
                                     RIGHT_ARM_JOINTS)
from peppertrace.core.sim_controller import CONTROLLERS, JOINTS, SimController

BODY = tuple(ARM_JOINTS) + tuple(OTHER_JOINTS_AT_REST)
CHAINS = {"Body": BODY, "JointActuators": BODY, "Joints": BODY, "LArm": LEFT_ARM_JOINTS,
          "RArm": RIGHT_ARM_JOINTS, "Arms": ARM_JOINTS,
          "Head": ("HeadYaw", "HeadPitch"), "Leg": ("HipRoll", "HipPitch", "KneePitch")}
POSTURES = {"Stand": dict(REST_POSTURE), "StandInit": dict(REST_POSTURE),
            "StandZero": {n: 0.0 for n in ARM_JOINTS}}
LIFE_STATES = ("solitary", "interactive", "safeguard", "disabled")
_INDEX = {n: i for i, n in enumerate(JOINTS)}
_PART = {n: part for part, joints in CONTROLLERS.items() for n in joints}
# The one rule's clamp (limits, elbow collision, head pitch table) judges every target.
_CLAMP = CommandRule(1.0)


def _names(names):
    """NAOqi accepts a joint name, a chain name, or a list of them."""
    out = []
    for name in ([names] if isinstance(names, str) else list(names)):
        name = str(name)
        if name in CHAINS:
            out.extend(CHAINS[name])
        elif name in BODY:
            out.append(name)
        else:
            raise RuntimeError(f"ALMotion: '{name}' is not a joint or chain of Pepper")
    return out


def _per_joint(values, count, what):
    values = list(values) if isinstance(values, (list, tuple)) else [values]
    if len(values) == 1 and count > 1:
        values = values * count
    if len(values) != count:
        raise RuntimeError(f"ALMotion: {len(values)} {what} for {count} joints")
    return values


def _key_lists(values, count, what):
    """Per joint a list of keys, from NAOqi's forms: a number, a list, a list of lists."""
    if not isinstance(values, (list, tuple)):
        values = [values]
    if count == 1 and (not values or not isinstance(values[0], (list, tuple))):
        values = [values]
    return _per_joint(values, count, what)


class SimPepper:
    """The robot state behind all four services (one lock, one simulated arm)."""

    def __init__(self, awake=True, stiffness=1.0, life="solitary", awareness=True,
                 rate_hz=100.0, clock=time.monotonic):
        self.clock = clock
        self.lock = threading.RLock()
        self.ctl = SimController()
        self.awake = bool(awake)
        self.stiffness = {n: float(stiffness) for n in BODY}
        self.life = life
        self.awareness = bool(awareness)
        self.awareness_paused = False
        self.flags = {"breath": True, "idle_posture": True, "external_collision": True,
                      "collision": True}
        self.posture = "Stand"
        self.calls = []          # [(service, method, args)] in the order received
        self.refused = 0         # calls refused (bad names, NaN...)
        self.clamped = 0         # angles clamped to the limits or the collision limit
        self.ignored = 0         # joint targets dropped because the joint had no stiffness
        self._generation = {n: 0 for n in JOINTS}
        self._stop = threading.Event()
        self._period = 1.0 / rate_hz
        self._thread = threading.Thread(target=self._run, daemon=True, name="naoqi-sim")
        self._thread.start()

    def _run(self):
        while not self._stop.wait(self._period):
            with self.lock:
                self.ctl.step(self.clock())

    def close(self):
        self._stop.set()
        self._thread.join(1.0)

    def record(self, service, method, args):
        with self.lock:
            self.calls.append((service, method, args))

    def angles(self, names):
        with self.lock:
            self.ctl.step(self.clock())   # the sensors read now, not at the last tick
            pose = self.ctl.positions_dict()
        return [pose.get(n, OTHER_JOINTS_AT_REST.get(n, 0.0)) for n in names]

    def _safe_targets(self, names, angles):
        """Finite angles clamped into the limits, the collision limit and the head pitch
        table (a pair's other half as the robot holds it now); moving joints only."""
        values = [float(a) for a in angles]
        if not all(map(math.isfinite, values)):
            self.refused += 1
            raise RuntimeError("ALMotion: angles must be finite numbers")
        wanted = {n: v for n, v in zip(names, values) if n in _INDEX}
        out = _CLAMP.clamp(wanted, self.ctl.positions_dict())
        self.clamped += sum(abs(out[n] - v) > 1e-12 for n, v in wanted.items())
        return out

    def plan(self, per_joint):
        """Move joints along {name: [(t_from_now, angle)]}; returns when the last one ends."""
        now = self.clock()
        end = now
        # One arm's joints with the same key times move as one trajectory, so the controller
        # judges the collision limit on whole poses (elbow yaw and roll of the same moment).
        groups = {}
        with self.lock:
            for name, points in per_joint.items():
                if self.stiffness.get(name, 0.0) <= 0.0:
                    self.ignored += 1
                    continue
                self._generation[name] += 1
                groups.setdefault((_PART[name], tuple(t for t, _ in points)), []).append(name)
            for (_, times), names in groups.items():
                angles = [[a for _, a in per_joint[n]] for n in names]
                self.ctl.accept(names, [(t, [a[k] for a in angles]) for k, t in enumerate(times)],
                                now, start=now)
                end = max(end, now + times[-1])
        return end, {n: self._generation[n] for n in per_joint if n in self._generation}

    def wait(self, end, generations):
        """Block like NAOqi's interpolations: until done, or a newer command took a joint."""
        while self.clock() < end and not self._stop.is_set():
            with self.lock:
                if any(self._generation[n] != g for n, g in generations.items()):
                    return
            time.sleep(0.01)

    def go_to(self, pose, fraction):
        names = [n for n in JOINTS if n in pose]
        now_angles = self.angles(names)
        targets = self._safe_targets(names, [pose[n] for n in names])
        per_joint = {}
        for name, start in zip(names, now_angles):
            seconds = abs(targets[name] - start) / (max(fraction, 1e-3) * ALL_MAX_VELOCITY[name])
            per_joint[name] = [(max(seconds, 1e-3), targets[name])]
        return self.plan(per_joint)

    def hold(self):
        with self.lock:
            now = self.clock()
            for name in JOINTS:
                self._generation[name] += 1
            for part in CONTROLLERS:
                self.ctl.accept([], [], now, arm=part)

    def rest(self):
        self.wait(*self.go_to(REST_POSTURE, 0.3))
        with self.lock:
            self.awake = False
            self.stiffness.update({n: 0.0 for n in BODY})

    def report(self):
        with self.lock:
            out = dict(self.ctl.report())
            out.update(refused_calls=self.refused, clamped_angles=self.clamped,
                       ignored_without_stiffness=self.ignored, awake=self.awake,
                       life=self.life, awareness=self.awareness and not self.awareness_paused,
                       posture=self.posture, **self.flags,
                       arm_stiffness=[self.stiffness[n] for n in ARM_JOINTS])
        return out


class _Service:
    service = None

    def __init__(self, robot):
        self.robot = robot


class ALMotion(_Service):
    service = "ALMotion"

    def wakeUp(self):
        r = self.robot
        with r.lock:
            r.awake = True
            r.stiffness.update({n: 1.0 for n in BODY})
        r.wait(*r.go_to(REST_POSTURE, 0.3))

    def rest(self):
        self.robot.rest()

    def robotIsWakeUp(self):
        return self.robot.awake

    def setStiffnesses(self, names, stiffnesses):
        names = _names(names)
        values = _per_joint(stiffnesses, len(names), "stiffnesses")
        with self.robot.lock:
            for name, value in zip(names, values):
                self.robot.stiffness[name] = min(max(float(value), 0.0), 1.0)

    def getStiffnesses(self, names):
        return [self.robot.stiffness[n] for n in _names(names)]

    def setAngles(self, names, angles, fractionMaxSpeed):
        names = _names(names)
        angles = _per_joint(angles, len(names), "angles")
        fraction = min(max(float(fractionMaxSpeed), 0.0), 1.0)
        self.robot.go_to(dict(zip(names, angles)), fraction)

    def changeAngles(self, names, changes, fractionMaxSpeed):
        names = _names(names)
        changes = _per_joint(changes, len(names), "changes")
        now = self.robot.angles(names)
        self.setAngles(names, [a + float(c) for a, c in zip(now, changes)], fractionMaxSpeed)

    def angleInterpolation(self, names, angleLists, timeLists, isAbsolute):
        names = _names(names)
        angle_lists = _key_lists(angleLists, len(names), "angle lists")
        time_lists = _key_lists(timeLists, len(names), "time lists")
        now = dict(zip(names, self.robot.angles(names)))
        keys = {}
        for name, angles, times in zip(names, angle_lists, time_lists):
            angles = angles if isinstance(angles, list) else [angles]
            times = times if isinstance(times, list) else [times]
            if len(angles) != len(times):
                self.robot.refused += 1
                raise RuntimeError(f"ALMotion.angleInterpolation: {name} has {len(angles)} "
                                   f"angles for {len(times)} times")
            times = [float(t) for t in times]
            if any(not math.isfinite(t) or t <= 0 for t in times) or any(
                    b <= a for a, b in zip(times, times[1:])):
                self.robot.refused += 1
                raise RuntimeError("ALMotion.angleInterpolation: times must be positive and "
                                   "increase")
            if not isAbsolute:
                angles = [now[name] + float(a) for a in angles]
            keys[name] = (times, [float(a) for a in angles])
        self.robot.wait(*self.robot.plan(self._safe_keys(keys)))

    def _safe_keys(self, keys):
        """{name: [(t, safe angle)]}. Keys at the same times are one pose and are clamped
        together, as the arm reaches them: clamping an elbow roll key against the elbow yaw
        the arm has now, not the yaw it is given for that moment, would invent collisions."""
        times = {tuple(t) for t, _ in keys.values()}
        if len(times) == 1:
            shared = list(next(iter(times)))
            names = list(keys)
            poses = [self.robot._safe_targets(names, [keys[n][1][k] for n in names])
                     for k in range(len(shared))]
            return {n: [(t, pose[n]) for t, pose in zip(shared, poses)]
                    for n in names if all(n in pose for pose in poses)}
        per_joint = {}
        for name, (times, angles) in keys.items():
            safe = [self.robot._safe_targets([name], [a]).get(name) for a in angles]
            if None not in safe:
                per_joint[name] = list(zip(times, safe))
        return per_joint

    def angleInterpolationWithSpeed(self, names, targetAngles, maxSpeedFraction):
        names = _names(names)
        angles = _per_joint(targetAngles, len(names), "angles")
        self.robot.wait(*self.robot.go_to(dict(zip(names, angles)), float(maxSpeedFraction)))

    def angleInterpolationBezier(self, jointNames, times, controlPoints):
        # The keys' angles, reached at their times; the Bezier handles are not simulated.
        names = _names(jointNames)
        keys = controlPoints
        if len(names) == 1 and keys and not (isinstance(keys[0], (list, tuple)) and keys[0]
                                             and isinstance(keys[0][0], (list, tuple))):
            keys = [keys]   # one joint's keys, not wrapped in a per-joint list
        angles = [[k[0] if isinstance(k, (list, tuple)) else k for k in joint_keys]
                  for joint_keys in _per_joint(keys, len(names), "key lists")]
        self.angleInterpolation(names, angles, _key_lists(times, len(names), "time lists"),
                                True)

    def getAngles(self, names, useSensors):
        return self.robot.angles(_names(names))

    def getBodyNames(self, name):
        return _names(name)

    def getLimits(self, name):
        out = []
        for joint in _names(name):
            low, high = ALL_JOINT_LIMITS.get(joint, (-math.pi, math.pi))
            out.append([low, high, ALL_MAX_VELOCITY.get(joint, 1.0), 1.0])
        return out

    def stopMove(self):
        """Stops the base (Pepper's ALMotion.move): there is none here; the arms go on."""

    def killAll(self):
        self.robot.hold()

    def setBreathEnabled(self, chain, enable):
        self.robot.flags["breath"] = bool(enable)

    def setIdlePostureEnabled(self, chain, enable):
        self.robot.flags["idle_posture"] = bool(enable)

    def setExternalCollisionProtectionEnabled(self, name, enable):
        self.robot.flags["external_collision"] = bool(enable)

    def setCollisionProtectionEnabled(self, chain, enable):
        self.robot.flags["collision"] = bool(enable)
        return True


class ALRobotPosture(_Service):
    service = "ALRobotPosture"

    def goToPosture(self, postureName, maxSpeedFraction):
        if postureName not in POSTURES:
            return False
        self.robot.wait(*self.robot.go_to(POSTURES[postureName], float(maxSpeedFraction)))
        self.robot.posture = postureName
        return True

    def getPosture(self):
        return self.robot.posture


class ALAutonomousLife(_Service):
    service = "ALAutonomousLife"

    def getState(self):
        return self.robot.life

    def setState(self, state):
        if state not in LIFE_STATES:
            raise RuntimeError(f"ALAutonomousLife: unknown state '{state}': use one of "
                               f"{', '.join(LIFE_STATES)}")
        if state == "disabled" and self.robot.life != "disabled":
            self.robot.rest()   # as on Pepper: disabling life puts it to rest
        self.robot.life = state


class ALBasicAwareness(_Service):
    service = "ALBasicAwareness"

    def setEnabled(self, enabled):
        self.robot.awareness = bool(enabled)

    def isEnabled(self):
        return self.robot.awareness and not self.robot.awareness_paused

    def pauseAwareness(self):
        self.robot.awareness_paused = True

    def resumeAwareness(self):
        self.robot.awareness_paused = False


def _recorded(cls):
    """Every NAOqi method of `cls` records (service, method, args) before it runs."""
    def wrap(fn):
        @functools.wraps(fn)
        def method(self, *args):
            self.robot.record(cls.service, fn.__name__, list(args))
            return fn(self, *args)
        return method

    for name in NAOQI_CALLS[cls.service]:
        setattr(cls, name, wrap(getattr(cls, name)))
    # qi's multiThreaded(): a blocking angleInterpolation must not hold getAngles up (NAOqi
    # answers both at once); SimPepper's lock keeps the state consistent.
    cls.__qi_threading__ = "multi"
    return cls


SERVICES = tuple(_recorded(c) for c in (ALMotion, ALRobotPosture, ALAutonomousLife,
                                        ALBasicAwareness))
