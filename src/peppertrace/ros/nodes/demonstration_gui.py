"""demonstration_gui node: the PyQt5 control window (spec 4.5, 5.4).

Private parameters: ~config (YAML path; default the package's config/demonstration_gui.yaml),
~robot_ip, ~robot_port, ~data_dir (override the file when not empty; ros/params.py),
~unit_test (run the spec's simulated button sequence, then exit), ~step_s (seconds a step),
~report (a file the window keeps a JSON of what it shows in: gui/report.py; empty: none).
"""
import sys

import rospy

from peppertrace.gui.config import OVERRIDES, ConfigError, apply_overrides, load_gui_config
from peppertrace.ros import params


def main(argv=None):
    rospy.myargv(argv if argv is not None else sys.argv)
    # Qt owns SIGINT (app.run), so rospy must not install its own handler.
    rospy.init_node("demonstration_gui", disable_signals=True)
    try:
        _, config = params.node_config(
            load_gui_config, params.default_file("demonstration_gui.yaml"), OVERRIDES,
            apply=lambda cfg, given, _source: apply_overrides(cfg, "parameter", **given))
    except ConfigError as exc:
        rospy.logfatal(str(exc))
        return 2
    unit_test = bool(rospy.get_param("~unit_test", False))
    step_s = float(rospy.get_param("~step_s", 1.0))
    report = str(rospy.get_param("~report", ""))
    from peppertrace.gui.app import run  # Qt only after the config is known to be good

    code = run(config, unit_test=unit_test, step_s=step_s, report=report)
    rospy.signal_shutdown("GUI closed")
    return code


if __name__ == "__main__":
    sys.exit(main())
