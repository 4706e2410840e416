"""demonstration_recorder node executable: config, then the recorder's loop
(peppertrace.ros.demonstration_recorder).
"""
import argparse
import sys
from pathlib import Path

import rospy

from peppertrace.core import recorder_config
from peppertrace.core.config import ConfigError
from peppertrace.core.interfaces import InterfaceError
from peppertrace.core.statechart.loader import StatechartError
from peppertrace.paths import config_dir
from peppertrace.ros.demonstration_recorder import DemonstrationRecorder, RECORDER


def main(argv=None):
    argv = rospy.myargv(sys.argv if argv is None else argv)[1:]
    parser = argparse.ArgumentParser(prog="demonstration_recorder")
    parser.add_argument("--config", default=str(config_dir() / "demonstration_recorder.yaml"))
    args = parser.parse_args(argv)
    rospy.init_node("demonstration_recorder")
    config_path = rospy.get_param("~config", args.config)
    try:
        cfg = recorder_config.load(config_path)
        # Launch arguments override the file for the keys people change per run.
        for key in ("data_dir", "demo_name"):
            value = rospy.get_param("~" + key, "")
            if value:
                cfg["data_logger"][key] = str(Path(value).expanduser()) if key == "data_dir" else value
        if rospy.get_param("~robot", ""):
            cfg["robot"] = rospy.get_param("~robot")
        node = DemonstrationRecorder(cfg, config_path)
    except (ConfigError, StatechartError, InterfaceError, ValueError) as exc:
        rospy.logfatal(f"[{RECORDER}] {exc}")
        return 2
    node.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
