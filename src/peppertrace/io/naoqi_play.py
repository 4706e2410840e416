"""Play a gesture on a NAOqi (a Pepper, or the simulated Pepper's NAOqi face) over qi."""
import re

_ADDRESS = re.compile(r"^(?:tcp://)?(?P<host>[A-Za-z0-9._-]+|\[[0-9A-Fa-f:]+\]):(?P<port>\d{1,5})$")


class PlayError(RuntimeError):
    pass


def url_of(address):
    """`IP:PORT` (or tcp://IP:PORT) -> tcp://IP:PORT; ValueError naming the form."""
    m = _ADDRESS.match(str(address).strip())
    if not m or not 0 < int(m.group("port")) < 65536:
        raise ValueError(f"--play {address!r}: expected IP:PORT, e.g. 192.168.1.10:9559")
    return f"tcp://{m.group('host')}:{m.group('port')}"


def play_bezier(address, names, times, keys):
    """One blocking ALMotion.angleInterpolationBezier(names, times, keys) call."""
    try:
        import qi
    except ImportError:
        raise PlayError("playing needs NAOqi's Python bindings: pip install qi") from None
    url = url_of(address)
    session = qi.Session()
    try:
        session.connect(url)
        motion = session.service("ALMotion")
    except RuntimeError as exc:
        raise PlayError(f"cannot reach ALMotion at {url}: {exc} (is NAOqi running there?)") \
            from None
    try:
        motion.angleInterpolationBezier(names, times, keys)
    finally:
        session.close()
