"""The `naoqi` robot handler: Pepper driven through NAOqi's ALMotion over qi (libqi).

`CONNECT,<ip>,<port>` (robot: naoqi in config/robot.yaml) connects a qi session to
tcp://<ip>:<port> within ``connect_timeout_s`` on a thread of its own, runs the prepare
sequence (peppertrace.core.naoqi.prepare_plan), seeds the safety rule with the measured
angles, then posts ``connected``; a refused or silent address posts ``connection_failed``.
While connected it forwards every arm, head and hand command (the skeletal model's and the
replay's JointTrajectory topics; a topic takes its own controller's joints only, the hip and
knee never) to ALMotion after the one safety rule (peppertrace.core.command_rule)
and publishes /joint_states from ``getAngles(names, True)`` at ``rate_hz``. NAOqi going away
(the session drops, or getAngles does not answer in ``lost_timeout_s``) posts ``robot_lost``.
DISCONNECT, shutdown and a lost robot stop forwarding first, then stop the arms, head and
hands where they are and undo
the prepare sequence (restore_plan). Which NAOqi call is made when: docs/robot.md.
"""
import threading
import time

import rospy
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

from peppertrace.core.addresses import SIM_ADDRESS, validate_robot_address
from peppertrace.core.command_rule import CommandRule
from peppertrace.core.interfaces import InterfaceError, RobotHandler
from peppertrace.core.naoqi import MIN_FRACTION, motion_call, prepare_plan, restore_plan
from peppertrace.core.pepper import (ARM_JOINTS, IMITATED_JOINTS, JOINT_GROUPS,
                                     OTHER_JOINTS_AT_REST)
from peppertrace.core.robot_config import robot_config

WHO = "[Robot Event Handler] naoqi"
STATE_NAMES = list(ARM_JOINTS) + list(OTHER_JOINTS_AT_REST)
# Each forwarded topic (its config key) and the joints it may carry: pepper_dcm's controllers.
PARTS = {"left_command_topic": JOINT_GROUPS["left_arm"][0],
         "right_command_topic": JOINT_GROUPS["right_arm"][0],
         "head_command_topic": JOINT_GROUPS["head"][0],
         "left_hand_command_topic": JOINT_GROUPS["left_hand"][0],
         "right_hand_command_topic": JOINT_GROUPS["right_hand"][0]}
_ARM_KEYS = ("left_command_topic", "right_command_topic")
# Services the prepare sequence may do without (a NAOqi without Autonomous Life, say).
OPTIONAL = ("ALRobotPosture", "ALAutonomousLife", "ALBasicAwareness")


class _Failed(Exception):
    pass


def _import_qi():
    try:
        import qi
    except ImportError:
        raise InterfaceError("the naoqi robot handler needs the LibQi Python bindings: "
                             "pip install qi==3.1.5 (make setup installs it)") from None
    return qi


def call(obj, method, *args, timeout=5.0):
    """One NAOqi call that waits at most `timeout` seconds; raises TimeoutError or the error."""
    future = getattr(obj, method)(*args, _async=True)
    future.wait(int(timeout * 1000))
    if not future.isFinished():
        future.cancel()
        raise TimeoutError(f"{method} did not answer within {timeout:g} s")
    if future.hasError():
        raise RuntimeError(f"{method} failed: {future.error().strip().splitlines()[0]}")
    return future.value()


