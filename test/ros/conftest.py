"""ROS test fixtures beside test/conftest.py's roscore and rospy_node."""
import pytest

from system_watch import Watch


@pytest.fixture
def watch(rospy_node):
    """What a user and the robot see, heard on the fixture's master (system_watch.Watch)."""
    w = Watch(rospy_node)
    yield w
    w.close()
