"""The Recordings box's details panel: quality figures and EXPORT, run as the real `peppertrace`
commands on real bags, in the real window on a real master."""
import json
from pathlib import Path

import pytest
from PyQt5.QtWidgets import QFileDialog
from std_msgs.msg import String

from peppertrace.core import gesture_formats as fmt
from peppertrace.core.gesture import lead_in_time
from peppertrace.core.pepper import ARM_JOINTS
from peppertrace.apps import gui_sample as sample
from peppertrace.gui import gesture_model, model

pytestmark = [pytest.mark.gui, pytest.mark.ros]


@pytest.fixture(scope="module")
def demos(tmp_path_factory):
    """(/peppertrace/demos JSON, its entries) of sample.write_demo_bags's library."""
    text = sample.write_demo_bags(tmp_path_factory.mktemp("library"))
    return text, {e.ref: e for e in model.parse_demos(text)}


def show(window, publisher, qtbot, demos, ref):
    publisher("demos_topic", String, latch=True).publish(String(data=demos[0]))
    qtbot.waitUntil(lambda: window.library.table.rowCount() == 4, timeout=5000)
    assert window.library.select(ref)
    details = window.details
    qtbot.waitUntil(lambda: details.figures is not None, timeout=60000)
    return details


def test_selecting_a_recording_shows_its_quality(window, publisher, qtbot, demos):
    details = show(window, publisher, qtbot, demos, "wave_hello/demo_1")
    f = details.figures
    assert f["source"] == "wave_hello/demo_1"
    assert f["duration_s"] == pytest.approx(12.4, abs=0.01)   # 5 Hz, 63 commands
    assert f["commands"] == 63 and set(f["joints"]) == set(ARM_JOINTS)
    assert f["tracked_share"] == pytest.approx(1.0)
    text = details.figures_label.text()
    assert "wave_hello/demo_1" in text and "tracked 100%" in text
    assert details.picture.pixmap() is not None and not details.picture.pixmap().isNull()
    # Another recording, then back: measured once each.
    window.library.select("point_left/demo_1")
    qtbot.waitUntil(lambda: details.figures is not None and details.figures["source"] ==
                    "point_left/demo_1", timeout=60000)
    assert details.figures["duration_s"] == pytest.approx(8.4, abs=0.01)
    window.library.select("wave_hello/demo_1")
    assert details.figures["source"] == "wave_hello/demo_1"
    # The recording still being written has no figures and cannot be exported.
    window.library.select("wave_hello/demo_3")
    assert "still being recorded" in details.figures_label.text()
    assert not details.export_button.isEnabled()


def test_export_writes_the_trimmed_time_scaled_gesture(window, publisher, qtbot, demos,
                                                       tmp_path, monkeypatch):
    details = show(window, publisher, qtbot, demos, "wave_hello/demo_1")
    target = tmp_path / "wave"          # the extension follows the format
    asked = []

    def save(parent, title, start, filters, options=None):
        asked.append((start, filters))
        return str(target), filters
    monkeypatch.setattr(QFileDialog, "getSaveFileName", save)
    details.format_box.setCurrentText("qianim")
    details.start_edit.setText("2")
    details.end_edit.setText("10")
    details.speed_edit.setText("2")
    with qtbot.waitSignal(details.exported, timeout=60000) as done:
        details.export_button.click()
    assert done.args == [0, str(target) + ".qianim"]
    assert asked[0][0].endswith("wave_hello_demo1.qianim") and "qianim" in asked[0][1]
    curves = fmt.read_qianim(Path(done.args[1]).read_text())
    assert list(curves) == list(ARM_JOINTS)
    end = max(c["frames"][-1] / c["fps"] for c in curves.values())
    # 8 s of the recording at twice the speed, after the lead-in (slow enough: no re-timing).
    assert end == pytest.approx(lead_in_time(ARM_JOINTS, 1.0) + 4.0, abs=0.01)
    assert any("[GUI] peppertrace export: wrote" in line for line in window.log_view.lines())


def test_bad_fields_are_refused_before_any_dialog(window, publisher, qtbot, demos, tmp_path,
                                                  monkeypatch):
    details = show(window, publisher, qtbot, demos, "wave_hello/demo_1")

    def no_dialog(*args, **kwargs):
        raise AssertionError("the file dialog must not open for bad fields")
    monkeypatch.setattr(QFileDialog, "getSaveFileName", no_dialog)
    for start, end, speed, words in (("", "", "0", "speed '0'"), ("5", "1", "1", "not before"),
                                     ("x", "", "1", "trim start 'x'")):
        details.start_edit.setText(start)
        details.end_edit.setText(end)
        details.speed_edit.setText(speed)
        details.export_button.click()
        assert words in window.log_view.lines()[-1], window.log_view.lines()[-1]
    # A failing export (its folder is gone) shows the command's own line.
    monkeypatch.setattr(QFileDialog, "getSaveFileName",
                        lambda *a, **k: (str(tmp_path / "gone" / "w.json"), ""))
    details.format_box.setCurrentText("json")
    details.start_edit.setText("")
    details.speed_edit.setText("1")
    with qtbot.waitSignal(details.exported, timeout=60000) as done:
        details.export_button.click()
    assert done.args[0] == 2
    assert "[ERROR] [GUI] peppertrace export: error: --out" in window.log_view.lines()[-1]


def test_command_lines_and_a_recording_elsewhere(demos, tmp_path):
    entry = demos[1]["wave_hello/demo_2"]
    argv = gesture_model.export_argv(entry, "csv", tmp_path / "a.csv", " 1.5", "", "0.5")
    assert argv[argv.index("export") + 1] == "wave_hello/demo_2"
    assert argv[argv.index("--start") + 1] == "1.5" and "--end" not in argv
    assert Path(argv[argv.index("--data-dir") + 1]) == Path(entry.paths[0]).parent.parent
    elsewhere = model.RecordingEntry(**{**entry.__dict__, "paths": ("/robot/pc/x.bag",)})
    with pytest.raises(ValueError, match="not on this computer"):
        gesture_model.report_argv(elsewhere, tmp_path)
    lines = gesture_model.summary(json.loads(json.dumps({
        "duration_s": 2.0, "commands": 20, "tracked_share": 0.5,
        "tracked_share_per_arm": {"left": 0.5}, "clamped_commands": 1,
        "speed_limited_commands": 2, "smoothness_ldlj": {"LShoulderPitch": -6.0},
        "joints": {"LShoulderPitch": {"max_speed_rad_s": 1.0, "time_at_limit_share": 0.25}}})))
    assert lines[0] == "2.0 s, 20 commands, tracked 50% (left 50%)"
    assert "clamped 1, speed-limited 2" in lines[1] and "25%" in lines[3]
