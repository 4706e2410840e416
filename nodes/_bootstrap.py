"""Shared start-up of the node executables in this folder (not a node itself).

roslaunch runs a node with the `python3` first on PATH, which may be a build that cannot
import rospy. From a clone, the clone's sources are used and, when needed, the node re-runs
itself under the clone's .venv or the system python that Debian's ROS was built for.
"""
import importlib
import os
import sys

HERE = os.path.dirname(os.path.realpath(__file__))
REPO = os.path.dirname(HERE)


def run(module, script):
    if os.path.isdir(os.path.join(REPO, "src", "peppertrace")):
        sys.path.insert(0, os.path.join(REPO, "src"))
    try:
        import rospy  # noqa: F401
    except ImportError:
        # Once only: the variable stops a loop between two pythons without rospy.
        if not os.environ.get("PEPPERTRACE_REEXEC"):
            os.environ["PEPPERTRACE_REEXEC"] = "1"
            for python in (os.path.join(REPO, ".venv", "bin", "python"), "/usr/bin/python3"):
                if os.access(python, os.X_OK):
                    os.execv(python, [python, os.path.realpath(script)] + sys.argv[1:])
        sys.exit(f"{os.path.basename(script)}: this python cannot import rospy: put the venv "
                 "first on PATH (export PATH=$PWD/.venv/bin:$PATH) or install Debian's "
                 "python3-rospy")
    sys.exit(importlib.import_module(module).main())
