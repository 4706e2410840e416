"""Child processes of a node: stopping a roslaunch and every node it started, log tails.

roslaunch starts each node in a session of its own, so stopping roslaunch alone can leave
nodes running; these helpers find them through /proc and signal them too.
"""
import collections
import os
import signal
import subprocess
import time


def log_tail(path, lines=3):
    """The last `lines` non-empty lines of a log file, joined by ' | ' ('' when unreadable)."""
    try:
        with open(path, errors="replace") as f:
            last = collections.deque((line.rstrip() for line in f if line.strip()), lines)
    except OSError:
        return ""
    return " | ".join(last)


# Kernels built without CONFIG_PROC_CHILDREN have no /proc/<pid>/task/<tid>/children.
_HAS_CHILDREN_LISTS = os.path.exists(f"/proc/{os.getpid()}/task/{os.getpid()}/children")


def _proc_stat(pid):
    """(parent pid, start time in clock ticks) of a live process, or None."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None
    if fields[0] == "Z":
        return None
    return int(fields[1]), int(fields[19])


def descendants(pid):
    """{pid: start time} of every live process below `pid` (Linux /proc; {} elsewhere)."""
    if _HAS_CHILDREN_LISTS:
        return _descendants_by_children(pid)
    return _descendants_by_scan(pid)


def _descendants_by_children(pid):
    """Through each task's ``children`` list: only the tree below `pid` is read (a robot
    handler looks every second; a scan of all of /proc cost ~2 ms each time)."""
    out, todo = {}, [pid]
    while todo:
        parent = todo.pop()
        try:
            tasks = os.listdir(f"/proc/{parent}/task")
        except OSError:
            continue            # gone meanwhile
        for tid in tasks:
            try:
                with open(f"/proc/{parent}/task/{tid}/children") as f:
                    kids = [int(k) for k in f.read().split()]
            except OSError:
                continue        # the thread ended meanwhile
            for kid in kids:
                st = _proc_stat(kid)
                if st is not None and kid not in out:
                    out[kid] = st[1]
                    todo.append(kid)
    return out


def _descendants_by_scan(pid):
    try:
        entries = [int(e) for e in os.listdir("/proc") if e.isdigit()]
    except OSError:
        return {}
    stats = {p: st for p in entries if (st := _proc_stat(p)) is not None}
    out, todo = {}, [pid]
    while todo:
        parent = todo.pop()
        for p, (ppid, start) in stats.items():
            if ppid == parent and p not in out:
                out[p] = start
                todo.append(p)
    return out


def _signal_leftovers(known, sig):
    """Signal the processes of `known` ({pid: start time}) that are still the same process."""
    alive = []
    for pid, start in known.items():
        st = _proc_stat(pid)
        if st is None or st[1] != start:
            continue  # gone, or the pid now belongs to another process
        try:
            os.kill(pid, sig)
            alive.append(pid)
        except (ProcessLookupError, PermissionError):
            pass
    return alive


def stop_process(proc, timeout, known=None):
    """Stop a child started in its own session: SIGINT, wait; SIGTERM, wait; then SIGKILL.

    roslaunch stops its nodes on SIGINT (as Ctrl-C does); the later signals go to the whole
    process group. roslaunch starts every node in a session of its own, so a node outlives
    a roslaunch that was killed: `known` ({pid: start time}, from `descendants` while
    roslaunch ran) names them, and they get the same signals.
    """
    known = dict(known or {})
    if proc.poll() is None:
        known.update(descendants(proc.pid))
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            pass
    for sig, wait in ((signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
        left = _signal_leftovers(known, sig)
        try:
            os.killpg(proc.pid, 0)
        except (ProcessLookupError, PermissionError):
            if not left:
                break  # the group and every node are gone: nothing left behind
        else:
            try:
                os.killpg(proc.pid, sig)
            except ProcessLookupError:
                pass
        try:
            proc.wait(wait)
        except subprocess.TimeoutExpired:
            continue
        # roslaunch is gone; give what is left of its group and nodes a moment, then check.
        deadline = time.monotonic() + (wait if left else 0.2)
        while time.monotonic() < deadline and _signal_leftovers(known, 0):
            time.sleep(0.05)
    return proc.poll()
