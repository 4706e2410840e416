"""demo_script node: drives the demonstration recorder through a scripted sequence.

It does only what a user at the GUI does: sends command strings and watches the
recorder's latched /peppertrace/state and /peppertrace/demos. Each step is logged (rosout
and /gui/system_logs). Exit 0 when every step succeeded; 1 with a message naming the step
that failed (the last error of the system log with it); 2 for a script that cannot run.

Parameters: ~script (default config/demo_script.yaml), ~result (a JSON file to write the
outcome to: ok, message, recording, steps with times), ~<key> for any key of the script's
`defaults`, and the topics ~commands_topic, ~state_topic, ~demos_topic, ~logs_topic.
"""
import time

import rospy

from peppertrace.core.showcase_script import ScriptError, fill, load_script, newest_recording
from peppertrace.ros.recorder_client import RecorderClient, StepFailed
from peppertrace.core import topics

COMPONENT = "Demo Script"


class DemoScript(RecorderClient):
    def __init__(self, script, commands_topic=topics.GUI_COMMANDS, state_topic=topics.STATE,
                 demos_topic=topics.RECORDINGS, logs_topic=topics.SYSTEM_LOGS):
        super().__init__(COMPONENT, commands_topic, state_topic, demos_topic, logs_topic)
        self.script = script
        self.values = dict(script.defaults)
        self.heard = {}          # topic -> monotonic time of its latest message
        self.done = []

    def _on_any(self, _msg, topic):
        self.heard[topic] = time.monotonic()

    def run(self):
        self.wait(lambda: self.state is not None and self.recorder_listens(),
                  f"the demonstration recorder ({self.state_topic} and {self.pub.resolved_name})",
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
        self.send(fill(step.value, self.values))

    def do_wait_state(self, step):
        self.wait(lambda: self.active(step.value), " or ".join(step.value), step.timeout_s)

    def do_wait_allowed(self, step):
        # The state's "allowed" is None for a command the recorder would take now (its guards,
        # e.g. camera frames arriving, hold): a robot that connects at once needs this.
        self.wait(lambda: bool(self.state) and step.value in self.state.get("allowed", {})
                  and self.state["allowed"][step.value] is None,
                  f"{step.value} to be allowed", step.timeout_s)

    def do_wait_message(self, step):
        sub = rospy.Subscriber(step.value, rospy.AnyMsg, self._on_any, callback_args=step.value)
        try:
            self.wait(lambda: step.value in self.heard, f"a message on {step.value}",
                      step.timeout_s)
        finally:
            sub.unregister()

    def do_wait_s(self, step):
        deadline = time.monotonic() + step.value
        while time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(min(0.05, max(0.0, deadline - time.monotonic())))

    def do_find_recording(self, step):
        name = fill(step.value, self.values)
        seq = self.demos_seq
        self.send("LIST_DEMOS")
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
