"""The NAOqi path over real qi on loopback: what the naoqi handler's calls cost.

/joint_states comes from one ALMotion.getAngles(names, True) per period (50 Hz by default),
so its round trip is stated as a share of that period; a setAngles per streamed command is
stated the same way against a 30 fps camera frame.

    .venv/bin/python -m peppertrace.bench naoqi
"""
import time

import numpy as np

from ..core.pepper import ARM_JOINTS, REST_POSTURE
from ..core.robot_config import NAOQI_DEFAULTS
from ..ros.naoqi_robot import STATE_NAMES

CALLS = 500


def _round_trips(fn):
    out = []
    for _ in range(CALLS):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return np.array(out)


def bench_naoqi_calls():
    from ..io.naoqi_face import quiet_qi, serve
    qi = quiet_qi()
    face = serve()
    session = qi.Session()
    try:
        session.connect(face.url)
        motion = session.service("ALMotion")
        get = _round_trips(lambda: motion.getAngles(STATE_NAMES, True))
        rest = [REST_POSTURE[n] for n in ARM_JOINTS[:5]]
        put = _round_trips(lambda: motion.setAngles(list(ARM_JOINTS[:5]), rest, 0.1))
    finally:
        session.close()
        face.close()
    period = 1.0 / NAOQI_DEFAULTS["rate_hz"]
    frame = 1.0 / 30.0
    return [
        ("naoqi getAngles round trip p50 (loopback)", float(np.median(get)) * 1e3, "ms", None),
        ("naoqi getAngles p95 / /joint_states period", float(np.percentile(get, 95)) / period,
         "ratio", "<= 0.5"),
        ("naoqi setAngles round trip p50 (loopback)", float(np.median(put)) * 1e3, "ms", None),
        ("naoqi setAngles p95 / camera frame (30 fps)", float(np.percentile(put, 95)) / frame,
         "ratio", "<= 0.25"),
    ]
