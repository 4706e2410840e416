"""skeletal_model node executable: config from file and private parameters, then the node's loop
(peppertrace.ros.skeletal_model).
"""
import sys

import rospy

from peppertrace.core import skeletal_config
from peppertrace.core.config import ConfigError
from peppertrace.ros.skeletal_model import DEFAULT_CONFIG, SkeletalModelNode, load_node_config


def private_overrides():
    out = {}
    for key in skeletal_config.SCHEMA:
        if rospy.has_param("~" + key):
            out[key] = rospy.get_param("~" + key)
    return out


def main(argv=None):
    rospy.init_node("skeletal_model")
    path = rospy.get_param("~config", str(DEFAULT_CONFIG))
    try:
        cfg = load_node_config(path, private_overrides())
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
