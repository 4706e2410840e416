"""Diagrams come from the YAML, and `check` notices when they no longer do."""
import shutil
import subprocess
import sys

from peppertrace.paths import demonstration_chart

CLI = [sys.executable, "-m", "peppertrace.apps.cli", "statecharts"]


def run(*args):
    return subprocess.run(CLI + list(args), capture_output=True, text=True)


def test_export_writes_svg_and_mermaid(tmp_path):
    out = run("export", "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    svg = (tmp_path / "demonstration.svg").read_text()
    mmd = (tmp_path / "demonstration.mmd").read_text()
    assert "<svg" in svg and "CameraLost" in svg
    assert mmd.startswith("stateDiagram-v2")
    assert "PepperTrace_Robot_Disconnected --> PepperTrace_Robot_Connecting: connect" in mmd


def test_committed_diagrams_are_current():
    out = run("check")
    assert out.returncode == 0, out.stderr


def test_check_fails_after_renaming_a_state(tmp_path):
    charts = tmp_path / "charts"
    charts.mkdir()
    shutil.copy(demonstration_chart(), charts / "demonstration.yaml")
    assert run("export", "--charts", str(charts), "--out", str(tmp_path / "d")).returncode == 0
    assert run("check", "--charts", str(charts), "--out", str(tmp_path / "d")).returncode == 0
    yaml_file = charts / "demonstration.yaml"
    text = yaml_file.read_text().replace("CameraLost", "CameraGone")
    yaml_file.write_text(text)
    out = run("check", "--charts", str(charts), "--out", str(tmp_path / "d"))
    assert out.returncode == 1
    assert "demonstration.mmd differs" in out.stderr
    assert "demonstration.svg was not generated from the current" in out.stderr


def test_configuration_reference_is_current_and_checked(tmp_path):
    from peppertrace.apps import docs
    from peppertrace.paths import SOURCE_ROOT

    assert docs.main(["check", str(SOURCE_ROOT / "docs" / "configuration.md")]) == 0
    stale = tmp_path / "configuration.md"
    stale.write_text(docs.config_reference().replace("| sync_slop |", "| sync_slope |"))
    assert docs.main(["check", str(stale)]) == 1
    assert docs.main(["config", str(stale)]) == 0
    assert docs.main(["check", str(stale)]) == 0
