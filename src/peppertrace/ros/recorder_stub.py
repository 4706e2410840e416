"""The spec's demonstration_recorder unit test (section 7), as a stub node.

It drives the recorder through the behavioural graph with no robot at all: choose a topic,
record three messages on it, stop, and replay the bag it was written to (found through the
recorder's demo listing, not by reading log text). It exits 0 when the replay published the
three messages again, 1 otherwise.
"""

import rospy
from std_msgs.msg import String

from peppertrace.ros.recorder_client import RecorderClient, StepFailed

TOPIC = "/demonstration_recorder/unit_test"
TIMEOUT_S = 20.0


class Stub(RecorderClient):
    def __init__(self, commands_topic, state_topic, demos_topic, demo_name):
        super().__init__("Recorder Stub", commands_topic, state_topic, demos_topic)
        self.data = rospy.Publisher(TOPIC, String, queue_size=10)
        self.heard = []
        self.demo_name = demo_name

    def in_state(self, name):
        return self.active([name])

    def send(self, text):
        rospy.loginfo(f"Published: {text}")
        super().send(text)

    def run(self):
        self.wait(lambda: self.state is not None and self.recorder_listens(), "the recorder",
                  TIMEOUT_S)
        rospy.loginfo("System ready to start recording")
        self.send(f"RECORD[{TOPIC}]")
        self.send(f"START_RECORD,{self.demo_name}")
        self.wait(lambda: self.in_state("Logger_Recording"), "Recording", TIMEOUT_S)
        for i in range(1, 4):
            self.data.publish(String(f"Unit Test Message {i}"))
            rospy.loginfo(f"Published: Unit Test Message {i}")
            rospy.sleep(0.3)
        self.send("STOP_RECORD")
        self.wait(lambda: self.in_state("Logger_NotRecording"), "NotRecording", TIMEOUT_S)
        self.demos = None
        self.send("LIST_DEMOS")
        self.wait(lambda: self.demos is not None, "the demo listing", TIMEOUT_S)
        demo = next(d for d in self.demos if d["name"] == self.demo_name)
        bag = demo["recordings"][-1]["paths"][0]
        sub = rospy.Subscriber(TOPIC, String, lambda m: self.heard.append(m.data))
        self.send(f"START_REPLAY,{bag}")
        self.wait(lambda: self.in_state("Player_Replaying"), "Replaying", TIMEOUT_S)
        self.wait(lambda: self.in_state("Player_Stopped"), "the end of the replay", TIMEOUT_S)
        rospy.sleep(0.2)
        sub.unregister()
        expected = [f"Unit Test Message {i}" for i in range(1, 4)]
        ok = self.heard == expected
        (rospy.loginfo if ok else rospy.logerr)(
            f"Replay published {self.heard}; expected {expected}")
        rospy.loginfo("Unit test sequence completed." if ok else "Unit test FAILED.")
        return 0 if ok else 1
