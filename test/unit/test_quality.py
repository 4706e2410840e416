"""The quality report's figures against values worked out by hand on synthetic motions."""
import math

import numpy as np
import pytest

from peppertrace.core.gesture import motion_from_samples
from peppertrace.core.quality import ldlj, quality, sparc
from peppertrace.core.trajectory import minimum_jerk

LEFT = ["LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw"]


def min_jerk(amplitude, duration, rate=200.0):
    t = np.linspace(0.0, duration, int(round(duration * rate)) + 1)
    return t, minimum_jerk(0.0, amplitude, duration, t)


def test_ldlj_of_a_minimum_jerk_move_is_minus_ln_204_8():
    # v = 30 A/T s^2 (1-s)^2, peak 1.875 A/T; jerk = 30 A/T^3 (2 - 12 s + 12 s^2), whose
    # square integrates to 720 A^2 / T^5: T^3 / v_peak^2 * 720 A^2 / T^5 = 720 / 3.515625.
    for amplitude, duration in ((1.0, 1.0), (0.3, 2.5)):
        assert ldlj(*min_jerk(amplitude, duration)) == pytest.approx(-math.log(204.8), rel=0.01)


def test_jerkier_motion_scores_lower_and_still_joints_score_none():
    t, q = min_jerk(1.0, 2.0)
    shaky = q + 0.02 * np.sin(2 * np.pi * 6 * t)
    assert ldlj(t, shaky) < ldlj(t, q) - 1
    assert sparc(t, shaky) < sparc(t, q)
    assert ldlj(t, np.zeros_like(t)) is None and sparc(t, np.zeros_like(t)) is None
    # SPARC does not depend on the size or the length of the move.
    assert sparc(*min_jerk(0.2, 1.0)) == pytest.approx(sparc(*min_jerk(1.0, 3.0)), abs=0.05)


def synthetic():
    """Left arm at 10 Hz, 0.0-0.9 s and 2.0-2.9 s (nobody tracked in between).

    LShoulderPitch: 0.5, one step of 0.367 rad in 0.1 s at 0.5 s (3.67 rad/s = half its
    7.34 rad/s maximum), then at its upper limit 2.08567 from 2.5 s on. LShoulderRoll at its
    lower limit 0.00873 in the very first command only.
    """
    times = np.round(np.concatenate([np.arange(0, 10), np.arange(20, 30)]) * 0.1, 6)
    samples = []
    for t in times:
        pitch = 0.5 if t < 0.5 else 0.867
        if t >= 2.5:
            pitch = 2.08567
        elif t >= 2.0:
            pitch = 0.9 + 0.05 * (t - 2.0)
        roll = 0.00873 if t == 0 else 0.3
        samples.append((100.0 + t, LEFT, [pitch, roll, -1.2, -0.5, 0.0]))
    return motion_from_samples(samples)


def test_figures_of_a_synthetic_demonstration():
    q = quality(synthetic(), speed_fraction=0.5)
    assert q["duration_s"] == pytest.approx(2.9)
    assert q["commands"] == 20
    # One gap of 1.1 s where 0.1 s was due: 1.0 s of 2.9 s untracked.
    assert q["tracked_share"] == pytest.approx(1 - 1.0 / 2.9)
    assert q["tracked_share_per_arm"] == {"left": pytest.approx(1 - 1.0 / 2.9)}
    # At a limit: the first command (roll) and the five from 2.5 s (pitch).
    assert q["clamped_commands"] == 6
    assert q["clamped_times_s"] == pytest.approx([0.0, 2.5, 2.6, 2.7, 2.8, 2.9])
    # The step at 0.5 s is at the limit; the jump to the limit at 2.5 s (0.86 rad in 0.1 s)
    # is over it.
    assert q["speed_limited_times_s"] == pytest.approx([0.5, 2.5])
    assert q["speed_limited_commands"] == 2
    pitch = q["joints"]["LShoulderPitch"]
    assert pitch["min"] == pytest.approx(0.5) and pitch["max"] == pytest.approx(2.08567)
    # The biggest step: 0.92 at 2.4 s to the limit at 2.5 s.
    assert pitch["max_speed_rad_s"] == pytest.approx((2.08567 - 0.92) / 0.1)
    # Each command holds until the next: four gaps of 0.1 s at the limit out of 2.9 s.
    assert pitch["time_at_limit_share"] == pytest.approx(0.4 / 2.9)
    roll = q["joints"]["LShoulderRoll"]
    assert roll["time_at_limit_share"] == pytest.approx(0.1 / 2.9)
    assert q["joints"]["LWristYaw"]["max_speed_rad_s"] == 0.0
    assert q["smoothness_ldlj"]["LWristYaw"] is None
    assert q["smoothness_ldlj"]["LShoulderPitch"] < -5


