"""demonstration_recorder node executable: config (ros/params.py), then the recorder's loop
(peppertrace.ros.demonstration_recorder). The launch arguments data_dir, demo_name and robot
override the file when they are not empty.
"""
import argparse
import sys

import rospy

from peppertrace.core import recorder_config
from peppertrace.core.config import ConfigError
from peppertrace.core.interfaces import InterfaceError
from peppertrace.core.statechart.loader import StatechartError
from peppertrace.ros import params
from peppertrace.ros.demonstration_recorder import RECORDER, DemonstrationRecorder

# The keys people change per run, as launch arguments.
OVERRIDES = {"data_dir": ("data_logger", "data_dir"), "demo_name": ("data_logger", "demo_name"),
             "robot": ("robot",)}


def main(argv=None):
    argv = rospy.myargv(sys.argv if argv is None else argv)[1:]
    parser = argparse.ArgumentParser(prog="demonstration_recorder")
    parser.add_argument("--config", default=params.default_file("demonstration_recorder.yaml"))
    args = parser.parse_args(argv)
    rospy.init_node("demonstration_recorder")
    try:
        path, cfg = params.node_config(
            recorder_config.load, args.config, OVERRIDES,
            apply=lambda cfg, given, source: recorder_config.from_dict(
                params.set_nested(cfg, given, OVERRIDES), source))
        node = DemonstrationRecorder(cfg, path)
    except (ConfigError, StatechartError, InterfaceError, ValueError) as exc:
        rospy.logfatal(f"[{RECORDER}] {exc}")
        return 2
    node.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
