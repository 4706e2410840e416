"""pepper_naoqi_sim executable: the simulated Pepper's NAOqi face (peppertrace.io.naoqi_face).

Not a ROS node: a qi service on a local port, so that the naoqi robot handler (and any NAOqi
script) can be run without a robot. Kept in ros/nodes so every executable has one home.
"""
from peppertrace.io import naoqi_face


def main(argv=None):
    return naoqi_face.main(argv)
