"""Robot handlers: real child roslaunch processes against a real master."""
import os
import time

import pytest
from helpers import Posted

from peppertrace.core.interfaces import InterfaceError
from peppertrace.ros.robot import (ConfiguredRobotHandler, PepperRobotHandler, SimRobotHandler,
                                   make_robot_handler)

pytestmark = pytest.mark.ros
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def child_env(roscore):
    env = dict(roscore)
    env["PATH"] = os.path.join(REPO, ".venv", "bin") + os.pathsep + env.get("PATH", "")
    return env


def test_sim_connects_and_disconnects(roscore, rospy_node):
    posted = Posted()
    handler = SimRobotHandler({"stop_timeout_s": 5.0}, env=child_env(roscore))
    handler.setup(posted)
    handler.connect("sim", None)
    assert posted.next() == ("connected", {})
    assert handler.is_alive()
    with pytest.raises(InterfaceError, match="DISCONNECT first"):
        handler.connect("sim", None)
    proc = handler.proc
    t0 = time.monotonic()
    handler.disconnect()
    assert proc.returncode is not None and time.monotonic() - t0 < 10
    assert not handler.is_alive()
    time.sleep(0.3)
    assert posted.q.empty(), "a requested disconnect is not a lost robot"


def test_configured_handler_sends_sim_address_to_the_sim(roscore, rospy_node):
    posted = Posted()
    handler = make_robot_handler({"robot": "pepper"}, env=child_env(roscore))
    handler.setup(posted)
    with pytest.raises(InterfaceError, match="not connected"):
        handler.start_demonstrating()
    handler.connect("sim", "")
    try:
        assert posted.next() == ("connected", {})
        assert isinstance(handler.active, SimRobotHandler)
        handler.start_demonstrating()
        handler.stop_demonstrating()
    finally:
        handler.shutdown()
    assert not handler.is_alive()


def test_pepper_without_its_packages_fails_at_once_naming_them(roscore):
    handler = PepperRobotHandler({"pepper": {"network_interface": "lo"}}, env=child_env(roscore))
    t0 = time.monotonic()
    with pytest.raises(InterfaceError) as info:
        handler.connect("192.168.1.10", 9559)
    text = str(info.value)
    assert "naoqi_driver" in text and "pepper_dcm_bringup" in text
    assert "catkin workspace" in text and "CONNECT,sim" in text
    assert handler.proc is None and time.monotonic() - t0 < 5


def test_bad_address_is_refused_before_anything_starts(roscore):
    handler = make_robot_handler({"pepper": {"network_interface": "lo"}}, env=child_env(roscore))
    with pytest.raises(InterfaceError, match="neither an IPv4"):
        handler.connect("192.168.1.300", 9559)
    with pytest.raises(InterfaceError, match="outside 1..65535"):
        handler.connect("10.0.0.2", 99999)
    assert handler.active is None


def test_missing_network_interface_is_named(roscore):
    handler = PepperRobotHandler({"pepper": {"network_interface": "nosuch0"}},
                                 env=child_env(roscore))
    with pytest.raises(InterfaceError, match="network interface 'nosuch0' does not exist"):
        handler.connect("192.168.1.10", 9559)


def test_bring_up_that_dies_is_reported_as_a_lost_robot(roscore, rospy_node):
    posted = Posted()
    cfg = {"pepper": {"launch": "fake_pepper_bringup.launch", "requires": [],
                      "network_interface": "lo"}}
    handler = ConfiguredRobotHandler(cfg, env=child_env(roscore))
    handler.setup(posted)
    handler.connect("127.0.0.1", 9559)
    try:
        assert posted.next() == ("connected", {})
        trigger, kwargs = posted.next(timeout=20)
        assert trigger == "robot_lost"
        assert "Pepper's bring-up exited with code" in kwargs["reason"]
        assert not handler.is_alive()
    finally:
        handler.disconnect()


def test_sim_node_starts_whatever_python3_comes_first_on_path(roscore, rospy_node):
    """nodes/pepper_sim re-runs itself under a python that has rospy when PATH's has none."""
    env = dict(roscore)
    venv_bin = os.path.join(REPO, ".venv", "bin")
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep)
                                  if os.path.realpath(p) != os.path.realpath(venv_bin))
    env.pop("PYTHONPATH", None)
    posted = Posted()
    handler = SimRobotHandler({"stop_timeout_s": 5.0}, env=env)
    handler.setup(posted)
    handler.connect("sim", None)
    try:
        assert posted.next() == ("connected", {})
    finally:
        handler.disconnect()


def test_sim_node_refuses_a_bad_config_key(roscore):
    import subprocess
    out = subprocess.run(["rosrun", "peppertrace", "pepper_sim", "__name:=pepper_sim_badcfg",
                          "_rate:=50"], env=child_env(roscore), capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 2
    assert "unknown key 'rate'" in out.stdout + out.stderr
