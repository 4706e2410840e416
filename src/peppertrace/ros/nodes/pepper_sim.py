"""pepper_sim node executable: parameters, then the simulated Pepper (peppertrace.ros.pepper_sim).

"""
import sys

import rospy

from peppertrace.core.robot_config import pepper_sim_config
from peppertrace.ros.pepper_sim import PepperSim


def main(argv=None):
    rospy.init_node("pepper_sim", argv=argv)
    try:
        cfg = pepper_sim_config(rospy.get_param("~", {}), where="pepper_sim's parameters "
                                "(config/pepper_sim.yaml)")
    except ValueError as exc:
        rospy.logfatal("pepper_sim cannot start: %s", exc)
        return 2
    sim = PepperSim(cfg)
    rospy.loginfo("pepper_sim: Pepper's arms at rest, listening on %s and %s, publishing %s at "
                  "%g Hz", cfg["left_command_topic"], cfg["right_command_topic"],
                  cfg["joint_states_topic"], cfg["rate_hz"])
    sim.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
