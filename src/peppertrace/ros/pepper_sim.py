"""`pepper_sim` node: a simulated Pepper behind pepper_dcm's arm, head and hand controller topics.

Thin shell around peppertrace.core.sim_controller: trajectories in, /joint_states out at
`rate_hz`, a latched JSON report of what was refused, clamped and speed-limited, and a stick
figure image. Its parameters are the keys of config/pepper_sim.yaml (private namespace).
"""
import json
import threading

import rospy
from sensor_msgs.msg import Image, JointState
from std_msgs.msg import Header, String
from trajectory_msgs.msg import JointTrajectory

from peppertrace.core.pepper import OTHER_JOINTS_AT_REST
from peppertrace.core.sim_controller import CONTROLLERS, JOINTS, SimController, TrajectoryRejected
from peppertrace.io import stick_figure
from peppertrace.ros.images import bgr_message

REPORT_MIN_INTERVAL_S = 0.2
# Controller -> its config key (config/pepper_sim.yaml).
TOPIC_KEYS = {"left": "left_command_topic", "right": "right_command_topic",
              "head": "head_command_topic", "left_hand": "left_hand_command_topic",
              "right_hand": "right_hand_command_topic"}


class PepperSim:
    def __init__(self, cfg):
        self.cfg = cfg
        self.lock = threading.Lock()
        self.ctl = SimController()
        # The hip and knee are published at rest: nothing commands them.
        still = [n for n in OTHER_JOINTS_AT_REST if n not in JOINTS]
        self.names = list(JOINTS) + still
        self.others = [OTHER_JOINTS_AT_REST[n] for n in still]
        self.state_pub = rospy.Publisher(cfg["joint_states_topic"], JointState, queue_size=10)
        self.report_pub = rospy.Publisher(cfg["report_topic"], String, queue_size=1, latch=True)
        self.figure_pub = None
        if cfg["stick_figure_rate_hz"] > 0:
            self.figure_pub = rospy.Publisher(cfg["stick_figure_topic"], Image, queue_size=1)
        self._reported = None
        self._reported_at = 0.0
        self._fk_warned = False
        self.subs = [rospy.Subscriber(cfg[TOPIC_KEYS[part]], JointTrajectory, self.on_command,
                                      callback_args=part, queue_size=20)
                     for part in CONTROLLERS]

    def on_command(self, msg, arm):
        now = rospy.get_time()
        points = [(p.time_from_start.to_sec(), p.positions) for p in msg.points]
        stamp = msg.header.stamp.to_sec()
        topic = self.cfg[TOPIC_KEYS[arm]]
        with self.lock:
            try:
                clamped = self.ctl.accept(msg.joint_names, points, now, start=stamp, arm=arm)
            except TrajectoryRejected as exc:
                rospy.logwarn("pepper_sim refused a trajectory on %s: %s (the joints keep "
                              "their current motion)", topic, exc)
                return
        if clamped:
            rospy.logwarn("pepper_sim clamped %d requested position(s) on %s to Pepper's joint "
                          "limits (the collision limit, the head pitch table)", clamped, topic)

    def publish_report(self, force=False):
        with self.lock:
            report = self.ctl.report()
        if not force and report == self._reported:
            return
        now = rospy.get_time()
        # speed_limited grows every step of a limited motion: a few updates a second tell
        # as much; anything else (a refusal, a clamp) goes out at once.
        only_speed = self._reported is not None and all(
            report[k] == self._reported[k] for k in report if k != "speed_limited")
        if only_speed and not force and now - self._reported_at < REPORT_MIN_INTERVAL_S:
            return
        self._reported, self._reported_at = report, now
        self.report_pub.publish(String(data=json.dumps(report, sort_keys=True)))

    def tick(self):
        now = rospy.get_time()
        with self.lock:
            pos, vel = self.ctl.step(now)
        msg = JointState()
        msg.header.stamp = rospy.Time.from_sec(now) if now else rospy.Time.now()
        msg.name = self.names
        msg.position = list(pos) + self.others
        msg.velocity = list(vel) + [0.0] * len(self.others)
        self.state_pub.publish(msg)
        self.publish_report()

    def draw(self, _event=None):
        if self.figure_pub is None or self.figure_pub.get_num_connections() == 0:
            return  # drawing costs CPU; nobody looks
        with self.lock:
            angles = self.ctl.positions_dict()
        if stick_figure.forward_kinematics_function() is None and not self._fk_warned:
            self._fk_warned = True
            rospy.logwarn("pepper_sim: peppertrace.core.pepper has no forward_kinematics yet; "
                          "the stick figure shows a notice instead")
        img = stick_figure.render_angles(angles, self.cfg["stick_figure_width"],
                                         self.cfg["stick_figure_height"])
        header = Header(stamp=rospy.Time.now(), frame_id="torso")
        self.figure_pub.publish(bgr_message(img, header))

    def spin(self):
        self.publish_report(force=True)
        timer = None
        if self.figure_pub is not None:
            timer = rospy.Timer(rospy.Duration(1.0 / self.cfg["stick_figure_rate_hz"]), self.draw)
        rate = rospy.Rate(self.cfg["rate_hz"])
        try:
            while not rospy.is_shutdown():
                self.tick()
                rate.sleep()
        except rospy.ROSInterruptException:
            pass
        finally:
            if timer is not None:
                timer.shutdown()
