#!/bin/sh
# roslaunch env-loader for remote machines (launch/peppertrace_machines.launch): runs before
# each node there, so the node finds the clone's venv python and the package.
HERE="$(cd "$(dirname "$0")/.." && pwd)"
[ -f /opt/ros/noetic/setup.sh ] && . /opt/ros/noetic/setup.sh
export PATH="$HERE/.venv/bin:$PATH"
export ROS_PACKAGE_PATH="$HERE${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}"
exec "$@"
