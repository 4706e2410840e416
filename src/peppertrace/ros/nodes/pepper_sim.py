"""pepper_sim node executable: its parameters (ros/params.py), then the simulated Pepper
(peppertrace.ros.pepper_sim). pepper_sim.launch loads config/pepper_sim.yaml into the node's
private namespace (rosparam load), so every private parameter is a config key.
"""
import sys

import rospy

from peppertrace.core.robot_config import pepper_sim_config
from peppertrace.ros import params
from peppertrace.ros.pepper_sim import TOPIC_KEYS, PepperSim

WHERE = "pepper_sim's parameters (config/pepper_sim.yaml)"


def main(argv=None):
    rospy.init_node("pepper_sim", argv=argv)
    try:
        _, cfg = params.node_config(lambda _path: pepper_sim_config({}, where=WHERE),
                                    overrides=params.ALL_PRIVATE,
                                    apply=lambda _cfg, given, _source: pepper_sim_config(
                                        given, where=WHERE))
    except ValueError as exc:
        rospy.logfatal("pepper_sim cannot start: %s", exc)
        return 2
    sim = PepperSim(cfg)
    rospy.loginfo("pepper_sim: Pepper at rest, listening on %s, publishing %s at %g Hz",
                  ", ".join(cfg[k] for k in TOPIC_KEYS.values()), cfg["joint_states_topic"],
                  cfg["rate_hz"])
    sim.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
