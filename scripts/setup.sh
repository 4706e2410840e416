#!/usr/bin/env bash
# Idempotent set-up for PepperTrace: ROS 1 from Debian (unless ROS is already there), a venv
# in .venv on top of it, pinned Python packages, the package itself (editable), the extra
# MediaPipe models and the sample recording. `make setup` runs it; a second run takes seconds.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
VENV=$ROOT/.venv
CACHE=$ROOT/.cache
STAMP=$VENV/.peppertrace-setup
say() { printf '[setup] %s\n' "$*"; }

# Debian's own ROS 1 (ros_comm 1.15) for a machine without ROS.
ROS_PACKAGES="ros-core python3-rospy python3-rosbag python3-roslaunch python3-message-filters
 python3-cv-bridge python3-sensor-msgs python3-std-msgs python3-trajectory-msgs python3-rostest
 catkin catkin-tools rosbash python3-rosnode python3-rostopic python3-rosservice python3-rospkg
 libstd-msgs-dev librostest-dev ros-std-msgs ros-sensor-msgs ros-trajectory-msgs ros-std-srvs
 python3-std-srvs python3-nose"
# Tools and test data wanted on any machine, also one with ROS Noetic from its own repository.
# opencv-doc carries the real photos of people the skeletal-model tests use.
TOOL_PACKAGES="python3-pyqt5 python3-pyqtgraph python3-opencv python3-scipy python3-yaml
 python3-venv python3-matplotlib graphviz python3-pygraphviz xvfb opencv-doc"

# Everything that decides what a set-up installs; a change re-runs the slow steps.
fingerprint() {
  cat requirements.txt constraints.txt scripts/setup.sh setup.py pyproject.toml 2>/dev/null | sha256sum | cut -d' ' -f1
}

# --- 1. ROS 1 and tools -----------------------------------------------------------------------
# A sourced Noetic workspace or an existing install is used as it is.
ros_present() { /usr/bin/python3 -c 'import rospy, rosbag, cv_bridge, message_filters, std_srvs.srv, trajectory_msgs.msg' 2>/dev/null && command -v roscore >/dev/null; }
tools_present() { /usr/bin/python3 -c 'import PyQt5, pyqtgraph, cv2, scipy, yaml, matplotlib, pygraphviz' 2>/dev/null && command -v dot >/dev/null && command -v xvfb-run >/dev/null && [ -f /usr/share/doc/opencv-doc/examples/data/messi5.jpg ]; }
WANT=""
if ros_present; then say "ROS 1 found: $(command -v roscore)"; else WANT="$ROS_PACKAGES"; fi
tools_present || WANT="$WANT $TOOL_PACKAGES"
if [ -n "$WANT" ]; then
  APT="apt-get install -y --no-install-recommends $(echo $WANT)"
  if [ "$(id -u)" = 0 ]; then SUDO=""
  elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then SUDO="sudo"
  else
    say "Debian packages are missing and I cannot use sudo. Run this, then 'make setup' again:"
    printf '  sudo apt-get update && sudo %s\n' "$APT"
    exit 1
  fi
  say "installing Debian packages (about a minute): $(echo $WANT)"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO $APT
  # npm only brings MediaPipe's extra models; a machine whose Node.js came from elsewhere
  # conflicts with Debian's npm, so it is optional.
  command -v npm >/dev/null || DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends npm || say "npm not installable: the lite and heavy models will be skipped"
  ros_present || { say "ROS 1 is still not importable by /usr/bin/python3 after apt; see README, Troubleshooting"; exit 1; }
  tools_present || { say "tools still missing after apt (graphviz, xvfb, opencv-doc, PyQt5...); see README, Troubleshooting"; exit 1; }
fi

# --- 2. venv and Python packages -------------------------------------------------------------
if [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$(fingerprint)" ] && [ -x "$VENV/bin/peppertrace" ]; then
  say "venv up to date ($VENV)"
else
  # The ROS Python packages are built for Debian's /usr/bin/python3; a venv from any other
  # Python could not import rospy.
  [ -x "$VENV/bin/python" ] || /usr/bin/python3 -m venv --system-site-packages "$VENV"
  say "installing pinned Python packages into $VENV"
  "$VENV/bin/python" -m pip install -q --upgrade pip
  "$VENV/bin/python" -m pip install -q -c constraints.txt -r requirements.txt
  "$VENV/bin/python" -m pip install -q -c constraints.txt --no-deps -e .
  fingerprint > "$STAMP"
fi

# --- 3. extra MediaPipe models (lite and heavy) from the npm package @mediapipe/pose ---------
"$VENV/bin/python" scripts/install_models.py || say "extra models not installed (see above); the full model still works"

# --- 4. sample recording of a real person ----------------------------------------------------
"$VENV/bin/python" scripts/fetch_sample.py
"$VENV/bin/python" scripts/fetch_hand_images.py || say "hand photos not installed (see above): the hand-openness image tests need them"
say "done"
