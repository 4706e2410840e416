"""Checks of the robot address given to CONNECT,<ip>,<port>, before anything is started."""
import ipaddress
import re

# The word that selects the simulated Pepper instead of a real one (`robot_ip:=sim`).
SIM_ADDRESS = "sim"

# RFC 1123 host names: dot-separated labels of letters, digits and inner hyphens.
_LABEL = re.compile(r"^(?!-)[A-Za-z0-9-]{1,63}(?<!-)$")

_USAGE = "use CONNECT,<ip>,<port>, e.g. CONNECT,192.168.1.10,9559 (or CONNECT,sim for the simulated Pepper)"


def _is_hostname(text):
    if len(text) > 253:
        return False
    labels = text.rstrip(".").split(".")
    # An all-digit dotted name is a mistyped IPv4 address, not a host name.
    if all(label.isdigit() for label in labels):
        return False
    return all(_LABEL.match(label) for label in labels)


def validate_robot_address(ip, port):
    """Return the address as (host, port:int); raise ValueError saying what is wrong and what to do.

    Accepts an IPv4 address, a host name (``pepper.local``) or ``sim``; the port is an
    integer (or its decimal text) in 1..65535. For ``sim`` the port is not used and may be
    None or empty; it is returned as given when valid, else None.
    """
    host = "" if ip is None else str(ip).strip()
    if not host:
        raise ValueError(f"no robot address given: {_USAGE}")
    if host.lower() == SIM_ADDRESS:
        try:
            return SIM_ADDRESS, _port(port)
        except ValueError:
            return SIM_ADDRESS, None
    try:
        address = ipaddress.ip_address(host)
    except ValueError:
        address = None
    if address is not None and address.version != 4:
        raise ValueError(f"robot address '{host}' is IPv{address.version}; Pepper's NAOqi "
                         f"listens on IPv4: {_USAGE}")
    if address is None and not _is_hostname(host):
        raise ValueError(f"robot address '{host}' is neither an IPv4 address nor a host name: {_USAGE}")
    return host, _port(port)


# Plain ASCII decimal digits only: int() alone also takes '+9559', '9_559' and other
# scripts' digits ('\u0669\u0665\u0665\u0669'), which are not how a port is written.
_PORT = re.compile(r"[0-9]{1,5}", re.ASCII)


def parse_port(port):
    """A TCP port from an int or its decimal text (ASCII digits, 1..65535); ValueError saying
    what is wrong otherwise."""
    if isinstance(port, int) and not isinstance(port, bool):
        value = port
    else:
        text = port.strip() if isinstance(port, str) else ""
        if not _PORT.fullmatch(text):
            shown = "".join(c if c.isprintable() and c.isascii() else "?"
                            for c in str(port)[:20])
            raise ValueError(f"robot port '{shown}' is not a whole number (write it with the "
                             f"digits 0-9): {_USAGE} (NAOqi's port is 9559)")
        value = int(text)
    if not 1 <= value <= 65535:
        raise ValueError(f"robot port {value} is outside 1..65535: {_USAGE} (NAOqi's port is 9559)")
    return value


_port = parse_port
