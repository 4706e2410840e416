"""Finding a launch's processes: the children lists and the whole-/proc scan agree on a real
process tree (grandchildren included), and a process that ended is no longer found."""
import subprocess
import time

from peppertrace.ros import processes


def test_both_ways_find_the_whole_tree_below_a_process():
    tree = subprocess.Popen(["bash", "-c", "sleep 60 & (sleep 60 & sleep 60; true) & wait"])
    try:
        deadline = time.monotonic() + 10
        while len(processes._descendants_by_scan(tree.pid)) < 4 and time.monotonic() < deadline:
            time.sleep(0.05)
        by_scan = processes._descendants_by_scan(tree.pid)
        assert len(by_scan) == 4            # a sleep, a subshell and its two sleeps
        assert processes._descendants_by_children(tree.pid) == by_scan
        assert processes.descendants(tree.pid) == by_scan
    finally:
        for pid in processes._descendants_by_scan(tree.pid):
            subprocess.run(["kill", str(pid)], check=False)
        tree.kill()
        tree.wait()
    assert processes.descendants(tree.pid) == {}
