"""skeletal_model node executable: config from file and private parameters, then the node's loop
(peppertrace.ros.skeletal_model).
"""
import sys

import rospy

from peppertrace.core import skeletal_config
from peppertrace.core.config import ConfigError, check_config
from peppertrace.ros.skeletal_model import DEFAULT_CONFIG, SkeletalModelNode


def load_node_config(path, overrides):
    """The file's config with private-parameter overrides, checked as one."""
    cfg = skeletal_config.load(path)
    if overrides:
        cfg = check_config({**cfg, **overrides}, skeletal_config.SCHEMA,
                           source=f"{path} with ROS parameters {sorted(overrides)}")
        cfg = skeletal_config.from_dict(cfg, source=str(path))
    return cfg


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
