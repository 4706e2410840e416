"""The spec's recorder unit test as a rostest node (results in rostest's XML)."""
import unittest

import rospy
import rostest

from peppertrace.ros.recorder_stub import Stub
from peppertrace.core import topics


class RecorderUnitTest(unittest.TestCase):
    def test_record_and_replay_three_messages(self):
        stub = Stub(topics.GUI_COMMANDS, topics.STATE, topics.RECORDINGS, "unit_test")
        self.assertEqual(stub.run(), 0)
        self.assertEqual(stub.heard, [f"Unit Test Message {i}" for i in (1, 2, 3)])


def main():
    rospy.init_node("recorder_unit_test")
    rostest.rosrun("peppertrace", "recorder_unit_test", RecorderUnitTest)
    return 0
