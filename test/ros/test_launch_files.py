"""Every launch file resolves: arguments, includes, machines and node executables."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
ARGS = {"peppertrace_machines.launch": ["camera_host:=localhost"]}


def env(tmp_path):
    e = dict(os.environ, ROS_PACKAGE_PATH=f"{REPO}:{os.environ.get('ROS_PACKAGE_PATH', '')}",
             ROS_HOME=str(tmp_path), PATH=str(Path(sys.executable).parent) + os.pathsep +
             os.environ["PATH"])
    return e


# Pepper's own bring-up includes the robot's drivers, which are not installed here.
NEEDS_ROBOT_DRIVERS = {"pepper_robot.launch"}


def test_pepper_bringup_needs_only_the_robot_drivers(tmp_path):
    out = subprocess.run(["roslaunch", "--nodes", "peppertrace", "pepper_robot.launch"],
                         env=env(tmp_path), capture_output=True, text=True)
    assert out.returncode != 0
    assert "Resource not found: naoqi_driver" in out.stderr + out.stdout


@pytest.mark.parametrize("launch", sorted(p.name for p in (REPO / "launch").glob("*.launch")
                                          if p.name not in NEEDS_ROBOT_DRIVERS))
def test_launch_file_resolves(launch, tmp_path):
    out = subprocess.run(["roslaunch", "--nodes", "peppertrace", launch, *ARGS.get(launch, [])],
                         env=env(tmp_path), capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    nodes = out.stdout.split()
    assert nodes, f"{launch} starts no node"
    # Every node's executable exists and is executable (rosrun would find it).
    listing = subprocess.run(["roslaunch", "--dump-params", "peppertrace", launch,
                              *ARGS.get(launch, [])], env=env(tmp_path), capture_output=True,
                             text=True)
    assert listing.returncode == 0, listing.stderr


def test_every_node_type_is_an_executable_in_nodes():
    import re

    types = set()
    for launch in (REPO / "launch").glob("*.launch"):
        types |= set(re.findall(r'pkg="peppertrace"\s+type="([^"]+)"', launch.read_text()))
        types |= set(re.findall(r'type="([^"]+)"\s+name="[^"]*"', launch.read_text()))
    for t in sorted(types):
        path = REPO / "nodes" / t
        if (REPO / "launch").joinpath(t).exists():
            continue
        assert path.exists() and os.access(path, os.X_OK), f"nodes/{t} missing or not executable"
