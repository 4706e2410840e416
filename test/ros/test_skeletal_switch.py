"""The recorder's switch of the skeletal model against a real master (ros/skeletal_switch.py)."""
import queue

import pytest

pytestmark = pytest.mark.ros


def test_the_event_sent_as_the_node_is_enabled_reaches_the_statechart(rospy_node):
    """A node enabled the moment it is up sends person_found with its first frame, once: the
    switch must be connected to its events by then, or the demonstration waits in PersonLost
    for ever (a CI run of the quick demo did)."""
    from std_msgs.msg import String
    from std_srvs.srv import SetBool, SetBoolResponse

    from peppertrace.ros.skeletal_switch import RosSkeletalModelSwitch

    rospy = rospy_node
    posted = queue.Queue()
    switch = RosSkeletalModelSwitch("/test_switch/enable", "/test_switch/color",
                                    "/test_switch/events")
    switch.setup(lambda trigger, **kw: posted.put(trigger))
    # As the node: its events publisher made just before its service, the event sent at once.
    pub = rospy.Publisher("/test_switch/events", String, queue_size=10)

    def on_enable(req):
        pub.publish(String(data="person_found"))
        return SetBoolResponse(success=True, message="")

    srv = rospy.Service("/test_switch/enable", SetBool, on_enable)
    try:
        switch.enable(True)
        assert posted.get(timeout=5) == "person_found"
    finally:
        srv.shutdown()
        pub.unregister()
        switch.shutdown()
