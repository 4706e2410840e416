#!/usr/bin/env bash
# `make test`: every test (pure unit, ROS integration with real masters, GUI offscreen) and the
# check that the committed statechart diagrams match the YAML.
set -euo pipefail
cd "$(dirname "$0")/.."
export QT_QPA_PLATFORM=offscreen
export PYTHONDONTWRITEBYTECODE=1
export ROS_PACKAGE_PATH="$PWD${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}"
.venv/bin/peppertrace statecharts check
exec .venv/bin/python -m pytest -p no:cacheprovider -ra "$@"
