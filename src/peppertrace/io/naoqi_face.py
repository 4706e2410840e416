"""The simulated Pepper's NAOqi face: its services served over a real qi session.

    python -m peppertrace.io.naoqi_face [--host 127.0.0.1] [--port 9559]
    rosrun peppertrace pepper_naoqi_sim --port 9559          (the same, from a ROS install)

serves ALMotion, ALRobotPosture, ALAutonomousLife and ALBasicAwareness (peppertrace.io.naoqi_sim)
plus ``PepperTraceSim`` (``calls()`` and ``report()`` as JSON, for tests in another process)
until SIGINT or SIGTERM, and prints ``NAOqi face on tcp://host:port`` once it listens. Any
NAOqi client (the naoqi robot handler, a Choregraphe "Export to Python" script) connects to
that URL as to a robot. From Python, ``serve()`` starts one in this process on a free
loopback port:

    face = serve()                      # face.url, face.port
    ...                                  # qi clients call it
    face.calls("ALMotion", "setAngles")  # what it received, in order
    face.close()
"""
import argparse
import json
import signal
import sys
import threading

from peppertrace.io.naoqi_sim import SERVICES, SimPepper

REPORT_SERVICE = "PepperTraceSim"


def quiet_qi():
    """libqi logs every registration at info level; keep its warnings."""
    import qi
    try:
        qi.logging.setLevel(qi.logging.WARNING)
    except (AttributeError, RuntimeError):
        pass
    return qi


class _Report:
    def __init__(self, robot):
        self._robot = robot

    def calls(self):
        with self._robot.lock:
            return json.dumps(self._robot.calls)

    def report(self):
        return json.dumps(self._robot.report())


class NaoqiFace:
    """A running face: `url`, `port`, `robot` (the SimPepper), `calls()`, `close()`."""

    def __init__(self, host="127.0.0.1", port=0, **robot_state):
        qi = quiet_qi()
        self.robot = SimPepper(**robot_state)
        self.session = qi.Session()
        self.session.listenStandalone(f"tcp://{host}:{int(port)}")
        self._services = [cls(self.robot) for cls in SERVICES]
        for service in self._services:
            self.session.registerService(service.service, service)
        self.session.registerService(REPORT_SERVICE, _Report(self.robot))
        self.url = next(e for e in self.session.endpoints() if e.startswith("tcp://"))
        self.port = int(self.url.rsplit(":", 1)[1])

    def calls(self, service=None, method=None):
        """[(service, method, args)] received so far, optionally of one service/method."""
        with self.robot.lock:
            calls = list(self.robot.calls)
        return [c for c in calls if (service is None or c[0] == service)
                and (method is None or c[1] == method)]

    def clear(self):
        with self.robot.lock:
            self.robot.calls.clear()

    def close(self):
        try:
            self.session.close()
        finally:
            self.robot.close()


def serve(host="127.0.0.1", port=0, **robot_state):
    """A face in this process (port 0: a free one); keyword arguments: SimPepper's state."""
    return NaoqiFace(host, port, **robot_state)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m peppertrace.io.naoqi_face",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--host", default="127.0.0.1", help="address to listen on")
    parser.add_argument("--port", type=int, default=9559, help="port (0: a free one)")
    parser.add_argument("--asleep", action="store_true",
                        help="start at rest without stiffness, as a robot just booted")
    args = parser.parse_args(argv)
    try:
        face = serve(args.host, args.port, awake=not args.asleep,
                     stiffness=0.0 if args.asleep else 1.0)
    except RuntimeError as exc:
        print(f"NAOqi face cannot listen on {args.host}:{args.port}: {exc}: choose another "
              "--port (0 picks a free one)", file=sys.stderr, flush=True)
        return 2
    done = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: done.set())
    print(f"NAOqi face on {face.url}", flush=True)
    while not done.wait(0.5):
        pass
    face.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
