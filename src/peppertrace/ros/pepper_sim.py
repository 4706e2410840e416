"""`pepper_sim` node: a simulated Pepper behind pepper_dcm's arm, head and hand controller topics.

Thin shell around peppertrace.core.sim_controller: trajectories in, /joint_states out at
`rate_hz`, a latched JSON report of what was refused, clamped and speed-limited, and a stick
figure image. Its parameters are the keys of config/pepper_sim.yaml (private namespace).
"""
import collections
import json
import math
import threading
import time
import warnings

import rospy
from sensor_msgs.msg import Image, JointState
from std_msgs.msg import Header, String

from peppertrace.core.pepper import OTHER_JOINTS_AT_REST
from peppertrace.core.sim_controller import CONTROLLERS, JOINTS, SimController, TrajectoryRejected
from peppertrace.io import stick_figure
from peppertrace.ros.images import bgr_message
from peppertrace.ros.sim_wire import FixedNamesJointState, TrajectoryCommand

REPORT_MIN_INTERVAL_S = 0.2
# Controller -> its config key (config/pepper_sim.yaml).
TOPIC_KEYS = {"left": "left_command_topic", "right": "right_command_topic",
              "head": "head_command_topic", "left_hand": "left_hand_command_topic",
              "right_hand": "right_hand_command_topic"}
CLAMP_WARN_INTERVAL_S = 1.0


def synchronous_publisher(topic, msg_class):
    """A publisher that writes each small message to its subscribers in the caller's thread.

    rospy's queued publisher hands every message to one thread per subscriber: at 50 Hz those
    wake-ups cost more than the simulation. A joint state is a few hundred bytes that a local
    socket takes at once, so there is nothing to queue; rospy warns about queue_size=None
    because a slow subscriber then blocks the caller, which a small message never does.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SyntaxWarning)
        return rospy.Publisher(topic, msg_class, queue_size=None)


class PepperSim:
    def __init__(self, cfg):
        self.cfg = cfg
        self.lock = threading.Lock()
        self.ctl = SimController()
        # The hip and knee are published at rest: nothing commands them.
        still = [n for n in OTHER_JOINTS_AT_REST if n not in JOINTS]
        self.names = list(JOINTS) + still
        self.others = [OTHER_JOINTS_AT_REST[n] for n in still]
        self.state_pub = synchronous_publisher(cfg["joint_states_topic"], JointState)
        self.report_pub = rospy.Publisher(cfg["report_topic"], String, queue_size=1, latch=True)
        self.figure_pub = None
        if cfg["stick_figure_rate_hz"] > 0:
            self.figure_pub = rospy.Publisher(cfg["stick_figure_topic"], Image, queue_size=1)
        # One message, refilled each tick (publish serialises it at once): 50 of them a second.
        self._state = FixedNamesJointState(self.names)
        self._zeros = [0.0] * len(self.others)
        self._clamped_untold, self._clamp_told_at = 0, -math.inf
        self._reported = None
        self._reported_at = 0.0
        self._news = False   # a refusal or a clamp not yet in the report
        self._fk_warned = False
        self._inbox = collections.deque()   # (time received, command, controller)
        # rospy.get_time builds Time objects each call: a quarter of this node's CPU at 50
        # ticks and 150 commands a second. On the wall clock time.time() is the same number.
        self.clock = time.time if rospy.rostime.is_wallclock() else rospy.get_time
        # JointTrajectory connections, read into only what the controllers take.
        self.subs = [rospy.Subscriber(cfg[TOPIC_KEYS[part]], TrajectoryCommand, self.on_command,
                                      callback_args=part, queue_size=20)
                     for part in CONTROLLERS]

    def on_command(self, msg, arm):
        """Note the command and when it came; the next tick takes it (_take_commands)."""
        self._inbox.append((self.clock(), msg, arm))

    def _take_commands(self):
        """The commands received since the last tick, in the order they came, each at the
        time it came: the same plans as taking each on arrival (positions change only in a
        tick's step), with the work in this one thread. Five receiving threads, each
        simulating its own command, woke together 30 times a second and contended for the
        GIL: that cost more than the simulation. Under self.lock; returns what to log."""
        refused, clamps = [], []
        inbox = self._inbox
        while inbox:
            now, msg, arm = inbox.popleft()
            try:
                clamped = self.ctl.accept(msg.joint_names, msg.timed_points, now,
                                          start=msg.stamp, arm=arm)
            except TrajectoryRejected as exc:
                refused.append((arm, exc))
                continue
            if clamped:
                clamps.append((arm, clamped))
        self._news = self._news or bool(refused or clamps)
        return refused, clamps

    def _tell(self, refused, clamps):
        for arm, exc in refused:
            rospy.logwarn("pepper_sim refused a trajectory on %s: %s (the joints keep their "
                          "current motion)", self.cfg[TOPIC_KEYS[arm]], exc)
        for arm, clamped in clamps:
            self._warn_clamped(clamped, self.cfg[TOPIC_KEYS[arm]])

    def _warn_clamped(self, clamped, topic):
        """At most one warning a second (a stream of 30 clamped commands a second would cost
        more in logging than in simulating); the count says how many were clamped."""
        self._clamped_untold += clamped
        now = time.monotonic()
        if now - self._clamp_told_at >= CLAMP_WARN_INTERVAL_S:
            rospy.logwarn("pepper_sim clamped %d requested position(s) on %s to Pepper's joint "
                          "limits (the collision limit, the head pitch table)%s",
                          self._clamped_untold, topic,
                          "" if self._clamp_told_at == -math.inf else " in the last second")
            self._clamped_untold, self._clamp_told_at = 0, now

    def publish_report(self, force=False):
        now = self.clock()
        # The counts of commands received, accepted and speed-limited grow with every
        # command (150 a second): a few updates a second tell as much, and a report each
        # tick (JSON, latched) was a quarter of this node's CPU. A refusal or a clamp (news,
        # which only a command brings) goes out at once.
        if not force and not self._news and now - self._reported_at < REPORT_MIN_INTERVAL_S:
            return
        with self.lock:
            report = self.ctl.report()
            self._news = False
        if not force and report == self._reported:
            return
        self._reported, self._reported_at = report, now
        self.report_pub.publish(String(data=json.dumps(report, sort_keys=True)))

    def tick(self):
        now = self.clock()
        told = None
        with self.lock:
            if self._inbox:
                told = self._take_commands()
            pos, vel = self.ctl.step_lists(now)
        if told:
            self._tell(*told)
        msg = self._state
        if now:   # the stamp set in place: a new Time a tick cost more than the rest of it
            stamp = msg.header.stamp
            stamp.secs = int(now)
            stamp.nsecs = int((now - stamp.secs) * 1e9)
        else:
            msg.header.stamp = rospy.Time.now()
        msg.position = pos + self.others
        msg.velocity = vel + self._zeros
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
        period = 1.0 / self.cfg["rate_hz"]
        due = time.monotonic()
        try:
            while not rospy.is_shutdown():
                self.tick()
                # Ticks on a fixed grid, one plain sleep each (rospy.Rate asks the ROS clock
                # several times a tick); a late tick does not make the next ones crowd.
                due = max(due + period, time.monotonic() - period)
                time.sleep(max(0.0, due - time.monotonic()))
        finally:
            if timer is not None:
                timer.shutdown()
