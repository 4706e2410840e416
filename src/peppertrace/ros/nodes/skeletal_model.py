"""skeletal_model node executable: config (ros/params.py), then the node's loop
(peppertrace.ros.skeletal_model). Every key of config/skeletal_model.yaml can be overridden
by a private parameter of the same name.
"""
import sys

import rospy

from peppertrace.core import skeletal_config
from peppertrace.core.config import ConfigError
from peppertrace.ros import params
from peppertrace.ros.skeletal_model import SkeletalModelNode


def main(argv=None):
    rospy.init_node("skeletal_model")
    try:
        path, cfg = params.node_config(
            skeletal_config.load, params.default_file("skeletal_model.yaml"),
            overrides=skeletal_config.SCHEMA,
            apply=lambda cfg, given, source: skeletal_config.from_dict({**cfg, **given}, source))
    except ConfigError as exc:
        rospy.logfatal(str(exc))
        return 2
    try:
        node = SkeletalModelNode(cfg)
    except ValueError as exc:  # model not installed, unknown filter...
        rospy.logfatal(f"{path}: {exc}")
        return 2
    node.run()
    return 0


if __name__ == "__main__":
    sys.exit(main())
