"""CONNECT's robot address is checked before anything starts."""
import pytest

from peppertrace.core.addresses import validate_robot_address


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
    ("192.168.1.10", -1, "not a whole number"),
    ("192.168.1.10", True, "not a whole number"),
])
def test_refused_with_a_message_saying_what_to_do(ip, port, words):
    with pytest.raises(ValueError, match=words) as info:
        validate_robot_address(ip, port)
    assert "CONNECT,<ip>,<port>" in str(info.value)
