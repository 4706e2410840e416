"""Arm commands as ALMotion calls, the prepare/restore sequences, and the NAOqi face's
services without qi (peppertrace.core.naoqi, peppertrace.io.naoqi_sim)."""
import time

import pytest

from peppertrace.core.command_rule import CommandRule
from peppertrace.core.naoqi import (MIN_FRACTION, MIN_TIME_S, NAOQI_CALLS, motion_call,
                                    prepare_plan, restore_plan, streaming_fraction,
                                    uses_only_listed_calls)
from peppertrace.core.pepper import ARM_JOINTS, JOINT_LIMITS, MAX_VELOCITY, REST_POSTURE
from peppertrace.core.robot_config import robot_config

LEFT = list(ARM_JOINTS[:5])
REST = [REST_POSTURE[n] for n in LEFT]


def naoqi_cfg(**values):
    return robot_config({"naoqi": values})["naoqi"]


def test_one_point_streams_with_the_fraction_that_arrives_on_time():
    target = list(REST)
    target[0] -= 0.367          # LShoulderPitch: 0.367 rad in 0.1 s = 3.67 rad/s = half of 7.34
    method, (names, angles, fraction) = motion_call(LEFT, [(target, 0.1)], REST)
    assert method == "setAngles" and names == LEFT and angles == target
    assert fraction == pytest.approx(0.5)


def test_the_slowest_needed_joint_sets_the_fraction_and_the_cap_holds():
    target = list(REST)
    target[0] -= 0.0734         # 10 % of LShoulderPitch's speed over 0.1 s
    target[4] += 0.8690         # 50 % of LWristYaw's (17.38 rad/s)
    assert streaming_fraction(LEFT, REST, target, 0.1) == pytest.approx(0.5)
    assert streaming_fraction(LEFT, REST, target, 0.1, cap=0.3) == 0.3
    assert streaming_fraction(LEFT, REST, REST, 0.1) == MIN_FRACTION      # nothing to move
    assert streaming_fraction(LEFT, REST, target, 0.0) == 1.0            # asked at once: capped


def test_several_points_are_one_angle_interpolation_with_increasing_times():
    points = [([REST[0] - 0.1 * k] + REST[1:], t) for k, t in ((1, 0.0), (2, 0.3), (3, 0.6))]
    method, (names, angle_lists, time_lists, absolute) = motion_call(LEFT, points, REST)
    assert method == "angleInterpolation" and absolute is True and names == LEFT
    assert angle_lists[0] == pytest.approx([REST[0] - 0.1, REST[0] - 0.2, REST[0] - 0.3])
    assert angle_lists[3] == [REST[3]] * 3
    assert time_lists == [[MIN_TIME_S, 0.3, 0.6]] * 5   # NAOqi refuses a time of 0


def test_nothing_to_send_is_no_call():
    assert motion_call(LEFT, [], REST) is None


def test_the_rule_then_the_mapping_never_exceeds_limits_or_speed():
    rule = CommandRule(1.0)
    rule.seed(dict(REST_POSTURE))
    wild = [9.0, -3.0, float(REST[2]), 0.5, 2.5]
    result = rule.apply(LEFT, [(wild, 0.01)])
    assert not result.refused
    method, args = motion_call(LEFT, result.points, REST)
    angles = args[1] if method == "setAngles" else [a[-1] for a in args[1]]
    for name, value in zip(LEFT, angles):
        low, high = JOINT_LIMITS[name]
        assert low <= value <= high
    if method == "setAngles":
        assert args[2] <= 1.0
    nan = rule.apply(LEFT, [([float("nan")] + REST[1:], 0.1)])
    assert nan.refused and nan.points == []


def test_prepare_sequence_in_documented_order_with_only_listed_calls():
    plan = prepare_plan(naoqi_cfg(posture="Stand"))
    steps = [(service, method) for _, service, method, _ in plan]
    assert steps == [
        ("ALMotion", "robotIsWakeUp"), ("ALMotion", "getStiffnesses"),
        ("ALAutonomousLife", "getState"), ("ALBasicAwareness", "isEnabled"),
        ("ALAutonomousLife", "setState"), ("ALBasicAwareness", "pauseAwareness"),
        ("ALMotion", "setBreathEnabled"), ("ALMotion", "setIdlePostureEnabled"),
        ("ALMotion", "wakeUp"), ("ALRobotPosture", "goToPosture"),
        ("ALMotion", "setStiffnesses")]
    assert [key for key, *_ in plan[:4]] == ["awake", "stiffness", "life", "awareness"]
    assert plan[4][3] == ("disabled",) and plan[-1][3] == (list(ARM_JOINTS), 1.0)
    assert uses_only_listed_calls(plan)


def test_prepare_steps_can_be_turned_off():
    plan = prepare_plan(naoqi_cfg(autonomous_life_state="", pause_awareness=False,
                                  breath_off=False, idle_posture_off=False, wake_up=False,
                                  arm_stiffness=0.8))
    assert [m for _, _, m, _ in plan] == ["getStiffnesses", "setStiffnesses"]
    assert plan[-1][3][1] == 0.8


def test_restore_undoes_what_prepare_changed():
    cfg = naoqi_cfg()
    asleep = restore_plan(cfg, {"life": "solitary", "awareness": True, "awake": False,
                                "stiffness": [0.0] * 10})
    assert [(s, m) for s, m, _ in asleep] == [
        ("ALMotion", "stopMove"), ("ALMotion", "rest"),
        ("ALMotion", "setIdlePostureEnabled"), ("ALMotion", "setBreathEnabled"),
        ("ALBasicAwareness", "resumeAwareness"), ("ALAutonomousLife", "setState")]
    assert asleep[-1][2] == ("solitary",)
    awake = restore_plan(cfg, {"life": "disabled", "awareness": False, "awake": True,
                               "stiffness": [0.5] * 10})
    assert [m for _, m, _ in awake] == ["stopMove", "setStiffnesses", "setIdlePostureEnabled",
                                        "setBreathEnabled"]
    assert awake[1][2] == (list(ARM_JOINTS), [0.5] * 10)
    assert uses_only_listed_calls(asleep) and uses_only_listed_calls(awake)