def test_frame_counts_win_over_gaps_when_the_recording_has_them():
    q = quality(synthetic(), 0.5, frames={"frames": 40, "tracked_frames": 30})
    assert q["tracked_share"] == pytest.approx(0.75)
    assert "frames" in q["tracked_share_method"]


def test_each_arm_in_its_own_message_still_counts_one_command():
    """A recorder stamps the two arms' messages on receipt, a few ms apart."""
    right = ["RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"]
    samples = []
    for k in range(30):
        t = k / 15
        # Both arms at a limit in command 10 (LShoulderRoll, RShoulderRoll at 0.00873 / -0.00873).
        roll = 0.00873 if k == 10 else 0.3
        samples.append((t, LEFT, [0.5, roll, -1.2, -0.5, 0.0]))
        samples.append((t + 0.004, right, [0.5, -roll, 1.2, 0.5, 0.0]))
    q = quality(motion_from_samples(samples), 0.5)
    assert q["commands"] == 30
    assert q["clamped_commands"] == 1
    assert q["tracked_share"] == pytest.approx(1.0)
    assert q["tracked_share_per_arm"] == {"left": 1.0, "right": 1.0}


def test_commands_are_counted_by_their_stamp_when_the_arms_arrive_apart(tmp_path):
    """A recorder stamps each arm's message on receipt; under load the two arms of one command
    arrive far apart and a corner waypoint adds a point to one arm only. The skeletal model
    stamps both arms' messages of a command with its camera frame, so the stamps count them."""
    import rosbag
    import rospy
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    from peppertrace.core.pepper import LEFT_ARM_JOINTS, REST_POSTURE, RIGHT_ARM_JOINTS
    from peppertrace.ros.gesture_source import motion_of_paths

    def message(names, stamp, points):
        msg = JointTrajectory(joint_names=list(names))
        msg.header.stamp = rospy.Time.from_sec(stamp)
        for k in range(points):
            msg.points.append(JointTrajectoryPoint(
                positions=[REST_POSTURE[n] for n in names],
                time_from_start=rospy.Duration.from_sec(0.05 * (k + 1))))
        return msg

    path = tmp_path / "arms.bag"
    with rosbag.Bag(str(path), "w") as bag:
        for k in range(10):
            frame = 100.0 + k / 30
            received = 200.0 + k / 30
            bag.write("/left", message(LEFT_ARM_JOINTS, frame, 2 if k == 4 else 1),
                      rospy.Time.from_sec(received))
            if k < 9:    # the stop cut the last command's right arm
                bag.write("/right", message(RIGHT_ARM_JOINTS, frame, 1),
                          rospy.Time.from_sec(received + (0.03 if k % 2 else 0.001)))
    motion, _ = motion_of_paths([path])
    assert motion.commands == 10
    assert quality(motion, 0.5)["commands"] == 10


def test_commands_of_parts_received_apart_are_counted_once_each_and_never_merged():
    """58 commands at 30 Hz: both arms' messages received up to 14 ms apart (under half a
    period), command 20 delayed 25 ms on its way (8 ms before command 21), the head missing from two of them and a stop that cut the right arm's last
    message; an extra head message alone, later, is a command of its own."""
    from peppertrace.core.quality import command_times
    rng = np.random.default_rng(3)
    frames = np.arange(58) / 30.0
    left = frames + rng.uniform(0, 0.004, 58)
    right = frames[:-1] + rng.uniform(0.010, 0.014, 57)
    head = np.delete(frames, [10, 40]) + rng.uniform(0, 0.014, 56)
    head = np.append(head, frames[-1] + 0.2)
    for part in (left, right, head):
        part[np.abs(part - frames[20]) < 0.016] += 0.025
    tracks = {"LShoulderPitch": (left, np.zeros(58)), "RShoulderPitch": (right, np.zeros(57)),
              "HeadYaw": (head, np.zeros(57))}
    times = command_times(tracks)
    assert len(times) == 59
    assert np.all(np.diff(times) > 0)


def test_a_part_received_late_or_a_burst_of_two_commands_counts_right():
    """A loaded machine: the head of command 7 received 22 ms late (over half a 30 Hz period,
    which the old rule made a command of its own); the skeletal model's frame queue catching
    up sends commands 12 and 13 only 4 ms apart, each with its head (two commands, not one).
    The left arm misses command 30 (not tracked): the head alone there is a command."""
    from peppertrace.core.quality import command_times
    frames = np.arange(40) / 30.0
    frames[13] = frames[12] + 0.004
    left = np.delete(frames, [30])
    head = frames + 0.003
    head[7] += 0.022
    right = frames[:-1] + 0.002      # a stop cut the right arm's last message
    tracks = {"LShoulderPitch": (left, np.zeros(39)), "RShoulderPitch": (right, np.zeros(39)),
              "HeadYaw": (head, np.zeros(40))}
    times = command_times(tracks)
    assert len(times) == 40
    assert np.all(np.diff(times) > 0)
