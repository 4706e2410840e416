"""The package works straight from the clone and inside a catkin workspace."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
VENV_BIN = str(Path(sys.executable).parent)


def test_package_xml_is_valid_format_3():
    from catkin_pkg.package import parse_package

    pkg = parse_package(str(REPO / "package.xml"))
    assert pkg.name == "peppertrace" and pkg.package_format == 3
    assert pkg.licenses == ["BSD-3-Clause"]
    deps = {d.name for d in pkg.exec_depends}
    assert {"rospy", "rosbag", "cv_bridge", "sensor_msgs", "trajectory_msgs", "std_srvs"} <= deps


def test_rospack_finds_the_clone(tmp_path):
    env = dict(os.environ, ROS_PACKAGE_PATH=str(REPO), ROS_HOME=str(tmp_path))
    out = subprocess.run(["rospack", "find", "peppertrace"], env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert Path(out.stdout.strip()).resolve() == REPO.resolve()


@pytest.mark.slow
def test_catkin_workspace_builds_and_installs(tmp_path):
    ws = tmp_path / "ws"
    (ws / "src").mkdir(parents=True)
    (ws / "src" / "peppertrace").symlink_to(REPO)
    env = dict(os.environ, PATH=VENV_BIN + os.pathsep + os.environ["PATH"], ROS_HOME=str(tmp_path))
    env.pop("PYTHONPATH", None)
    build = subprocess.run(["catkin_make", "-C", str(ws), "install", "-DPYTHON_EXECUTABLE=/usr/bin/python3",
                            "-DCATKIN_ENABLE_TESTING=ON"], cwd=ws, env=env,
                           capture_output=True, text=True)
    assert build.returncode == 0, build.stdout[-3000:] + build.stderr[-3000:]
    install = ws / "install"
    assert (install / "share" / "peppertrace" / "statecharts" / "demonstration.yaml").exists()
    assert (install / "share" / "peppertrace" / "package.xml").exists()
    assert (install / "bin" / "peppertrace").exists()
    # The installed package loads its chart from the share folder through rospkg.
    env["PYTHONPATH"] = str(install / "lib" / "python3" / "dist-packages")
    env["ROS_PACKAGE_PATH"] = str(install / "share")
    code = ("import peppertrace.paths as d, peppertrace, pathlib; "
            "print(peppertrace.__file__); print(d.demonstration_chart())")
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    module, chart = out.stdout.split()
    assert module.startswith(str(install))
    assert chart == str(install / "share" / "peppertrace" / "statecharts" / "demonstration.yaml")