def test_bad_naoqi_config_is_refused_with_the_fix():
    with pytest.raises(ValueError, match="lost_timeout_s.*within 2 s"):
        naoqi_cfg(lost_timeout_s=2.5)
    with pytest.raises(ValueError, match="speed_fraction.*\\(0, 1\\]"):
        naoqi_cfg(speed_fraction=1.5)
    with pytest.raises(ValueError, match="rate_hz.*20..200 Hz"):
        naoqi_cfg(rate_hz=10.0)
    with pytest.raises(ValueError, match="naoqi: unknown key 'prot'"):
        naoqi_cfg(prot=9559)
    assert naoqi_cfg()["port"] == 9559


# --- the NAOqi face's services, called directly ---------------------------------------------
@pytest.fixture
def robot():
    from peppertrace.io.naoqi_sim import SimPepper
    r = SimPepper(awake=False, stiffness=0.0)
    yield r
    r.close()


def services(robot):
    from peppertrace.io.naoqi_sim import SERVICES
    return {cls.service: cls(robot) for cls in SERVICES}


def test_face_serves_every_listed_call_and_records_them(robot):
    s = services(robot)
    for service, methods in NAOQI_CALLS.items():
        for method in methods:
            assert callable(getattr(s[service], method)), (service, method)
    s["ALMotion"].robotIsWakeUp()
    assert robot.calls == [("ALMotion", "robotIsWakeUp", [])]


def test_face_arm_without_stiffness_does_not_move_and_limits_hold(robot):
    motion = services(robot)["ALMotion"]
    motion.setAngles("LShoulderPitch", 0.0, 1.0)
    time.sleep(0.1)
    assert motion.getAngles("LShoulderPitch", True) == [pytest.approx(REST_POSTURE["LShoulderPitch"])]
    assert robot.ignored == 1
    motion.wakeUp()
    motion.angleInterpolation(["LShoulderRoll"], [[3.0]], [[0.3]], True)   # blocks until done
    assert motion.getAngles("LShoulderRoll", True)[0] == pytest.approx(JOINT_LIMITS["LShoulderRoll"][1])
    assert robot.clamped == 1
    with pytest.raises(RuntimeError, match="finite"):
        motion.setAngles(["LElbowRoll"], [float("nan")], 0.5)
    assert motion.getLimits("LWristYaw")[0][2] == MAX_VELOCITY["LWristYaw"]


def test_face_judges_a_timed_trajectory_pose_by_pose_not_against_the_pose_it_has_now(robot):
    """A key pair (elbow yaw out of the collision zone, roll past 78 deg) is a legal pose, even
    while the arm's yaw is still inside the zone's yaw range: nothing may be clamped."""
    motion = services(robot)["ALMotion"]
    motion.wakeUp()
    motion.angleInterpolation(["LElbowYaw", "LElbowRoll"], [[-1.3], [-0.5]], [[0.4], [0.4]], True)
    assert robot.clamped == 0
    names = ["LElbowYaw", "LElbowRoll"]
    motion.angleInterpolation(names, [[-0.9, -0.4], [-1.2, -1.5]], [[0.3, 0.6], [0.3, 0.6]], True)
    assert robot.clamped == 0
    assert motion.getAngles(names, True) == [pytest.approx(-0.4), pytest.approx(-1.5)]
    # A key that is itself in the zone is still clamped.
    motion.angleInterpolation(names, [[-1.3], [-1.5]], [[0.6], [0.6]], True)
    assert robot.clamped == 1


def test_face_disabling_life_puts_the_robot_to_rest(robot):
    s = services(robot)
    s["ALMotion"].wakeUp()
    assert s["ALMotion"].robotIsWakeUp()
    s["ALAutonomousLife"].setState("disabled")
    assert not s["ALMotion"].robotIsWakeUp()
    assert s["ALMotion"].getStiffnesses("Arms") == [0.0] * 10
    with pytest.raises(RuntimeError, match="unknown state"):
        s["ALAutonomousLife"].setState("sleepy")


def test_face_plays_a_choregraphe_bezier_export(robot):
    motion = services(robot)["ALMotion"]
    motion.wakeUp()
    names, times, keys = [], [], []
    names.append("LElbowYaw")
    times.append([0.2, 0.4])
    keys.append([[-1.0, [3, -0.07, 0.0], [3, 0.07, 0.0]], [-0.5, [3, -0.07, 0.0], [3, 0.07, 0.0]]])
    names.append("RElbowYaw")
    times.append([0.2, 0.4])
    keys.append([[1.0, [3, -0.07, 0.0], [3, 0.07, 0.0]], [0.5, [3, -0.07, 0.0], [3, 0.07, 0.0]]])
    motion.angleInterpolationBezier(names, times, keys)
    assert motion.getAngles(names, True) == [pytest.approx(-0.5), pytest.approx(0.5)]


def test_the_recorder_config_may_name_naoqi():
    from peppertrace.core import recorder_config
    from peppertrace.core.config import check_config
    schema = {"robot": recorder_config.SCHEMA["robot"]}
    assert check_config({"robot": "naoqi"}, schema)["robot"] == "naoqi"
    with pytest.raises(ValueError, match="must be naoqi, pepper or sim"):
        check_config({"robot": "nao"}, schema)
