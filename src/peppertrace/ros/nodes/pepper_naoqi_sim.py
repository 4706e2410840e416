"""pepper_naoqi_sim executable: the simulated Pepper's NAOqi face (peppertrace.io.naoqi_face).

Not a ROS node: a qi service that NAOqi clients (the naoqi robot handler) connect to; it runs
from nodes/ so that roslaunch can start it (launch/pepper_naoqi_sim.launch).
"""
import sys

from peppertrace.io import naoqi_face


def main(argv=None):
    return naoqi_face.main(argv)


if __name__ == "__main__":
    sys.exit(main())
