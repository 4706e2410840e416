"""How every node gets its configuration: one loader, one way to the default file.

1. The file: the private parameter ~config, else the package's config/<name>
   (peppertrace.paths.config_dir, which finds the checkout's or the catkin install's folder).
   `load(path)` is the node's schema loader: it checks every key of the file.
2. Private parameters override it: for each parameter the node lets override (a key of its
   schema, or a parameter name -> key path into a nested section), a value that is set and
   not "" (roslaunch passes an unset argument as "") replaces the file's.
3. `apply(cfg, given, source)` puts them in and checks the result as one. Every problem is a
   ConfigError naming the file, the parameter and what to do; the node logs it and exits.
"""
import os

import rospy

from peppertrace.core import camera_config
from peppertrace.paths import config_dir

ALL_PRIVATE = object()   # every private parameter, for a node configured through rosparam load


def default_file(name):
    return str(config_dir() / name)


def private_values(overrides):
    """{parameter: value} for the parameters of `overrides` that are set and not ""."""
    if overrides is ALL_PRIVATE:
        return dict(rospy.get_param("~", {}))
    out = {}
    for name in overrides:
        if rospy.has_param("~" + name):
            value = rospy.get_param("~" + name)
            if not (isinstance(value, str) and value.strip() == ""):
                out[name] = value
    return out


def node_config(load, default=None, overrides=(), apply=None):
    """(config path or None, checked config) of the running node (see the module's text)."""
    path = rospy.get_param("~config", default) if default is not None else None
    cfg = load(path)
    given = private_values(overrides)
    if given and apply is not None:
        source = f"{path} with ROS parameters {sorted(given)}" if path else "ROS parameters"
        cfg = apply(cfg, given, source)
    return path, cfg


def set_nested(cfg, given, paths):
    """`cfg` with each given parameter stored at its key path (("data_logger", "data_dir"))."""
    out = {k: dict(v) if isinstance(v, dict) else v for k, v in cfg.items()}
    for name, value in given.items():
        *sections, key = paths[name]
        target = out
        for section in sections:
            target = target[section]
        target[key] = value
    return out


def param_before_init(name, default):
    """A private parameter read from the master before init_node (a node that may hand over
    to another launch must not register itself first); `default` when unset or no master."""
    import rosgraph
    from rospy.names import get_mappings, ns_join, resolve_name
    ns = os.environ.get("ROS_NAMESPACE", "/")
    caller = ns_join(ns if ns.startswith("/") else "/" + ns, get_mappings().get("__name", "camera"))
    try:
        master = rosgraph.Master("/realsense_camera_probe")
        return master.getParam(resolve_name(f"~{name}", caller_id=caller))
    except Exception:  # noqa: BLE001 - unset parameter or no master: the default
        return default


def camera_params(schema, who):
    """A camera node's private parameters, every one checked against its schema
    (core.camera_config): ConfigError names `who` and the parameter."""
    _, p = node_config(lambda _: camera_config.params(schema, {}, "defaults"),
                       overrides=ALL_PRIVATE, apply=lambda _cfg, given, source:
                       camera_config.params(schema, given, f"{who}: {source}"))
    return p
