#!/usr/bin/env bash
# `make test`: every test (pure unit, ROS integration with real masters, GUI offscreen) and the
# check that the committed statechart diagrams match the YAML.
set -euo pipefail
cd "$(dirname "$0")/.."
export QT_QPA_PLATFORM=offscreen
export PYTHONDONTWRITEBYTECODE=1
export ROS_PACKAGE_PATH="$PWD${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}"
# Generated documentation must match the code it is generated from (make docs rewrites it).
.venv/bin/peppertrace statecharts check
.venv/bin/python -m peppertrace.apps.docs check docs/configuration.md
.venv/bin/python -m peppertrace.apps.docs check-architecture docs/ARCHITECTURE.md
exec .venv/bin/python -m pytest -p no:cacheprovider -ra "$@"
