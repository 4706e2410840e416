"""demonstration_gui node: the PyQt5 control window (spec 4.5, 5.4).

Private parameters: ~config (YAML path; default the package's config/demonstration_gui.yaml),
~robot_ip, ~robot_port, ~data_dir (override the file when not empty),
~unit_test (run the spec's simulated button sequence, then exit), ~step_s (seconds a step).
"""
import sys
from pathlib import Path

import rospy

from peppertrace.gui.config import OVERRIDES, ConfigError, apply_overrides, load_gui_config

DEFAULT_CONFIG = Path(__file__).resolve().parents[4] / "config" / "demonstration_gui.yaml"


def default_config_path():
    if DEFAULT_CONFIG.is_file():
        return str(DEFAULT_CONFIG)
    try:  # installed by catkin: the config lives in the package's share folder
        import rospkg
        return str(Path(rospkg.RosPack().get_path("peppertrace")) / "config"
                   / "demonstration_gui.yaml")
    except Exception:  # rospkg raises its own errors; the defaults still make a usable GUI
        return None


def main(argv=None):
    rospy.myargv(argv if argv is not None else sys.argv)
    # Qt owns SIGINT (app.run), so rospy must not install its own handler.
    rospy.init_node("demonstration_gui", disable_signals=True)
    path = rospy.get_param("~config", default_config_path())
    try:
        config = load_gui_config(path)
        config = apply_overrides(config, "parameter",
                                 **{k: rospy.get_param("~" + k, "") for k in OVERRIDES})
    except ConfigError as exc:
        rospy.logfatal(str(exc))
        return 2
    unit_test = bool(rospy.get_param("~unit_test", False))
    step_s = float(rospy.get_param("~step_s", 1.0))
    from peppertrace.gui.app import run  # Qt only after the config is known to be good

    code = run(config, unit_test=unit_test, step_s=step_s)
    rospy.signal_shutdown("GUI closed")
    return code


if __name__ == "__main__":
    sys.exit(main())
