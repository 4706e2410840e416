"""demo_script node: drives the demonstration recorder through a scripted sequence.

It does only what a user at the GUI does: sends /gui/commands strings and watches the
recorder's latched /peppertrace/state and /peppertrace/demos. Each step is logged (rosout
and /gui/system_logs). Exit 0 when every step succeeded; 1 with a message naming the step
that failed (the last error of the system log with it); 2 for a script that cannot run.

Parameters: ~script (default config/demo_script.yaml), ~result (a JSON file to write the
outcome to: ok, message, recording, steps with times), ~<key> for any key of the script's
`defaults`, and the topics ~commands_topic, ~state_topic, ~demos_topic, ~logs_topic.
"""
import json
import sys
import threading
import time
from pathlib import Path

import rosgraph
import rospy
from std_msgs.msg import String

from peppertrace.core.demo_script import (ScriptError, fill, load_script, newest_recording,
                                          state_active)
from peppertrace.paths import config_dir

COMPONENT = "Demo Script"


class StepFailed(RuntimeError):
    pass


class DemoScript:
    def __init__(self, script, commands_topic="/gui/commands", state_topic="/peppertrace/state",
                 demos_topic="/peppertrace/demos", logs_topic="/gui/system_logs"):
        self.script = script
        self.values = dict(script.defaults)
        self.pub = rospy.Publisher(commands_topic, String, queue_size=10)
        self.logs = rospy.Publisher(logs_topic, String, queue_size=20)
        self.state_topic = rospy.resolve_name(state_topic)
        self.state = None
        self.demos = None
        self.demos_seq = 0
        self.last_error = None
        self.heard = {}          # topic -> monotonic time of its latest message
        self._cv = threading.Condition()
        self._subs = [rospy.Subscriber(state_topic, String, self._on_state),
                      rospy.Subscriber(demos_topic, String, self._on_demos),
                      rospy.Subscriber(logs_topic, String, self._on_log, queue_size=100)]
        self.done = []

    # --- callbacks ---------------------------------------------------------------------
    def _on_state(self, msg):
        with self._cv:
            self.state = json.loads(msg.data)
            self._cv.notify_all()

    def _on_demos(self, msg):
        with self._cv:
            self.demos = json.loads(msg.data)
            self.demos_seq += 1
            self._cv.notify_all()

    def _on_log(self, msg):
        # Refusals come as WARN, failures as ERROR: either explains a wait that never ends.
        if msg.data.startswith(("[ERROR]", "[WARN]")) and f"[{COMPONENT}]" not in msg.data:
            self.last_error = msg.data

    def _on_any(self, _msg, topic):
        self.heard[topic] = time.monotonic()

    # --- helpers -----------------------------------------------------------------------
    def log(self, level, text):
        {"INFO": rospy.loginfo, "ERROR": rospy.logerr}[level](f"[{COMPONENT}] {text}")
        self.logs.publish(String(data=f"[{level}] [{COMPONENT}] {text}"))

    def wait(self, predicate, what, timeout):
        deadline = time.monotonic() + timeout
        with self._cv:
            # Polled as well as notified: connection counts change without a message.
            while not predicate():
                if rospy.is_shutdown():
                    raise StepFailed(f"ROS shut down while waiting for {what}")
                if time.monotonic() > deadline:
                    states = ", ".join(self.state["states"]) if self.state else "no state yet"
                    hint = f"; last warning or error on the system log: {self.last_error}" if self.last_error else ""
                    raise StepFailed(f"timed out after {timeout:g} s waiting for {what} "
                                     f"(active states: {states}){hint}")
                self._cv.wait(0.05)

    def active(self, names):
        return bool(self.state) and any(state_active(self.state["states"], n) for n in names)

    # --- steps -------------------------------------------------------------------------
    def recorder_listens(self):
        """The node that publishes the state also takes our commands, connected to us.

        A connection count alone is not enough: the skeletal model subscribes to the command
        topic too (FILTER), and the recorder latches its state before it subscribes, so the
        first command could reach only the skeletal model and be lost.
        """
        try:
            pubs, subs, _ = rosgraph.Master(rospy.get_name()).getSystemState()
        except Exception:  # noqa: BLE001 -- the master is busy: ask again on the next poll
            return False
        owners = set(dict(pubs).get(self.state_topic, ()))
        listeners = set(dict(subs).get(self.pub.resolved_name, ()))
        return bool(owners & listeners) and self.pub.get_num_connections() >= len(listeners)

    def run(self):
        self.wait(lambda: self.state is not None and self.recorder_listens(),
                  "the demonstration recorder (/peppertrace/state and /gui/commands)",
                  self.script.steps[0].timeout_s)
        self.log("INFO", f"running {len(self.script.steps)} steps")
        for step in self.script.steps:
            t0 = time.monotonic()
            self.log("INFO", f"{step.describe(self.values)}")
            getattr(self, "do_" + step.action)(step)
            self.done.append({"step": step.number, "action": step.action,
                              "value": step.describe(self.values),
                              "start": rospy.get_time() - (time.monotonic() - t0),
                              "seconds": round(time.monotonic() - t0, 3)})
        self.log("INFO", "script completed: every step succeeded")

    def do_send(self, step):
        self.pub.publish(String(data=fill(step.value, self.values)))

    def do_wait_state(self, step):
        self.wait(lambda: self.active(step.value), " or ".join(step.value), step.timeout_s)

    def do_wait_s(self, step):
        deadline = time.monotonic() + step.value
        while time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(min(0.05, max(0.0, deadline - time.monotonic())))

    def do_find_recording(self, step):
        name = fill(step.value, self.values)
        seq = self.demos_seq
        self.pub.publish(String(data="LIST_DEMOS"))
        found = {}

        def ready():
            if self.demos_seq == seq:
                return False   # the listing from before LIST_DEMOS may be stale
            found["rec"] = newest_recording(self.demos, name)
            return found["rec"] is not None

        self.wait(ready, f"a complete recording of demo {name!r} on the demo listing",
                  step.timeout_s)
        rec = found["rec"]
        self.values["recording"] = rec["ref"]
        self.values["recording_paths"] = rec.get("paths", [])
        self.log("INFO", f"found recording {rec['ref']}: {', '.join(rec.get('paths', []))}")

    def do_wait_replay_end(self, step):
        self.wait(lambda: self.active(["Player_Replaying"]), "the replay to start",
                  step.timeout_s)
        self.wait(lambda: self.active(["Player_Stopped"]), "the replay to end", step.timeout_s)

    def do_wait_silent(self, step):
        sub = rospy.Subscriber(step.value, rospy.AnyMsg, self._on_any, callback_args=step.value)
        try:
            start = time.monotonic()
            self.wait(lambda: time.monotonic() - self.heard.get(step.value, start) >= step.quiet_s,
                      f"{step.value} to be quiet for {step.quiet_s:g} s", step.timeout_s)
        finally:
            sub.unregister()