class NaoqiRobotHandler(RobotHandler):
    """A robot behind NAOqi (a real Pepper, or the simulated Pepper's NAOqi face)."""

    name = "naoqi"
    what = "NAOqi"

    def __init__(self, config=None, env=None):
        self.cfg = robot_config(config)
        self.section = self.cfg[self.name]
        self.post = lambda trigger, **kwargs: None
        self.connected = False
        self.url = None
        self.forwarded = 0          # ALMotion motion calls made
        self.refused = 0            # commands the safety rule refused
        self._lock = threading.Lock()          # connect/disconnect
        self._cmd_lock = threading.Lock()      # forwarding on/off against the callbacks
        self._forwarding = False
        self._stop = threading.Event()
        self._lost = threading.Event()
        self._worker = None
        self._services = {}
        self._saved = {}
        self._subs = []
        self._state_pub = None
        self._rule = None
        self._measured = None
        self._warned_at = 0.0

    # --- connecting -------------------------------------------------------------------------
    def connect(self, ip, port):
        try:
            host, port = validate_robot_address(ip, self.section["port"] if port in (None, "")
                                                else port)
        except ValueError as exc:
            raise InterfaceError(str(exc)) from None
        if host == SIM_ADDRESS:
            raise InterfaceError("'sim' is the simulated Pepper's ROS controllers: use CONNECT,sim "
                                 "with the sim handler, or CONNECT,127.0.0.1,<port> of the "
                                 "simulated Pepper's NAOqi face (python -m peppertrace.io.naoqi_face)")
        _import_qi()
        if not rospy.core.is_initialized():
            raise InterfaceError("the robot handler needs a running rospy node to publish "
                                 "/joint_states: call rospy.init_node first")
        with self._lock:
            if self._worker is not None and self._worker.is_alive():
                raise InterfaceError(f"already connected to {self.url}: DISCONNECT first")
            self.url = f"tcp://{host}:{port}"
            self._stop.clear()
            self._lost.clear()
            self._worker = threading.Thread(target=self._run, args=(self.url,), daemon=True,
                                            name="robot-naoqi")
            self._worker.start()

    def _connect_session(self, url):
        qi = _import_qi()
        session = qi.Session()
        timeout = self.section["connect_timeout_s"]
        future = session.connect(url, _async=True)
        future.wait(int(timeout * 1000))
        if not future.isFinished():
            future.cancel()
            self._close(session)
            raise _Failed(f"NAOqi at {url} did not answer within {timeout:g} s: check the "
                          "robot's address and that it is on the same network (NAOqi listens "
                          "on port 9559)")
        if future.hasError():
            self._close(session)
            why = future.error().strip().splitlines()[0]
            raise _Failed(f"cannot connect to NAOqi at {url} ({why}): check the address and "
                          "port (NAOqi's is 9559) and that NAOqi runs")
        return session

    def _service(self, session, name):
        future = session.service(name, _async=True)
        future.wait(int(self.section["call_timeout_s"] * 1000))
        if future.isFinished() and not future.hasError():
            return future.value()
        if name in OPTIONAL:
            rospy.logwarn(f"{WHO}: {self.url} has no {name}: its prepare steps are skipped")
            return None
        raise _Failed(f"{self.url} answers but has no {name} service: is it NAOqi (a Pepper "
                      "or the simulated Pepper's NAOqi face)?")

    def _prepare(self):
        timeout = self.section["call_timeout_s"]
        for key, service, method, args in prepare_plan(self.section):
            proxy = self._services.get(service)
            if proxy is None:
                continue
            try:
                value = call(proxy, method, *args, timeout=timeout)
            except (RuntimeError, TimeoutError) as exc:
                if service == "ALMotion":
                    raise _Failed(f"preparing the robot: {service}.{exc}") from None
                rospy.logwarn(f"{WHO}: preparing the robot: {service}.{exc}; going on")
                continue
            if key is not None:
                self._saved[key] = value

    def _run(self, url):
        session = None
        try:
            session = self._connect_session(url)
            session.disconnected.connect(lambda *_: self._lost.set())
            self._services = {name: self._service(session, name)
                              for name in ("ALMotion", *OPTIONAL)}
            self._saved = {}
            self._prepare()
            self._measured = self._get_angles(self.section["call_timeout_s"])
            self._rule = CommandRule(self.section["speed_fraction"])
            self._rule.seed(dict(zip(STATE_NAMES, self._measured)))
        except _Failed as exc:
            if session is not None:
                self._restore()
                self._close(session)
            self.post("connection_failed", reason=str(exc))
            return
        except Exception as exc:  # noqa: BLE001 -- whatever NAOqi answers, never a dead thread
            if session is not None:
                self._restore()
                self._close(session)
            self.post("connection_failed", reason=f"NAOqi at {url}: {exc}: check that it is "
                      "a Pepper's NAOqi (2.5 or 2.9) or the simulated Pepper's NAOqi face")
            return
        self._start_ros()
        self.connected = True
        if not self._stop.is_set():   # a DISCONNECT during the prepare sequence wins
            rospy.loginfo(f"{WHO}: connected to {url}, prepared, forwarding arm, head and hand "
                          "commands")
            self.post("connected")
        reason = self._poll()
        self._stop_forwarding()
        self.connected = False
        if reason is None:
            self._hold_and_restore()
        else:
            # Said at once (within lost_timeout_s); then, unless the session is gone, one
            # short try to undo the prepare steps of a robot that may be only frozen.
            self.post("robot_lost", reason=reason)
            if not self._lost.is_set():
                self._restore(timeout=0.5, give_up=True)
        self._close(session)

    def _get_angles(self, timeout):
        return [float(a) for a in call(self._services["ALMotion"], "getAngles", STATE_NAMES,
                                       True, timeout=timeout)]

    # --- while connected --------------------------------------------------------------------
    def _start_ros(self):
        s = self.section
        self._state_pub = rospy.Publisher(s["joint_states_topic"], JointState, queue_size=10)
        with self._cmd_lock:
            self._forwarding = not self._stop.is_set()
        self._subs = [rospy.Subscriber(s[key], JointTrajectory, self._on_command,
                                       callback_args=key, queue_size=20) for key in PARTS]

    def _poll(self):
        """Publish /joint_states until asked to stop (None) or NAOqi is gone (the reason)."""
        period = 1.0 / self.section["rate_hz"]
        timeout = self.section["lost_timeout_s"]
        last, last_t = None, None
        while not self._stop.is_set():
            started = time.monotonic()
            if self._lost.is_set():
                return f"the qi session to NAOqi at {self.url} was lost"
            try:
                angles = self._get_angles(timeout)
            except TimeoutError:
                return (f"NAOqi at {self.url} did not answer getAngles within {timeout:g} s")
            except RuntimeError as exc:
                if self._stop.is_set():
                    return None
                return f"NAOqi at {self.url} stopped answering ({exc})"
            self._measured = angles
            now = time.monotonic()
            msg = JointState(name=STATE_NAMES, position=angles)
            msg.header.stamp = rospy.Time.now()
            if last is not None and now > last_t:
                msg.velocity = [(a - b) / (now - last_t) for a, b in zip(angles, last)]
            else:
                msg.velocity = [0.0] * len(angles)
            last, last_t = angles, now
            try:
                self._state_pub.publish(msg)
            except rospy.ROSException:
                return None   # rospy is shutting down: the node's end, not a lost robot
            self._stop.wait(max(0.0, period - (time.monotonic() - started)))
        return None

    def _on_command(self, msg, key):
        points = [(list(p.positions), p.time_from_start.to_sec()) for p in msg.points]
        names = list(msg.joint_names)
        with self._cmd_lock:
            if not self._forwarding or not points:
                return
            # The arm topics have always taken any arm joints; the head and hand topics take
            # their controller's joints only.
            foreign = [n for n in names if key not in _ARM_KEYS and n not in PARTS[key]]
            result = self._rule.apply(names, points) if not foreign else None
            if result is None or result.refused:
                self.refused += 1
                reason = (result.reason if result is not None else
                          f"{', '.join(map(str, foreign[:3]))} do not belong on this topic (it "
                          f"takes {', '.join(PARTS[key])})")
                self._warn(f"refused a command on {self.section[key]}: {reason} (nothing "
                           "sent to the robot)")
                return
            measured = dict(zip(STATE_NAMES, self._measured or []))
            current = [measured.get(n, result.points[0][0][i]) for i, n in enumerate(names)]
            method, args = motion_call(names, result.points, current,
                                       cap=self.section["speed_fraction"])
            future = getattr(self._services["ALMotion"], method)(*args, _async=True)
            self.forwarded += 1
        future.addCallback(lambda f, m=method: self._check(f, m))

    def _check(self, future, method):
        if future.hasError() and self._forwarding:
            self._warn(f"ALMotion.{method} failed: {future.error().strip().splitlines()[0]}")

    def _warn(self, text):
        now = time.monotonic()
        if now - self._warned_at >= 1.0:   # a stream of bad commands: one line a second
            self._warned_at = now
            rospy.logwarn(f"{WHO}: {text}")

    # --- stopping ---------------------------------------------------------------------------
    def _stop_forwarding(self):
        with self._cmd_lock:
            self._forwarding = False
        for sub in self._subs:
            sub.unregister()
        self._subs = []
        if self._state_pub is not None:
            self._state_pub.unregister()
            self._state_pub = None

    def _hold_and_restore(self):
        motion = self._services.get("ALMotion")
        if motion is not None and self._measured:
            try:   # the joints stop where they are, then the prepare steps are undone
                now = dict(zip(STATE_NAMES, self._get_angles(self.section["call_timeout_s"])))
                # The measured pose can sit on a limit or the collision zone's edge; the hold is
                # a command like any other, so it goes out clamped by the one rule.
                rule = self._rule or CommandRule(self.section["speed_fraction"])
                held = rule.clamp({n: now[n] for n in IMITATED_JOINTS}, {})
                call(motion, "setAngles", list(IMITATED_JOINTS),
                     [held[n] for n in IMITATED_JOINTS], MIN_FRACTION * 10,
                     timeout=self.section["call_timeout_s"])
            except (RuntimeError, TimeoutError) as exc:
                rospy.logwarn(f"{WHO}: stopping the arms: {exc}")
        self._restore()

    def _restore(self, timeout=None, give_up=False):
        """Undo the prepare steps; `give_up`: stop at the first call that fails."""
        saved, self._saved = self._saved, {}
        if not self.section["restore"]:
            return
        timeout = timeout or self.section["call_timeout_s"]
        for service, method, args in restore_plan(self.section, saved):
            proxy = self._services.get(service)
            if proxy is None:
                continue
            try:
                call(proxy, method, *args, timeout=timeout)
            except (RuntimeError, TimeoutError) as exc:
                rospy.logwarn(f"{WHO}: restoring the robot: {service}.{exc}"
                              + ("; the robot does not answer, restore it by hand"
                                 if give_up else ""))
                if give_up:
                    return

    @staticmethod
    def _close(session):
        try:
            session.close()
        except RuntimeError:
            pass

    def disconnect(self):
        with self._lock:
            worker = self._worker
            self._worker = None
        self._stop.set()
        with self._cmd_lock:
            self._forwarding = False
        if worker is not None and worker is not threading.current_thread():
            worker.join(self.section["connect_timeout_s"] + 4 * self.section["call_timeout_s"])
        self.connected = False

    def is_alive(self):
        return self.connected and not self._lost.is_set()

    def start_demonstrating(self):
        if not self.is_alive():
            raise InterfaceError("the robot is not connected: CONNECT,<ip>,<port> first "
                                 "(CONNECT,sim for the simulated Pepper)")

    def shutdown(self):
        self.disconnect()
