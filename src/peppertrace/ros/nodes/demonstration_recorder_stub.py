"""demonstration_recorder_stub node executable (peppertrace.ros.recorder_stub)."""
import sys

import rospy

from peppertrace.ros.recorder_client import StepFailed
from peppertrace.ros.recorder_stub import Stub
from peppertrace.core import topics


def main():
    rospy.init_node("demonstration_recorder_stub")
    stub = Stub(rospy.get_param("~commands_topic", topics.GUI_COMMANDS),
                rospy.get_param("~state_topic", topics.STATE),
                rospy.get_param("~demos_topic", topics.RECORDINGS),
                rospy.get_param("~demo_name", "unit_test"))
    try:
        return stub.run()
    except (StepFailed, StopIteration, KeyError, IndexError) as exc:
        rospy.logerr(f"Unit test FAILED: {exc}")
        return 1


if __name__ == "__main__":
    sys.exit(main())
