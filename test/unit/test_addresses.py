"""CONNECT's robot address is checked before anything starts."""
import pytest

from peppertrace.core.addresses import parse_port, validate_robot_address


@pytest.mark.parametrize("ip, port, expected", [
    ("192.168.1.10", 9559, ("192.168.1.10", 9559)),
    (" 10.0.0.2 ", "9559", ("10.0.0.2", 9559)),
    ("pepper.local", 9559, ("pepper.local", 9559)),
    ("pepper-01", "1", ("pepper-01", 1)),
    ("sim", None, ("sim", None)),
    ("SIM", "", ("sim", None)),
    ("sim", 9559, ("sim", 9559)),
])
def test_accepted(ip, port, expected):
    assert validate_robot_address(ip, port) == expected


@pytest.mark.parametrize("ip, port, words", [
    ("", 9559, "no robot address"),
    (None, 9559, "no robot address"),
    ("192.168.1.300", 9559, "neither an IPv4 address nor a host name"),
    ("192.168.1", 9559, "neither an IPv4"),
    ("pep per", 9559, "neither an IPv4"),
    ("-pepper", 9559, "neither an IPv4"),
    ("::1", 9559, "is IPv6"),
    ("192.168.1.10", "abc", "not a whole number"),
    ("192.168.1.10", None, "not a whole number"),
    ("192.168.1.10", 0, "outside 1..65535"),
    ("192.168.1.10", 70000, "outside 1..65535"),
    ("192.168.1.10", -1, "outside 1..65535"),
    ("192.168.1.10", "-1", "not a whole number"),
    ("192.168.1.10", True, "not a whole number"),
])
def test_refused_with_a_message_saying_what_to_do(ip, port, words):
    with pytest.raises(ValueError, match=words) as info:
        validate_robot_address(ip, port)
    assert "CONNECT,<ip>,<port>" in str(info.value)


# int() takes all of these as 9559; a port is written with the ASCII digits only.
LOOSE_PORTS = ["+9559", "9_559", "\u0669\u0665\u0665\u0669", "\uff19\uff15\uff15\uff19",
               "9559.0", "0x2557", "9 559", "\u0e59\u0e55\u0e55\u0e59", "", "95590", 9559.0]


@pytest.mark.parametrize("port", LOOSE_PORTS)
def test_loose_ports_do_not_parse(port):
    with pytest.raises(ValueError, match="CONNECT,<ip>,<port>"):
        parse_port(port)
    with pytest.raises(ValueError):
        validate_robot_address("192.168.1.10", port)


@pytest.mark.parametrize("port, value", [("9559", 9559), (" 1 ", 1), ("65535", 65535), (80, 80)])
def test_plain_ports_parse(port, value):
    assert parse_port(port) == value
