#!/usr/bin/env bash
# `make demo`: the whole system on the sample video of a real person, no robot, camera or
# display needed (src/peppertrace/demo.py does the work). With a DISPLAY the GUI opens on the
# same run instead of the scripted sequence; HEADLESS=1 forces the script. DEMO_ARGS passes
# options on, e.g. DEMO_ARGS="--out /tmp/report --record-s 5" or DEMO_ARGS=--quick.
set -euo pipefail
cd "$(dirname "$0")/.."
export PYTHONDONTWRITEBYTECODE=1
export PYTHONPATH="$PWD/src${PYTHONPATH:+:$PYTHONPATH}"
export ROS_PACKAGE_PATH="$PWD${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}"
MODE=--headless
if [ -n "${DISPLAY:-}" ] && [ "${HEADLESS:-0}" != 1 ]; then
  MODE=--gui
  echo "[demo] DISPLAY is set: opening the GUI (make demo HEADLESS=1 runs the scripted sequence)"
fi
# shellcheck disable=SC2086  # DEMO_ARGS is a list of options
exec .venv/bin/python -m peppertrace.showcase.run $MODE ${DEMO_ARGS:-}
