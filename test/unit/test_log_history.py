"""Merging the recorder's latched log history into a log box that already shows some lines."""
import pytest

from peppertrace.gui.log_history import earlier_lines, parse_history

A, B, C, D = "[INFO] [R] a", "[INFO] [R] b", "[WARN] [R] c", "[INFO] [R] d"


def test_lines_the_box_has_not_seen_go_above_it():
    # b, c and d came live (the live subscription connected first); a is from before.
    assert earlier_lines([A, B, C], [B, C, D]) == [A]


def test_nothing_seen_keeps_the_whole_history():
    assert earlier_lines([A, B], ["[INFO] [Skeletal Model] x"]) == [A, B]


def test_everything_seen_adds_nothing():
    assert earlier_lines([A, B], [A, B, C]) == []


@pytest.mark.parametrize("text,fragment", [
    ("not json", "not JSON"), ('{"a": 1}', "not a list"), ("[1, 2]", "not a list")])
def test_bad_history_names_the_problem(text, fragment):
    with pytest.raises(ValueError, match=fragment):
        parse_history(text)