def _write_result(path, result):
    if path:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")


def main(argv=None):
    rospy.init_node("demo_script")
    path = rospy.get_param("~script", str(config_dir() / "demo_script.yaml"))
    result_path = rospy.get_param("~result", "")
    result = {"ok": False, "script": path, "message": "", "recording": None, "steps": []}
    try:
        probe = load_script(path)
        overrides = {k: rospy.get_param("~" + k) for k in probe.defaults
                     if rospy.has_param("~" + k) and rospy.get_param("~" + k) != ""}
        script = load_script(path, overrides)
    except ScriptError as exc:
        rospy.logfatal(f"[{COMPONENT}] {exc}")
        result["message"] = str(exc)
        _write_result(result_path, result)
        return 2
    node = DemoScript(script, *(rospy.get_param("~" + k, d) for k, d in (
        ("commands_topic", "/gui/commands"), ("state_topic", "/peppertrace/state"),
        ("demos_topic", "/peppertrace/demos"), ("logs_topic", "/gui/system_logs"))))
    code = 0
    try:
        node.run()
        result.update(ok=True, message="every step succeeded")
    except StepFailed as exc:
        step = len(node.done) + 1
        text = f"step {step} failed: {exc}"
        node.log("ERROR", text)
        result["message"] = text
        code = 1
    result["recording"] = node.values.get("recording")
    result["recording_paths"] = node.values.get("recording_paths", [])
    result["steps"] = node.done
    _write_result(result_path, result)
    rospy.sleep(0.3)   # let the last log line leave
    return code


if __name__ == "__main__":
    sys.exit(main())
