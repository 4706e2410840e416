"""Robot-side config: defaults, unknown keys and wrong types are refused with the fix."""
import pytest

from peppertrace.core.robot_config import (fill_placeholders, pepper_sim_config, robot_config)


def test_defaults():
    cfg = pepper_sim_config({})
    assert cfg["rate_hz"] == 50.0 and cfg["joint_states_topic"] == "/joint_states"
    assert cfg["left_command_topic"] == "/pepper_dcm/LeftArm_controller/command"
    rc = robot_config(None)
    assert rc["robot"] == "pepper" and "naoqi_driver" in rc["pepper"]["requires"]


def test_overrides_and_int_for_float():
    cfg = pepper_sim_config({"rate_hz": 100, "stick_figure_rate_hz": 0})
    assert cfg["rate_hz"] == 100.0 and isinstance(cfg["rate_hz"], float)
    rc = robot_config({"pepper": {"network_interface": "wlan0"}})
    assert rc["pepper"]["network_interface"] == "wlan0"
    assert rc["pepper"]["launch"] == "pepper_robot.launch"   # the rest keeps its defaults


@pytest.mark.parametrize("values, words", [
    ({"rate": 50}, "unknown key 'rate' \\(did you mean 'rate_hz'\\?\\).*valid keys are"),
    ({"rate_hz": "fast"}, "'rate_hz' must be a number"),
    ({"rate_hz": 0}, "must be a finite number above 0"),
    ({"rate_hz": float("nan")}, "finite number"),
    ({"stick_figure_width": 10}, "at least 40x40"),
    ({"stick_figure_width": True}, "'stick_figure_width' must be an integer"),
])
def test_bad_sim_config(values, words):
    with pytest.raises(ValueError, match=words):
        pepper_sim_config(values)


def test_bad_robot_config():
    with pytest.raises(ValueError, match="pepper: unknown key 'lanch' \\(did you mean 'launch'"):
        robot_config({"pepper": {"lanch": "x.launch"}})
    with pytest.raises(ValueError, match="sim: key 'requires' must be a list"):
        robot_config({"sim": {"requires": "naoqi_driver"}})


def test_another_robot_is_a_new_section():
    rc = robot_config({"robot": "nao", "nao": {"package": "nao_bringup", "launch": "nao.launch",
                                               "args": {"nao_ip": "{ip}"}}})
    assert rc["nao"]["package"] == "nao_bringup" and rc["nao"]["requires"] == []


def test_placeholders():
    args = fill_placeholders({"robot_ip": "{ip}", "robot_port": "{port}",
                              "network_interface": "{network_interface}", "x": "tcp://{ip}:{port}"},
                             "10.0.0.2", 9559, "eth1")
    assert args == ["robot_ip:=10.0.0.2", "robot_port:=9559", "network_interface:=eth1",
                    "x:=tcp://10.0.0.2:9559"]
