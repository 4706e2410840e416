"""Data Logger (spec 4.4, 5.3): records topics with `rosbag record`, one bag per topic.

Layout `<data_dir>/<demo_name>/demo_<N>_<what>.bag` (spec 8.3: each recorded topic in its own
bag). One `record` process per topic, each with its own node name, so that the start can wait
until every recorder is subscribed and connected to the topic's publishers: nothing published
after `start_recording` returns is lost. Stopping sends SIGINT from Python (FACTS: a shell's
SIGINT makes rosbag's Python wrapper print a TypeError; the `record` binary is run directly)
and waits for rosbag to rename `.bag.active` to `.bag`. A recorder that died leaves
`.bag.active`; the next `setup` reindexes it (`rosbag reindex`) and tells the user.
"""
import os
import signal
import subprocess
import tempfile
import threading
import time
import xmlrpc.client
from pathlib import Path

import rosgraph

from peppertrace.core import recordings as lib
from peppertrace.core.interfaces import DataLogger, InterfaceError
from peppertrace.core.record_topics import (MAX_RECORD_TOPICS, arm_command_topics,
                                            resolve_selection, topic_roles)
from peppertrace.ros.bag_info import message_count

COMPONENT = "Data Logger"


def _quiet(level, component, text):
    pass


def record_command():
    """The `record` executable that `rosbag record` itself runs."""
    try:
        import roslib.packages
        found = roslib.packages.find_node("rosbag", "record")
    except Exception:  # noqa: BLE001 -- fall back to the wrapper, which forwards SIGINT
        found = None
    return [found[0]] if found else ["rosbag", "record"]


CALLER = "/peppertrace_data_logger"


class _MasterError(Exception):
    pass


def _master_call(method, *args):
    """One master call on a proxy closed right after (rosgraph.Master leaves sockets open)."""
    try:
        with xmlrpc.client.ServerProxy(rosgraph.get_master_uri()) as master:
            code, msg, value = getattr(master, method)(CALLER, *args)
    except (OSError, xmlrpc.client.Error) as e:
        raise _MasterError(str(e)) from None
    if code != 1:
        raise _MasterError(msg)
    return value


def _active(path):
    return Path(str(path) + ".active")


class _Recorder:
    """One `record` process writing one topic to one bag."""

    def __init__(self, topic, path, node, proc, log):
        self.topic, self.path, self.node, self.proc, self.log = topic, path, node, proc, log

    def error_text(self):
        try:
            self.log.seek(0)
            text = self.log.read().decode("utf-8", "replace")
        except (OSError, ValueError):
            return ""
        lines = [ln for ln in text.splitlines() if "ERROR" in ln or "rror" in ln] or \
            text.splitlines()
        return " / ".join(ln.strip() for ln in lines[-2:])[-300:]


