"""CPU share of ROS nodes, read from /proc: what `make demo` and `make bench` report.

CPU time (user + system, every thread) of a process over a stretch of wall time says how much
of one core it used; unlike its speed, that hardly depends on what else runs on the machine.
A node's pid comes from the node itself (its XML-RPC getPid), found through the master.
"""
import os
import threading
import time
import xmlrpc.client

import rosgraph

_CALLER = "/peppertrace_node_cpu"


def cpu_seconds(pid):
    """CPU seconds (user + system) process `pid` has used so far; None once it is gone."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def node_pid(name, master_uri=None):
    """The pid of the running node `name` (e.g. "/video_driver"), or None.

    `master_uri`: the master to ask (default: this process's ROS_MASTER_URI)."""
    try:
        with xmlrpc.client.ServerProxy(master_uri or rosgraph.get_master_uri()) as master:
            code, _, uri = master.lookupNode(_CALLER, name)
            if code != 1:
                return None
        with xmlrpc.client.ServerProxy(uri) as node:
            code, _, pid = node.getPid(_CALLER)
        return int(pid) if code == 1 else None
    except (OSError, xmlrpc.client.Error, ValueError):
        return None


def load_average():
    """The machine's 1-minute load average (what else ran beside the figures)."""
    return round(os.getloadavg()[0], 2)


class CpuSampler:
    """Samples the CPU time of some nodes every `period_s` in a thread (nodes that start
    later are found when they appear): `share(name, start, end)` is the % of one core a node
    used between two wall-clock times (time.time(), as ROS and rosbag stamp)."""

    def __init__(self, names, period_s=0.5, master_uri=None):
        self.names = list(names)
        self.master_uri = master_uri
        self.period_s = period_s
        self.samples = {n: [] for n in self.names}   # name -> [(wall time, cpu seconds, pid)]
        self.loads = []
        self._pids = {}
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="cpu-sampler", daemon=True)

    def start(self):
        self._thread.start()
        return self

    def stop(self):
        self._stop.set()
        self._thread.join(2.0)

    def _run(self):
        while not self._stop.wait(self.period_s):
            now = time.time()
            self.loads.append((now, os.getloadavg()[0]))
            for name in self.names:
                pid = self._pids.get(name)
                if pid is None:
                    pid = self._pids[name] = node_pid(name, self.master_uri)
                cpu = cpu_seconds(pid) if pid else None
                if cpu is None:
                    self._pids.pop(name, None)   # gone (or not yet there): look again
                    continue
                self.samples[name].append((now, cpu, pid))

    def share(self, name, start=None, end=None):
        """% of one core `name` used from `start` to `end` (the samples inside), or None."""
        inside = [s for s in self.samples.get(name, [])
                  if (start is None or s[0] >= start) and (end is None or s[0] <= end)]
        cpu = wall = 0.0
        # A node started again (a second CONNECT) is another process: sum each one's own.
        for (t0, c0, p0), (t1, c1, p1) in zip(inside, inside[1:]):
            if p0 == p1:
                cpu, wall = cpu + c1 - c0, wall + t1 - t0
        return round(100.0 * cpu / wall, 1) if wall > 0 else None

    def load(self, start=None, end=None):
        """Mean 1-minute load average over the stretch (None without samples)."""
        vals = [v for t, v in self.loads
                if (start is None or t >= start) and (end is None or t <= end)]
        return round(sum(vals) / len(vals), 2) if vals else None
