"""Replay (spec 5.3: START_REPLAY / STOP_REPLAY): republishes recorded topics at their timing.

Read with the rosbag API and published with rospy in a thread (not `rosbag play`), because
arm, head and hand commands must be checked, preceded by a lead-in from the current pose, and
stoppable between any two samples. A recording of /joint_states only is turned into one
command stream per arm. /joint_states itself is never republished: the robot owns it.
Every command to the robot goes through the one command rule (core.replay_safety); other
JointTrajectory topics, the recorder's own commands and outputs are not republished
(core.replay.topic_plan), and the log says which were skipped and why.
A RealSense camera recording (an old ROS 1 .bag, e.g. chosen with the GUI's BROWSE) is played
as the camera: colour, aligned depth and CameraInfo on the camera topics, at the recorded
pace, so the skeletal model imitates it as it would the live camera.
"""
import heapq
import threading
import time
from pathlib import Path

import rosbag
import rospy
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from peppertrace.core import recordings as lib
from peppertrace.core.interfaces import InterfaceError, Player
from peppertrace.core.pepper import ARM_JOINTS
from peppertrace.core.record_topics import PART_COMMAND_ROLES, topic_roles
from peppertrace.core.replay import (ARMS, TRAJECTORY, Recording, arm_vectors, replay_source,
                                     topic_plan)
from peppertrace.core.replay_safety import PARTS, ReplaySafety
from peppertrace.ros.bag_info import bag_summary
from peppertrace.ros.player_io import trajectory_first, wait_for_subscribers
from peppertrace.ros.camera_publisher import CameraPublisher
from peppertrace.ros.camera_replay import check_no_live_camera, play_camera_recording
from peppertrace.ros.realsense_bag import is_realsense_recording

COMPONENT = "Player"


def _quiet(level, component, text):
    pass