class RosbagDataLogger(DataLogger):
    """Constructor arguments are spec table 4's `data_logger.*` keys plus the topic roles.

    `topics` overrides topic names per role (see core.record_topics.DEFAULT_TOPICS);
    `display(level, component, text)` tells the user (the node's Information Display).
    """

    def __init__(self, data_dir, demo_name="demo", topics_list=None, topics=None, display=None,
                 chunksize_kb=16, start_timeout_s=10.0, connect_timeout_s=3.0,
                 stop_timeout_s=10.0, max_topics=MAX_RECORD_TOPICS):
        self.data_dir = Path(data_dir).expanduser()
        self.demo_name = lib.check_name(demo_name, "data_logger.demo_name")
        self.roles = topic_roles(topics)
        self.display = display or _quiet
        # Small chunks: a recorder that is killed loses at most its last open chunk.
        self.chunksize_kb = int(chunksize_kb)
        self.start_timeout_s = start_timeout_s
        self.connect_timeout_s = connect_timeout_s
        self.stop_timeout_s = stop_timeout_s
        self.max_topics = int(max_topics)
        self.selection = (resolve_selection(topics_list, self.roles, self.max_topics)
                          if topics_list else [])
        self._recorders = []
        self._lock = threading.Lock()
        self._monitor = None
        self.post = None
        self.recovered = []                 # [(path, messages or None)] from the last setup
        self.recovery_done = threading.Event()
        self.last_counts = {}               # bag path -> messages, after the last stop
        self.last_ref = None                # `<demo>/demo_<N>` of the last recording stopped
        self._current_ref = None

    # --- Component -------------------------------------------------------------------
    def setup(self, post):
        super().setup(post)
        try:
            self.data_dir.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise InterfaceError(f"cannot create data_dir {self.data_dir} ({e.strerror}): "
                                 "set data_logger.data_dir to a writable directory") from None
        self.recovery_done.clear()
        threading.Thread(target=self._recover_leftovers, name="bag-recovery",
                         daemon=True).start()

    def shutdown(self):
        if self._recorders:
            try:
                self.stop_recording()
            except InterfaceError:
                pass

    # --- DataLogger ------------------------------------------------------------------
    def last_recording(self):
        return self.last_ref

    def set_topics(self, selection):
        self.selection = resolve_selection(selection, self.roles, self.max_topics)
        return list(self.selection)

    def records_arm_commands(self):
        return any(t in self.selection for t in arm_command_topics(self.roles))

    def start_recording(self, name=None):
        with self._lock:
            if self._recorders:
                raise InterfaceError("already recording: send STOP_RECORD first")
            if not self.selection:
                raise InterfaceError("nothing is selected to record: send RECORD[<kind or "
                                     "topic>, ...] first, e.g. RECORD[estimated_angles]")
            demo = self.demo_name if name is None else lib.check_name(name)
            directory = lib.demo_dir(self.data_dir, demo)
            try:
                directory.mkdir(parents=True, exist_ok=True)
            except OSError as e:
                raise InterfaceError(f"cannot create {directory} ({e.strerror}): check "
                                     "data_logger.data_dir is writable") from None
            index = lib.next_index(directory)
            paths = lib.bag_paths(directory, index, self.selection)
            recorders = []
            try:
                for i, (topic, path) in enumerate(zip(self.selection, paths)):
                    recorders.append(self._spawn(topic, path, index, i))
                self._wait_subscribed(recorders)
            except BaseException:
                self._halt(recorders)
                raise
            self._recorders = recorders
            self._current_ref = f"{demo}/demo_{index}"
            self._monitor = threading.Thread(target=self._watch, args=(recorders,),
                                             name="record-monitor", daemon=True)
            self._monitor.start()
            return [str(r.path) for r in recorders]

    def stop_recording(self):
        with self._lock:
            recorders, self._recorders = self._recorders, []
            if not recorders:
                raise InterfaceError("not recording: send START_RECORD first")
            self._halt(recorders)
            written, counts = [], {}
            for r in recorders:
                if _active(r.path).exists() and not r.path.exists():
                    self._recover(_active(r.path))
                if r.path.exists():
                    written.append(str(r.path))
                    try:
                        counts[str(r.path)] = message_count(r.path)
                    except Exception as e:  # noqa: BLE001 -- report, keep the others
                        self.display("ERROR", COMPONENT, f"{r.path} cannot be read ({e}): "
                                     "try `rosbag reindex` on it")
                        continue
                    if counts[str(r.path)] == 0:
                        self.display("WARN", COMPONENT, f"nothing was published on {r.topic} "
                                     "while recording: check that its publisher runs")
                else:
                    self.display("ERROR", COMPONENT, f"{r.topic} was not saved ({r.error_text()})"
                                 f": check free space in {self.data_dir}")
            self.last_counts = counts
            if written:
                self.last_ref = self._current_ref
            return written

    # --- processes -------------------------------------------------------------------
    def _spawn(self, topic, path, index, i):
        node = f"/peppertrace_record_{os.getpid()}_{index}_{i}"
        log = tempfile.TemporaryFile()
        cmd = record_command() + ["-O", str(path), "--chunksize", str(self.chunksize_kb),
                                  topic, f"__name:={node.lstrip('/')}"]
        try:
            proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=log, stderr=log)
        except OSError as e:
            log.close()
            raise InterfaceError(f"cannot run rosbag record ({e.strerror}): install "
                                 "python3-rosbag (scripts/setup.sh)") from None
        return _Recorder(topic, Path(path), node, proc, log)

    def _wait_subscribed(self, recorders):
        deadline = time.monotonic() + self.start_timeout_s
        waiting = list(recorders)
        publishers = {}
        while waiting:
            for r in waiting:
                if r.proc.poll() is not None:
                    raise InterfaceError(f"rosbag record for {r.topic} stopped at once "
                                         f"({r.error_text() or 'exit ' + str(r.proc.returncode)})"
                                         f": check that {r.path.parent} is writable")
            try:
                pubs, subs, _ = _master_call("getSystemState")
            except _MasterError as e:
                raise InterfaceError(f"the ROS master does not answer ({e}): start roscore "
                                     "and check ROS_MASTER_URI") from None
            subs, publishers = dict(subs), dict(pubs)
            waiting = [r for r in waiting if r.node not in subs.get(r.topic, [])]
            if waiting and time.monotonic() > deadline:
                raise InterfaceError(f"rosbag record did not subscribe to "
                                     f"{', '.join(r.topic for r in waiting)} within "
                                     f"{self.start_timeout_s:g} s: check the ROS master")
            if waiting:
                time.sleep(0.02)
        self._wait_connected(recorders, publishers)

    def _wait_connected(self, recorders, publishers):
        """Wait until each topic's current publishers report a connection to its recorder."""
        deadline = time.monotonic() + self.connect_timeout_s
        pending = [(r, p) for r in recorders for p in publishers.get(r.topic, []) if p != r.node]
        while pending and time.monotonic() < deadline:
            pending = [(r, p) for r, p in pending if not self._connected(p, r)]
            if pending:
                time.sleep(0.02)
        for r, p in pending:
            self.display("WARN", COMPONENT, f"{p} has not connected to the recorder of "
                         f"{r.topic} yet: its first messages may be missing from {r.path}")

    @staticmethod
    def _connected(publisher, recorder):
        try:
            uri = _master_call("lookupNode", publisher)
            with xmlrpc.client.ServerProxy(uri) as proxy:
                code, _, info = proxy.getBusInfo(CALLER)
        except (OSError, _MasterError, xmlrpc.client.Error):
            return True  # gone or unreachable: nothing to wait for
        if code != 1:
            return True
        return any(len(c) > 4 and c[1] == recorder.node and c[4] == recorder.topic
                   for c in info)

    def _halt(self, recorders):
        for r in recorders:
            if r.proc.poll() is None:
                r.proc.send_signal(signal.SIGINT)
        deadline = time.monotonic() + self.stop_timeout_s
        for r in recorders:
            while time.monotonic() < deadline and (
                    r.proc.poll() is None or _active(r.path).exists()):
                time.sleep(0.02)
            if r.proc.poll() is None:
                self.display("WARN", COMPONENT, f"rosbag record for {r.topic} did not stop "
                             f"within {self.stop_timeout_s:g} s: terminating it")
                r.proc.terminate()
                try:
                    r.proc.wait(2.0)
                except subprocess.TimeoutExpired:
                    r.proc.kill()
                    r.proc.wait()
            r.log.close()

    def _watch(self, recorders):
        told = set()
        while self._recorders is recorders:
            for r in recorders:
                if r.proc.poll() is not None and r.topic not in told and \
                        self._recorders is recorders:
                    told.add(r.topic)
                    self.display("ERROR", COMPONENT, f"rosbag record for {r.topic} stopped "
                                 f"unexpectedly ({r.error_text() or r.proc.returncode}): "
                                 "that topic is no longer recorded; STOP_RECORD and start again")
            time.sleep(0.5)

    # --- recovery --------------------------------------------------------------------
    def _recover_leftovers(self):
        self.recovered = []
        try:
            leftovers = sorted(p for p in self.data_dir.rglob("*.bag.active")
                               if p.is_file() and not p.is_symlink()
                               and not p.name.endswith(".orig.active"))
            for path in leftovers:
                self.recovered.append(self._recover(path))
        finally:
            self.recovery_done.set()

    def _recover(self, active):
        """Reindex a `.bag.active` and rename it to `.bag`: (path, messages), or (path, None)."""
        target = active.with_suffix("")
        if target.exists():
            target = target.with_name(target.stem + "_recovered.bag")
        try:
            out = subprocess.run(["rosbag", "reindex", str(active)], capture_output=True,
                                 text=True, timeout=600, stdin=subprocess.DEVNULL)
            ok = out.returncode == 0
            reason = (out.stderr or out.stdout).strip().splitlines()[-1:] if not ok else []
        except (OSError, subprocess.TimeoutExpired) as e:
            ok, reason = False, [str(e)]
        count = None
        if ok:
            try:
                count = message_count(active)
            except Exception as e:  # noqa: BLE001 -- a hopeless file stays for a person to see
                ok, reason = False, [str(e)]
        if not ok:
            self.display("WARN", COMPONENT, f"{active} was left by a recorder that did not "
                         f"close it and could not be recovered ({' '.join(reason)[:200]}): "
                         "it is kept as it is; try `rosbag reindex` on it by hand")
            return active, None
        os.replace(active, target)
        backup = Path(str(active)[:-len(".active")] + ".orig.active")
        if backup.exists():
            backup.unlink()
        self.display("INFO", COMPONENT, f"recovered {target} (left by a recorder that did not "
                     f"close it): kept {count} messages")
        return target, count
