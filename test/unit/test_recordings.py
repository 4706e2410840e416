"""Recordings library: naming, numbering, listing, and never touching files outside data_dir."""
import os

import pytest

from peppertrace.core import recordings as lib
from peppertrace.core.interfaces import InterfaceError
from peppertrace.core.record_topics import kinds_of, resolve_selection


def _touch(path, text="x"):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


@pytest.mark.parametrize("name", ["unit_test", "demo-2", "wave.v1", "_x", "A" * 100])
def test_good_names_pass(name):
    assert lib.check_name(name) == name


@pytest.mark.parametrize("name", ["", "a/b", "..", "a..b", "../x", "/abs", ".hidden", "-rf",
                                  "a\\b", "a b", "x" * 101, None, 3, "a\x00b",
                                  # Unicode letters and look-alikes: fullwidth 'ａ', Cyrillic 'а'
                                  "Grüße", "\uff41bc", "\u0430bc", "\u0661\u0662",
                                  "\u6f22" * 100,          # 100 CJK characters = 300 bytes
                                  "abc\n", "abc\r", "abc\t", "ab\u200bc", ".trash"])
def test_bad_names_refused_with_the_rule(name):
    with pytest.raises(InterfaceError, match="not allowed: use"):
        lib.check_name(name)


def test_topic_to_what_matches_the_spec_example():
    assert lib.topic_to_what("/demonstration_recorder/unit_test") == \
        "demonstration_recorder_unit_test"


def test_next_index_counts_every_left_over_file(tmp_path):
    assert lib.next_index(tmp_path / "missing") == 1
    _touch(tmp_path / "demo_1_a.bag")
    _touch(tmp_path / "demo_4_b.bag.active")
    _touch(tmp_path / "demo_7_b.bag.orig.active")
    _touch(tmp_path / "notes_9.txt")
    assert lib.next_index(tmp_path) == 8


def test_bag_paths_one_per_topic_and_collisions_refused(tmp_path):
    paths = lib.bag_paths(tmp_path, 3, ["/joint_states", "/a/b"])
    assert [p.name for p in paths] == ["demo_3_joint_states.bag", "demo_3_a_b.bag"]
    with pytest.raises(InterfaceError, match="same bag file name"):
        lib.bag_paths(tmp_path, 1, ["/a/b_c", "/a_b/c"])


def test_list_groups_recordings_and_uses_info(tmp_path):
    _touch(tmp_path / "wave" / "demo_1_joint_states.bag")
    _touch(tmp_path / "wave" / "demo_2_joint_states.bag")
    _touch(tmp_path / "wave" / "demo_2_a_b.bag")
    _touch(tmp_path / "wave" / "readme.txt")
    _touch(tmp_path / "empty" / "x.txt")
    info = {"start": 100.0, "end": 102.5, "topics": ["/t"], "messages": 5}
    demos = lib.list_demos(tmp_path, info_of=lambda p: info)
    assert [d.name for d in demos] == ["wave"]
    recs = demos[0].recordings
    assert [r.index for r in recs] == [1, 2]
    assert sorted(recs[1].whats) == ["a_b", "joint_states"]
    assert recs[1].duration == pytest.approx(2.5) and recs[1].messages == 10
    assert demos[0].to_dict()["recordings"][1]["ref"] == "wave/demo_2"
    assert lib.latest_recording(tmp_path, "wave").index == 2
    assert lib.latest_recording(tmp_path, "wave", 1).index == 1


def test_delete_recording_then_demo(tmp_path):
    a = _touch(tmp_path / "wave" / "demo_1_x.bag")
    b = _touch(tmp_path / "wave" / "demo_2_x.bag")
    assert lib.delete_demo(tmp_path, "wave/demo_1") == [a]
    assert not a.exists() and b.exists()
    lib.delete_demo(tmp_path, "wave")
    assert not (tmp_path / "wave").exists()
    with pytest.raises(InterfaceError, match="LIST_DEMOS"):
        lib.delete_demo(tmp_path, "wave")


def test_delete_keeps_foreign_files_and_refuses_active(tmp_path):
    _touch(tmp_path / "wave" / "demo_1_x.bag")
    keep = _touch(tmp_path / "wave" / "notes.txt")
    lib.delete_demo(tmp_path, "wave")
    assert keep.exists()
    _touch(tmp_path / "live" / "demo_1_x.bag.active")
    with pytest.raises(InterfaceError, match="still being written"):
        lib.delete_demo(tmp_path, "live")


def test_rename(tmp_path):
    _touch(tmp_path / "old" / "demo_1_x.bag")
    _touch(tmp_path / "taken" / "demo_1_x.bag")
    assert lib.rename_demo(tmp_path, "old", "new") == (tmp_path / "new").resolve()
    assert (tmp_path / "new" / "demo_1_x.bag").exists()
    with pytest.raises(InterfaceError, match="exists already"):
        lib.rename_demo(tmp_path, "new", "taken")
    with pytest.raises(InterfaceError, match="no demo"):
        lib.rename_demo(tmp_path, "nothing", "x")


def test_nothing_outside_data_dir_is_touched(tmp_path):
    data = tmp_path / "data"
    outside = tmp_path / "outside"
    victim = _touch(outside / "demo_1_x.bag")
    _touch(data / "ok" / "demo_1_x.bag")
    # A link inside data_dir pointing out of it must not be followed by delete or rename.
    os.symlink(outside, data / "link")
    attempts = ["../outside", "..", "link", "link/demo_1", "/etc", str(outside), "ok/../../outside",
                "ok/demo_1/../..", "."]
    for ref in attempts:
        with pytest.raises(InterfaceError):
            lib.delete_demo(data, ref)
        with pytest.raises(InterfaceError):
            lib.rename_demo(data, ref, "fresh")
        with pytest.raises(InterfaceError):
            lib.rename_demo(data, "ok", ref)
    assert victim.exists() and sorted(os.listdir(outside)) == ["demo_1_x.bag"]
    assert "link" not in [d.name for d in lib.list_demos(data)]
    with pytest.raises(InterfaceError, match="outside the data directory"):
        lib.inside(data, "/etc/passwd")


def test_selection_kinds_topics_and_errors():
    topics = resolve_selection(["estimated_angles", "measured_angles", "/joint_states", "/x/y"])
    assert topics == ["/pepper_dcm/LeftArm_controller/command",
                      "/pepper_dcm/RightArm_controller/command",
                      "/pepper_dcm/Head_controller/command",
                      "/pepper_dcm/LeftHand_controller/command",
                      "/pepper_dcm/RightHand_controller/command", "/peppertrace/joint_angles",
                      "/joint_states", "/x/y"]
    assert resolve_selection("camera", {"color": "/cam/rgb"})[0] == "/cam/rgb"
    for bad in ["no such kind", "/a//b", "1abc", "/a/../b", "x/y", "estimated_angle"]:
        with pytest.raises(InterfaceError, match="estimated_angles, measured_angles, camera"):
            resolve_selection([bad])
    with pytest.raises(InterfaceError, match="nothing to record"):
        resolve_selection([" "])
    with pytest.raises(InterfaceError, match="unknown topic role"):
        resolve_selection(["camera"], {"colour": "/x"})
    assert kinds_of(["/joint_states", "/t"]) == ["measured_angles", "/t"]
