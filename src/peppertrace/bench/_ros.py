"""A private roscore for benchmarks (the tests have their own fixture)."""
import contextlib
import os
import socket
import subprocess
import tempfile
import time


@contextlib.contextmanager
def private_master():
    """Start roscore on a free port; sets this process's ROS environment while inside."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    tmp = tempfile.mkdtemp(prefix="peppertrace-bench-")
    env = {"ROS_MASTER_URI": f"http://127.0.0.1:{port}", "ROS_IP": "127.0.0.1",
           "ROS_HOME": os.path.join(tmp, "home"), "ROS_LOG_DIR": os.path.join(tmp, "log")}
    old = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    proc = subprocess.Popen(["roscore", "-p", str(port)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 30
        while subprocess.run(["rosparam", "get", "/run_id"], capture_output=True).returncode:
            if time.monotonic() > deadline or proc.poll() is not None:
                raise RuntimeError("roscore did not start")
            time.sleep(0.2)
        yield dict(os.environ), tmp
    finally:
        proc.terminate()
        proc.wait(10)
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
