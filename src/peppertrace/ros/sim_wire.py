"""pepper_sim's messages on the wire, read and written with a few struct calls.

TrajectoryCommand: a trajectory_msgs/JointTrajectory read straight off the wire into what the
simulated controllers take (stamp, joint names, (time_from_start, positions) per point).

A subscriber that names this class as its type gets the same connections as one to
JointTrajectory (same type and md5sum, so rospy's handshake still refuses another type), but
each message costs a few struct reads instead of genpy's: genpy builds a Header, a Time, a
JointTrajectoryPoint and a Duration per message and unpacks every field, where pepper_sim
needs only these; at 150 commands a second that was a fifth of the simulator's CPU.
The velocities, accelerations and efforts of a point and the header's frame_id are skipped,
as pepper_sim ignores them (its controllers interpolate positions only).

FixedNamesJointState: a sensor_msgs/JointState, 50 a second, whose joint names are packed once
instead of on every message (genpy packs each name each time); the same bytes as genpy's.
"""
import struct

import genpy
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

_HEADER = struct.Struct("<3I")     # seq, stamp secs, stamp nsecs
_LENGTH = struct.Struct("<I")
_DURATION = struct.Struct("<2i")   # time_from_start secs, nsecs
_FLOATS = {}                       # count -> struct of that many float64


def _floats(n):
    s = _FLOATS.get(n)
    if s is None:
        s = struct.Struct(f"<{n}d")
        if n <= 64:     # a joint group's sizes; a bad message's counts are not kept
            _FLOATS[n] = s
    return s


class TrajectoryCommand(JointTrajectory):
    """What pepper_sim reads of a JointTrajectory: `stamp` (header stamp, float seconds; 0
    means now), `joint_names` (list of str) and `timed_points` ([(time_from_start s,
    positions tuple)]). For receiving only: `header` and `points` stay unset."""

    __slots__ = ("stamp", "timed_points")

    def __init__(self):   # rospy makes one per message: nothing to build before deserialize
        pass

    def deserialize(self, data):
        try:
            _, secs, nsecs = _HEADER.unpack_from(data, 0)
            # Duration.to_sec's arithmetic: the same floats as a genpy-read message gives.
            self.stamp = float(secs) + float(nsecs) / 1e9
            at = 16 + _LENGTH.unpack_from(data, 12)[0]   # past the frame_id
            (count,), at = _LENGTH.unpack_from(data, at), at + 4
            names = []
            for _ in range(count):
                (n,), at = _LENGTH.unpack_from(data, at), at + 4
                names.append(data[at:at + n].decode("utf-8", "rosmsg"))
                at += n
            (count,), at = _LENGTH.unpack_from(data, at), at + 4
            points = []
            for _ in range(count):
                (n,), at = _LENGTH.unpack_from(data, at), at + 4
                positions = _floats(n).unpack_from(data, at)
                at += 8 * n
                for _skipped in range(3):   # velocities, accelerations, effort
                    at += 4 + 8 * _LENGTH.unpack_from(data, at)[0]
                secs, nsecs = _DURATION.unpack_from(data, at)
                at += 8
                points.append((float(secs) + float(nsecs) / 1e9, positions))
        except (struct.error, UnicodeDecodeError) as exc:
            raise genpy.DeserializationError(exc) from exc
        self.joint_names = names
        self.timed_points = points
        return self


class FixedNamesJointState(JointState):
    """A JointState whose `name` is the list it was made with (set the positions, velocities,
    efforts and header as usual; a new name list is packed on the next message)."""

    __slots__ = ("_packed_names", "_packed_for")

    def __init__(self, name):
        super().__init__()
        self.name = list(name)
        self._packed_for = None

    def serialize(self, buff):
        names = self.name
        if names is not self._packed_for:
            self._packed_names = _LENGTH.pack(len(names)) + b"".join(
                _LENGTH.pack(len(b)) + b for b in (n.encode("utf-8") for n in names))
            self._packed_for = names
        header = self.header
        frame = header.frame_id.encode("utf-8")
        try:
            buff.write(b"".join((
                _HEADER.pack(header.seq, header.stamp.secs, header.stamp.nsecs),
                _LENGTH.pack(len(frame)), frame, self._packed_names,
                _array(self.position), _array(self.velocity), _array(self.effort))))
        except struct.error as exc:   # what genpy raises for a value that is not a number
            raise struct.error(f"{exc} when writing a JointState") from exc


def _array(values):
    n = len(values)
    return _LENGTH.pack(n) + _floats(n).pack(*values)