class BagPlayer(Player):
    """`data_dir`, `topics` (role -> name, as the data logger) and the replay's safety settings.

    `speed_fraction`: lead-in speed as a fraction of each joint's maximum;
    `replay_speed_fraction`: speed limit on replayed arm commands; `rate_hz`: lead-in rate;
    `extra_roots`: folders besides data_dir that START_REPLAY may read; `command_topics`:
    robot command topics besides the arm ones that are replayed through the rule;
    `never_replay`: topics never republished (the recorder's own commands and outputs).
    """

    def __init__(self, data_dir, topics=None, display=None, speed_fraction=0.2,
                 replay_speed_fraction=1.0, rate_hz=50.0, min_lead_in_s=1.0,
                 pose_max_age_s=1.0, connect_wait_s=1.0, extra_roots=(), command_topics=(),
                 never_replay=()):
        self.data_dir = Path(data_dir).expanduser()
        self.extra_roots = [str(r) for r in extra_roots]
        self.command_topics = set(command_topics)
        self.never_replay = set(never_replay)
        self.roles = topic_roles(topics)
        # Every part's controller topic: the arms, the head and the hands (PARTS).
        self.arm_topics = {"left": self.roles["left_arm_command"],
                           "right": self.roles["right_arm_command"],
                           **{p: self.roles[r] for p, r in PART_COMMAND_ROLES.items()}}
        self.joint_states_topic = self.roles["joint_states"]
        self.display = display or _quiet
        self.speed_fraction = speed_fraction
        self.replay_speed_fraction = replay_speed_fraction
        self.rate_hz = rate_hz
        self.min_lead_in_s = min_lead_in_s
        self.pose_max_age_s = pose_max_age_s
        self.connect_wait_s = connect_wait_s
        self.post = None
        self._heard = {}            # names -> (monotonic time, latest /joint_states with them)
        self._pose_lock = threading.Lock()
        self._thread = None
        self._stop = threading.Event()
        self._arm_pubs = {}
        self._replay_pubs = []      # the last bag replay's own publishers (not the arms')
        self._sub = None
        self._camera = None         # camera replays' CameraPublisher, kept once made

    # --- Component -------------------------------------------------------------------
    def setup(self, post):
        super().setup(post)
        self._sub = rospy.Subscriber(self.joint_states_topic, JointState, self._on_joint_states,
                                     queue_size=1)

    def shutdown(self):
        self.stop()
        self._release_replay_pubs()
        arm_pubs, self._arm_pubs = self._arm_pubs, {}
        for pub in arm_pubs.values():
            pub.unregister()
        if self._sub is not None:
            self._sub.unregister()
            self._sub = None
        if self._camera is not None:
            self._camera.close()
            self._camera = None

    def _on_joint_states(self, msg):
        now = time.monotonic()
        # Read only when a replay starts (current_pose), heard 50 times a second: kept as
        # it came, one message per set of names (a robot may publish its parts apart).
        with self._pose_lock:
            self._heard[tuple(msg.name)] = (now, msg)

    def current_pose(self):
        """{part: vector} of the parts heard on /joint_states within pose_max_age_s."""
        now = time.monotonic()
        with self._pose_lock:
            heard = sorted(self._heard.values(), key=lambda e: e[0])
        pose = {}
        for t, msg in heard:            # the newest reading of each part wins
            if now - t <= self.pose_max_age_s:
                pose.update(arm_vectors(msg.name, msg.position, PARTS))
        return pose

    # --- Player ----------------------------------------------------------------------
    def resolve(self, what):
        """A bag path, a demo name (its newest recording), `<demo>/demo_<N>`, or a demo folder.

        Relative paths are taken inside data_dir; absolute and `~` paths must lie inside
        data_dir or one of `extra_roots` (replay.extra_roots).
        """
        if not isinstance(what, str) or not what.strip():
            raise InterfaceError("nothing to replay: use START_REPLAY,<bag path, demo name or "
                                 "demo/demo_N>")
        what = what.strip()
        try:
            return self._resolve(what)
        except OSError as exc:
            raise InterfaceError(f"cannot read {what[:80]!r} ({exc.strerror or exc}): name a "
                                 "demo, or send LIST_DEMOS to see the recordings") from None

    def _resolve(self, what):
        if what.endswith(".bag") or what.endswith(".bag.active"):
            path = replay_source(self.data_dir, self.extra_roots, what)
            if what.endswith(".active") or (not path.exists() and _active(path).exists()):
                raise InterfaceError(f"{path} was not closed by its recorder: restart the "
                                     "recorder (it reindexes such bags) or run `rosbag reindex`")
            if not path.is_file():
                raise InterfaceError(f"there is no bag {path}: check the path, or send "
                                     "LIST_DEMOS to see the recordings")
            return self._recording([path], str(path))
        if what.startswith("/") or what.startswith("~"):
            directory = replay_source(self.data_dir, self.extra_roots, what)
            if not directory.is_dir():
                raise InterfaceError(f"there is no bag or demo folder {directory}: check the "
                                     "path, or send LIST_DEMOS to see the recordings")
            recs = [r for r in lib.recordings_in(directory) if not r.active]
            if not recs:
                raise InterfaceError(f"{directory} holds no complete recording "
                                     "(demo_<N>_<what>.bag): record one first")
            return self._recording(recs[-1].paths, str(directory / f"demo_{recs[-1].index}"))
        name, index = lib.parse_ref(what)
        rec = lib.latest_recording(self.data_dir, name, index)
        if rec is None:
            raise InterfaceError(f"there is no recording {what!r} in {self.data_dir}: send "
                                 "LIST_DEMOS to see the recordings")
        return self._recording(rec.paths, rec.ref)

    def _recording(self, paths, name):
        topics, types, starts, ends = set(), {}, [], []
        for p in paths:
            try:
                info = bag_summary(p)
            except Exception as e:  # noqa: BLE001 -- any rosbag failure means unreadable
                raise InterfaceError(f"cannot read {p} ({e}): it is not a complete bag; "
                                     "try `rosbag reindex` on it or choose another") from None
            topics.update(info["topics"])
            types.update(info["types"])
            if info["start"] is not None:
                starts.append(info["start"])
                ends.append(info["end"])
        if not starts:
            raise InterfaceError(f"{name} holds no messages: choose another recording")
        if len(paths) == 1 and is_realsense_recording(topics):
            check_no_live_camera(self.roles["color"])
            return Recording(paths=[str(paths[0])], topics=sorted(topics), commands_arms=False,
                             duration=max(ends) - min(starts), name=name,
                             camera_recording=True)
        arm_topics = {a: t for a, t in self.arm_topics.items() if types.get(t) == TRAJECTORY}
        command_topics = sorted(t for t in self.command_topics if types.get(t) == TRAJECTORY
                                and t not in arm_topics.values())
        from_joint_states = (not arm_topics and not command_topics
                             and self.joint_states_topic in topics)
        return Recording(paths=[str(p) for p in paths], topics=sorted(topics),
                         commands_arms=bool(arm_topics or command_topics) or from_joint_states,
                         duration=max(ends) - min(starts), name=name, arm_topics=arm_topics,
                         from_joint_states=from_joint_states, command_topics=command_topics)

    def start(self, recording, arms=True):
        """Replay `recording`; `arms=False` leaves the arm commands out (no robot connected)."""
        if self._thread is not None and self._thread.is_alive():
            raise InterfaceError("already replaying: send STOP_REPLAY first")
        drive_arms = bool(arms and recording.commands_arms)
        q_now = {}
        if drive_arms:
            q_now = self.current_pose()
            arms_needed = (set(recording.arm_topics)
                           if recording.arm_topics and not recording.command_topics else set(ARMS))
            missing = arms_needed - set(q_now)
            if missing:
                raise InterfaceError(
                    f"the pose of {', '.join(sorted(missing))} is unknown (no "
                    f"{self.joint_states_topic} in the last {self.pose_max_age_s:g} s): connect "
                    "the robot before replaying arm motion")
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, args=(recording, drive_arms, q_now),
                                        name="bag-player", daemon=True)
        self._thread.start()

    def stop(self):
        """Stop between two samples; the arms hold the last commanded pose."""
        self._stop.set()
        thread = self._thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(2.0)
        self._thread = None

    def is_playing(self):
        return self._thread is not None and self._thread.is_alive()

    # --- the replay thread -----------------------------------------------------------
    def _run(self, recording, drive_arms, q_now):
        bags = []
        try:
            self._release_replay_pubs()
            if recording.camera_recording:
                finished = self._play_camera(recording)
            else:
                bags = [rosbag.Bag(p) for p in recording.paths]
                finished = self._play(recording, bags, drive_arms, q_now)
        except Exception as e:  # noqa: BLE001 -- the user must hear why, the node goes on
            self.display("ERROR", COMPONENT, f"replay of {recording.name} stopped: {e}: check "
                         "the bag with `rosbag info`")
            finished = True
        finally:
            for bag in bags:
                bag.close()
        if finished and self.post is not None:
            self.post("replay_finished")

    def _play(self, recording, bags, drive_arms, q_now):
        types = {}
        for bag in bags:
            for topic, info in bag.get_type_and_topic_info().topics.items():
                types.setdefault(topic, info.msg_type)
        plan = topic_plan(types, recording.arm_topics if drive_arms else {},
                          self.command_topics | set(self.arm_topics.values()), self.never_replay,
                          self.joint_states_topic, drive_arms)
        skipped = [f"{t} ({why})" for t, (action, why) in plan.items() if action == "skip"]
        if skipped:
            self.display("WARN", COMPONENT, f"{recording.name}: not replaying " +
                         "; ".join(skipped))
        pubs = {}
        for bag in bags:
            for topic in bag.get_type_and_topic_info().topics:
                if topic in pubs or plan[topic][0] not in ("publish", "command"):
                    continue
                _, msg, _, header = next(bag.read_messages(topics=[topic],
                                                           return_connection_header=True))
                latch = header.get("latching", header.get(b"latching")) in ("1", b"1")
                pubs[topic] = rospy.Publisher(topic, type(msg), queue_size=100,
                                              latch=latch and plan[topic][0] == "publish")
                self._replay_pubs.append(pubs[topic])
        safety = None
        if drive_arms:
            arms = list(recording.arm_topics) or list(ARMS)
            for arm in arms:
                if arm not in self._arm_pubs:
                    # The rule counts each command's speed from the one before: a command
                    # dropped from a full queue would make its successor a jump.
                    self._arm_pubs[arm] = rospy.Publisher(self.arm_topics[arm], JointTrajectory,
                                                          queue_size=200)
            pubs.update({f"arm:{a}": self._arm_pubs[a] for a in arms})
            pose = {j: float(v) for arm, q in q_now.items() for j, v in zip(PARTS[arm], q)}
            safety = ReplaySafety(self.replay_speed_fraction, self.speed_fraction, pose)
        wait_for_subscribers(pubs, self.connect_wait_s, self._stop)
        if self._stop.is_set():
            return False
        try:
            return self._stream(recording, bags, plan, pubs, safety)
        finally:
            note = safety.summary(recording.duration) if safety is not None else None
            if note:
                self.display("WARN", COMPONENT, f"{recording.name}: {note}")

    def _release_replay_pubs(self):
        """Unregister the last replay's publishers: the next replay may carry one of its topics
        with another type (rospy refuses a second type on a topic this node still publishes),
        and a latched topic should not keep an old replay's message. Not at the replay's end:
        its last messages may still wait in the publishers' queues."""
        pubs, self._replay_pubs = self._replay_pubs, []
        for pub in pubs:
            pub.unregister()

    def _stream(self, recording, bags, plan, pubs, safety):
        if safety is not None:
            first = self._first_pose(recording, bags)
            if not first:
                raise RuntimeError("no valid arm pose in the recording")
            times, steps = safety.lead_in(first, self.rate_hz, self.min_lead_in_s)
            self.display("INFO", COMPONENT, f"moving the arms to the recording's first pose "
                         f"in {times[-1]:.1f} s")
            period = times[0]
            t0 = time.monotonic()
            for t, step in zip(times, steps):
                if self._stop.wait(max(0.0, t0 + t - period - time.monotonic())):
                    return False
                for arm, res in step.items():
                    self._publish(self._arm_pubs[arm], PARTS[arm], res)
                # A re-timed sample (the measured pose was outside a limit) delays the rest.
                t0 += max(res.added_s for res in step.values())

        start = min(bag.get_start_time() for bag in bags if bag.get_message_count())
        streams = [bag.read_messages() for bag in bags]
        wall0 = time.monotonic()
        state_t = {}
        for topic, msg, stamp in heapq.merge(*streams, key=lambda m: m.timestamp):
            t = stamp.to_sec() - start
            delay = safety.delay_at(t) if safety is not None else 0.0
            if self._stop.wait(max(0.0, wall0 + t + delay - time.monotonic())):
                return False
            action, detail = plan.get(topic, ("skip", ""))
            if action == "arm":
                self._replay_command(safety, topic, self._arm_pubs[detail], msg, t, PARTS[detail])
            elif action == "command":
                self._replay_command(safety, topic, pubs[topic], msg, t, ARM_JOINTS)
            elif action == "source" and safety is not None and recording.from_joint_states:
                for arm, q in arm_vectors(msg.name, msg.position).items():
                    if arm in self._arm_pubs:
                        dt = t - state_t.get(arm, t - 1.0 / self.rate_hz)
                        state_t[arm] = t
                        res = safety.command(topic, list(ARMS[arm]),
                                             [(q, min(max(dt, 0.01), 0.5))], t, ARMS[arm])
                        self._publish(self._arm_pubs[arm], ARMS[arm], res)
            elif action == "publish":
                pubs[topic].publish(msg)
        return True

    def _play_camera(self, recording):
        if self._camera is None:   # kept from then on (camera_replay: nothing cut off)
            self._camera = CameraPublisher(self.roles["color"], self.roles["depth"],
                                           self.roles["color_info"])
        n = play_camera_recording(recording.paths[0], self._camera, self._stop.is_set,
                                  lambda pubs: wait_for_subscribers(pubs, self.connect_wait_s,
                                                                    self._stop),
                                  lambda text: self.display("INFO", COMPONENT, text))
        self.display("INFO", COMPONENT, f"camera recording {recording.name}: {n} frames played")
        return not self._stop.is_set()

    def _first_pose(self, recording, bags):
        """{part: first finite vector} of the recording's robot commands or /joint_states."""
        first = {}
        wanted = {t: a for a, t in recording.arm_topics.items()}
        topics = list(wanted) + list(recording.command_topics)
        needed = set(wanted.values()) if wanted and not recording.command_topics else set(ARMS)
        for bag in bags:
            for topic, msg, _ in bag.read_messages(topics=topics or [self.joint_states_topic]):
                if topics:
                    arms = [wanted[topic]] if topic in wanted else list(ARMS)
                    for arm in arms:
                        q = trajectory_first(msg, PARTS[arm])
                        if arm not in first and q is not None:
                            first[arm] = q
                else:
                    for arm, q in arm_vectors(msg.name, msg.position).items():
                        first.setdefault(arm, q)
                if needed <= set(first):
                    return first
        return first

    def _replay_command(self, safety, topic, pub, msg, t, joints):
        points = [(p.positions, p.time_from_start.to_sec()) for p in msg.points]
        self._publish(pub, list(msg.joint_names),
                      safety.command(topic, list(msg.joint_names), points, t, joints))

    def _publish(self, pub, names, result):
        """Send what the rule let through (nothing when it refused the message)."""
        if result.refused or not result.points:
            return
        points = [JointTrajectoryPoint(positions=[float(x) for x in q],
                                       time_from_start=rospy.Duration.from_sec(tfs))
                  for q, tfs in result.points]
        pub.publish(JointTrajectory(joint_names=list(names), points=points))


def _active(path):
    return Path(str(path) + ".active")
