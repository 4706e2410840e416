"""Robot handlers (the spec's Robot Event Handler): bring a robot up as a child roslaunch.

`make_robot_handler(config)` is what the demonstration recorder uses: CONNECT,sim starts the
simulated Pepper, any other address the robot named by the config's ``robot`` key (a key of
ROBOT_HANDLERS; naoqi: ros.naoqi_robot). Each launched handler starts its bring-up launch
file as a child process, posts ``connected`` once the robot's ``ready_topic`` delivers,
``connection_failed(reason=...)`` when it does not, ``robot_lost(reason=...)`` when the
bring-up exits while connected, and stops it with SIGINT (then SIGTERM, then SIGKILL) on
disconnect. Config keys and defaults: peppertrace.core.robot_config (ROBOT_DEFAULTS, HANDLER_SCHEMA).
"""
import os
import subprocess
import tempfile
import threading
import time

import rospkg
import rospy

from peppertrace.core.addresses import SIM_ADDRESS, validate_robot_address
from peppertrace.core.interfaces import InterfaceError, RobotHandler
from peppertrace.core.robot_config import fill_placeholders, robot_config
from peppertrace.ros.naoqi_robot import NaoqiRobotHandler
from peppertrace.ros.processes import descendants, log_tail, stop_process


class LaunchedRobotHandler(RobotHandler):
    """A robot brought up by one launch file; subclasses set `name` (their config section)."""

    name = None
    what = "the robot's bring-up"

    def __init__(self, config=None, env=None):
        """`config`: the robot config (dict, checked); `env`: the child's environment."""
        self.cfg = robot_config(config)
        if self.name not in self.cfg:
            raise ValueError(f"no '{self.name}' section in the robot config: add one with the "
                             "keys package, launch, args, requires")
        self.section = self.cfg[self.name]
        self.env = dict(os.environ if env is None else env)
        self.post = lambda trigger, **kwargs: None
        self.proc = None
        self.log_path = None
        self._lock = threading.Lock()
        self._stopping = threading.Event()
        self._watcher = None
        self._nodes = {}      # {pid: start time} of the bring-up's processes (see stop_process)
        self.connected = False

    # --- what a subclass may change -------------------------------------------------------
    def check_address(self, ip, port):
        try:
            return validate_robot_address(ip, port)
        except ValueError as exc:
            raise InterfaceError(str(exc)) from None

    def launch_args(self, host, port):
        return fill_placeholders(self.section["args"], host, port,
                                 self.section["network_interface"])

    def check_host(self):
        """Checks of this computer (network interface...) before starting; raise InterfaceError."""

    # --- the interface --------------------------------------------------------------------
    def command(self, host, port):
        return ["roslaunch", self.section["package"], self.section["launch"],
                *self.launch_args(host, port)]

    def missing(self):
        """Names of the required packages that ROS_PACKAGE_PATH does not hold."""
        paths = [p for p in self.env.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
        pack = rospkg.RosPack(ros_paths=paths)
        out = []
        for pkg in [self.section["package"], *self.section["requires"]]:
            try:
                pack.get_path(pkg)
            except rospkg.ResourceNotFound:
                out.append(pkg)
        return out

    def check_installed(self, argv):
        missing = self.missing()
        hint = self.section.get("install_hint") or "install them and source their workspace"
        if missing:
            raise InterfaceError(f"cannot start {self.what}: ROS package(s) {', '.join(missing)} "
                                 f"not found on ROS_PACKAGE_PATH: {hint}")
        # Resolve the launch file and everything it includes, without starting anything.
        out = subprocess.run(["roslaunch", "--files", *argv[1:]], env=self.env,
                             capture_output=True, text=True, timeout=30)
        if out.returncode != 0:
            lines = [ln for ln in (out.stderr + out.stdout).splitlines() if ln.strip()]
            why = lines[-1] if lines else f"roslaunch exited with code {out.returncode}"
            raise InterfaceError(f"cannot start {self.what} ({' '.join(argv[1:3])}): {why}: "
                                 f"{hint}")

    def connect(self, ip, port):
        host, port = self.check_address(ip, port)
        with self._lock:
            if self.proc is not None and self.proc.poll() is None:
                raise InterfaceError(f"already connected to {self.what}: DISCONNECT first")
        if not rospy.core.is_initialized():
            raise InterfaceError("the robot handler needs a running rospy node to see the robot "
                                 "arrive: call rospy.init_node first")
        self.check_host()
        argv = self.command(host, port)
        self.check_installed(argv)
        log_dir = self.env.get("ROS_LOG_DIR") or tempfile.gettempdir()
        os.makedirs(log_dir, exist_ok=True)
        fd, self.log_path = tempfile.mkstemp(prefix=f"peppertrace-{self.name}-", suffix=".log",
                                             dir=log_dir)
        with os.fdopen(fd, "w") as log:
            proc = subprocess.Popen(argv, env=self.env, stdin=subprocess.DEVNULL, stdout=log,
                                    stderr=subprocess.STDOUT, start_new_session=True)
        with self._lock:
            self.proc = proc
            self._nodes = {}
            self.connected = False
            self._stopping.clear()
            self._watcher = threading.Thread(target=self._watch, args=(proc,), daemon=True,
                                             name=f"robot-{self.name}")
            self._watcher.start()

    def _watch(self, proc):
        last = [None]  # monotonic time of the latest message on ready_topic

        def heard(_msg):
            last[0] = time.monotonic()

        topic = self.cfg["ready_topic"]
        sub = rospy.Subscriber(topic, rospy.AnyMsg, heard)
        try:
            self._await_ready(proc, last, topic)
            if not self.connected:
                return
            self.post("connected")
            silence = self.cfg["silence_timeout_s"]
            next_scan = 0.0
            while not self._stopping.wait(0.05):
                if time.monotonic() >= next_scan and proc.poll() is None:
                    # Nodes that start later (a slow driver) are found at the next scan.
                    self._nodes.update(descendants(proc.pid))
                    next_scan = time.monotonic() + 1.0
                if proc.poll() is not None:
                    reason = f"{self.what} exited with code {proc.returncode}"
                    break
                if silence and time.monotonic() - last[0] > silence:
                    # A bring-up whose driver hangs or dies without taking roslaunch along.
                    reason = (f"nothing on {topic} for {silence:g} s although {self.what} still "
                              "runs")
                    break
            else:
                return
        finally:
            sub.unregister()
        self.connected = False
        self.post("robot_lost", reason=reason + self._log_excerpt())

    def _await_ready(self, proc, last, topic):
        deadline = time.monotonic() + self.cfg["ready_timeout_s"]
        while not self._stopping.wait(0.05):
            if last[0] is not None:
                self.connected = True
                return
            if proc.poll() is not None:
                self._post_failed(f"{self.what} exited with code {proc.returncode} before "
                                  f"{topic} arrived")
                return
            if time.monotonic() > deadline:
                self._post_failed(f"no message on {topic} within "
                                  f"{self.cfg['ready_timeout_s']:g} s of starting {self.what}")
                stop_process(proc, self.cfg["stop_timeout_s"], self._nodes)
                return

    def _post_failed(self, reason):
        self.post("connection_failed", reason=reason + self._log_excerpt())

    def _log_excerpt(self):
        tail = log_tail(self.log_path) if self.log_path else ""
        return f" (log {self.log_path}: {tail})" if tail else ""

    def disconnect(self):
        with self._lock:
            proc, watcher = self.proc, self._watcher
            self._stopping.set()
            self.proc = None
        if proc is not None:
            stop_process(proc, self.cfg["stop_timeout_s"], self._nodes)
            self._nodes = {}
        if watcher is not None and watcher is not threading.current_thread():
            watcher.join(5.0)
        self.connected = False

    def is_alive(self):
        proc = self.proc
        return proc is not None and proc.poll() is None and self.connected

    # Demonstrating hooks (the spec's START/STOP DEMONSTRATE reach the robot handler too):
    # the arm controllers already run once connected, so starting only checks that they do.
    def start_demonstrating(self):
        if not self.is_alive():
            raise InterfaceError("the robot is not connected: CONNECT,<ip>,<port> first "
                                 "(CONNECT,sim for the simulated Pepper)")

    def stop_demonstrating(self):
        """Nothing to stop: the controllers hold the last commanded pose."""

    def shutdown(self):
        self.disconnect()


class SimRobotHandler(LaunchedRobotHandler):
    """The simulated Pepper (launch/pepper_sim.launch); the address is not used."""

    name = "sim"
    what = "the simulated Pepper"

    def check_address(self, ip, port):
        host, port = super().check_address(ip or SIM_ADDRESS, port if ip else None)
        return host, port


class PepperRobotHandler(LaunchedRobotHandler):
    """A real Pepper: NAOqi driver and pepper_dcm brought up by launch/pepper_robot.launch."""

    name = "pepper"
    what = "Pepper's bring-up"

    def check_address(self, ip, port):
        host, port = super().check_address(ip, port)
        if host == SIM_ADDRESS:
            raise InterfaceError("'sim' is the simulated Pepper, not a real one: use the sim "
                                 "robot handler (robot: sim in config/robot.yaml)")
        return host, port

    def check_host(self):
        iface = self.section["network_interface"]
        if "{network_interface}" not in str(self.section["args"]):
            return
        try:
            known = sorted(os.listdir("/sys/class/net"))
        except OSError:
            return  # not Linux: let the driver say it
        if iface not in known:
            raise InterfaceError(f"network interface '{iface}' does not exist on this computer: "
                                 f"set pepper.network_interface in config/robot.yaml to the one "
                                 f"facing Pepper ({', '.join(known)})")


ROBOT_HANDLERS = {"sim": SimRobotHandler, "pepper": PepperRobotHandler,
                  "naoqi": NaoqiRobotHandler}


class ConfiguredRobotHandler(RobotHandler):
    """CONNECT,sim uses the simulated Pepper; any other address the config's ``robot``."""

    def __init__(self, config=None, env=None, handlers=None):
        self.cfg = robot_config(config)
        self.registry = dict(ROBOT_HANDLERS if handlers is None else handlers)
        if self.cfg["robot"] not in self.registry:
            raise ValueError(f"robot '{self.cfg['robot']}' in config/robot.yaml is unknown: use "
                             f"one of {', '.join(sorted(self.registry))}")
        self._config, self._env = config, env
        self._handlers = {}
        self.active = None
        self.post = lambda trigger, **kwargs: None

    def _handler(self, name):
        if name not in self._handlers:
            handler = self.registry[name](self._config, env=self._env)
            handler.setup(self.post)
            self._handlers[name] = handler
        return self._handlers[name]

    def setup(self, post):
        self.post = post
        for handler in self._handlers.values():
            handler.setup(post)

    def connect(self, ip, port):
        try:
            host, _ = validate_robot_address(ip, port)
        except ValueError as exc:
            raise InterfaceError(str(exc)) from None
        name = "sim" if host == SIM_ADDRESS else self.cfg["robot"]
        if self.active is not None and self.active.is_alive():
            raise InterfaceError("already connected: DISCONNECT first")
        handler = self._handler(name)
        handler.connect(ip, port)
        self.active = handler

    def disconnect(self):
        if self.active is not None:
            self.active.disconnect()
        self.active = None

    def is_alive(self):
        return self.active is not None and self.active.is_alive()

    def start_demonstrating(self):
        if self.active is None:
            raise InterfaceError("the robot is not connected: CONNECT,<ip>,<port> first "
                                 "(CONNECT,sim for the simulated Pepper)")
        self.active.start_demonstrating()

    def stop_demonstrating(self):
        if self.active is not None:
            self.active.stop_demonstrating()

    def shutdown(self):
        for handler in self._handlers.values():
            handler.shutdown()


def make_robot_handler(config=None, env=None):
    """The recorder's robot handler, from the robot config (config/robot.yaml's contents)."""
    return ConfiguredRobotHandler(config, env)
