"""Shared fixtures: a real ROS master on a free port, with ROS_HOME and logs in a temp dir."""
import os
import socket
import subprocess
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def ros_env(tmp_path, port):
    env = dict(os.environ)
    env.update({
        "ROS_MASTER_URI": f"http://127.0.0.1:{port}",
        "ROS_IP": "127.0.0.1",
        "ROS_HOME": str(tmp_path / "ros_home"),
        "ROS_LOG_DIR": str(tmp_path / "ros_log"),
        "ROS_PACKAGE_PATH": f"{REPO}:{env.get('ROS_PACKAGE_PATH', '/usr/share')}".rstrip(":"),
        "PYTHONUNBUFFERED": "1",
    })
    env.pop("ROS_HOSTNAME", None)
    return env


@pytest.fixture(scope="session")
def roscore(tmp_path_factory):
    """Start a real roscore for the session's ROS tests; yields its environment dict.

    The current process is pointed at it too, so rospy-based tests can init a node.
    """
    tmp = tmp_path_factory.mktemp("roscore")
    port = _free_port()
    env = ros_env(tmp, port)
    proc = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    old = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    deadline = time.monotonic() + 30
    while True:
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=0.5):
                pass
            out = subprocess.run(["rosparam", "get", "/run_id"], env=env, capture_output=True)
            if out.returncode == 0:
                break
        except OSError:
            pass
        if proc.poll() is not None or time.monotonic() > deadline:
            raise RuntimeError(f"roscore did not start on port {port}")
        time.sleep(0.2)
    yield env
    proc.terminate()
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:
        proc.kill()
    for k, v in old.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v


@pytest.fixture(scope="session")
def rospy_node(roscore):
    """Init one rospy node in this test process (rospy allows one per process)."""
    import rospy

    rospy.init_node("peppertrace_test", anonymous=True, disable_signals=True)
    yield rospy


# --- `make soak`: long runs only on request ------------------------------------------------
def pytest_addoption(parser):
    parser.addoption("--run-soak", action="store_true", default=False,
                     help="run the soak tests (marked soak; minutes each: make soak)")


def pytest_collection_modifyitems(config, items):
    # Deselected, not skipped: a plain `make test` neither runs nor reports them as passed.
    if config.getoption("--run-soak"):
        return
    soak = [item for item in items if item.get_closest_marker("soak")]
    if soak:
        config.hook.pytest_deselected(items=soak)
        items[:] = [item for item in items if not item.get_closest_marker("soak")]


# --- the simulated Pepper's NAOqi face (a real qi session on loopback) ---------------------
@pytest.fixture
def naoqi_face():
    """A NAOqi face serving on a free loopback port: `.url`, `.port`, `.calls(service, method)`.

    Call it with the robot's starting state to get another one: ``naoqi_face(awake=False)``
    (each is closed after the test).
    """
    from peppertrace.io.naoqi_face import serve

    faces = []

    def start(**state):
        faces.append(serve(**state))
        return faces[-1]

    yield start
    for face in faces:
        face.close()
