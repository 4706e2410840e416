"""The folders of src/peppertrace are the dependency rule (peppertrace.apps.layers checks it).

The rule is read from the source with `ast`, so the checker also runs on a made-up tree with
one violation of each kind: it must name every one of them. The pure core is also imported
for real, to see that no ROS, Qt, OpenCV or MediaPipe module comes along.
"""
import pathlib
import subprocess
import sys

import pytest

from peppertrace.apps import layers

SRC = pathlib.Path(__file__).resolve().parents[2] / "src"
CORE = SRC / "peppertrace" / "core"
IO = SRC / "peppertrace" / "io"
TESTS = SRC.parent / "test"
ROS_OR_QT = sorted(layers.ROS | layers.QT)


def test_the_real_tree_keeps_the_rule():
    assert layers.check(SRC) == []


def test_no_test_module_is_over_the_line_limit():
    """The tests keep the source's size rule too: no .py file under test/ over MAX_LINES."""
    counts = {p.relative_to(TESTS.parent).as_posix():
              len(p.read_text(encoding="utf-8").splitlines()) for p in sorted(TESTS.rglob("*.py"))}
    over = {name: n for name, n in counts.items() if n > layers.MAX_LINES}
    assert over == {}, (f"more than {layers.MAX_LINES} lines, split by job: "
                        + ", ".join(f"{name} ({n})" for name, n in over.items()))


def _tree(tmp_path, files):
    root = tmp_path / "src"
    for rel, text in {"peppertrace/__init__.py": "", "peppertrace/core/__init__.py": "",
                      "peppertrace/core/pepper.py": "import numpy\n",
                      "peppertrace/io/__init__.py": "", "peppertrace/ros/__init__.py": "",
                      "peppertrace/ros/nodes/__init__.py": "", "peppertrace/gui/__init__.py": "",
                      "peppertrace/apps/__init__.py": "", "peppertrace/showcase/__init__.py": "",
                      **files}.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root


def test_a_clean_made_up_tree_passes(tmp_path):
    root = _tree(tmp_path, {"peppertrace/io/pose.py": "import cv2\nfrom ..core import pepper\n",
                            "peppertrace/ros/node_body.py": "import rospy\nfrom peppertrace.io import pose\n",
                            "peppertrace/ros/nodes/x.py": "from peppertrace.ros import node_body\n"})
    assert layers.check(root) == []


@pytest.mark.parametrize("rel, text, expected", [
    ("peppertrace/core/bad.py", "import cv2\n", "core imports cv2"),
    ("peppertrace/core/bad.py", "def f():\n    import rospy\n", "core imports rospy"),
    ("peppertrace/core/bad.py", "from .. import paths\n", "core imports peppertrace.paths"),
    ("peppertrace/core/bad.py", "from peppertrace.io import pose\n", "core imports peppertrace.io"),
    ("peppertrace/io/bad.py", "import rospy\n", "io imports rospy"),
    ("peppertrace/io/bad.py", "from PyQt5 import QtCore\n", "io imports PyQt5"),
    ("peppertrace/io/bad.py", "from peppertrace.ros import x\n", "io imports peppertrace.ros"),
    ("peppertrace/ros/bad.py", "from peppertrace.gui import model\n", "ros imports peppertrace.gui"),
    ("peppertrace/ros/bad.py", "import PyQt5.QtCore\n", "ros imports PyQt5"),
    ("peppertrace/gui/bad.py", "import rospy\n", "gui imports rospy"),
    ("peppertrace/gui/bad.py", "from peppertrace.ros import images\n", "gui imports peppertrace.ros"),
    ("peppertrace/apps/bad.py", "from peppertrace.showcase import run\n", "apps imports peppertrace.showcase"),
    ("peppertrace/showcase/bad.py", "from peppertrace.gui import model\n", "showcase imports peppertrace.gui"),
    ("peppertrace/ros/bad.py", "from peppertrace.ros.nodes import x\n", "nothing imports an executable"),
    ("peppertrace/core/big.py", "x = 1\n" * 401, "401 lines, more than 400"),
    ("peppertrace/ros/nodes/fat.py", "x = 1\n" * 81, "81 lines, more than 80"),
    ("peppertrace/extra/mod.py", "", "extra/ is no layer"),
])
def test_each_kind_of_violation_is_found(tmp_path, rel, text, expected):
    files = {rel: text, "peppertrace/io/pose.py": "", "peppertrace/ros/images.py": "",
             "peppertrace/ros/x.py": "", "peppertrace/gui/model.py": "",
             "peppertrace/showcase/run.py": "", "peppertrace/ros/nodes/x.py": "",
             "peppertrace/paths.py": ""}
    problems = layers.check(_tree(tmp_path, files))
    assert len(problems) == 1, problems
    assert expected in problems[0] and rel.split("/", 1)[1] in problems[0]


def test_more_than_three_loose_modules_is_a_violation(tmp_path):
    root = _tree(tmp_path, {f"peppertrace/m{k}.py": "" for k in range(4)})
    assert any("4 loose modules" in p for p in layers.check(root))


def test_the_named_seam_is_the_only_way_from_gui_to_ros(tmp_path):
    seam = {"peppertrace/ros/images.py": "",
            "peppertrace/gui/ros_bridge.py": "import rospy\nfrom peppertrace.ros.images import x\n"}
    assert layers.check(_tree(tmp_path, seam)) == []


def test_the_command_line_reports_and_fails(tmp_path):
    root = _tree(tmp_path, {"peppertrace/core/bad.py": "import cv2\n"})
    out = subprocess.run([sys.executable, "-m", "peppertrace.apps.layers", str(root)],
                         capture_output=True, text=True)
    assert out.returncode == 1 and "core imports cv2" in out.stdout


def test_the_statechart_registry_names_no_model_of_the_app():
    text = (CORE / "statechart" / "registry.py").read_text()
    assert "DemonstrationModel" not in text and "peppertrace.core.demonstration" not in text


def _imported_after(modules):
    code = ("import sys, importlib\n"
            f"for m in {modules!r}: importlib.import_module(m)\n"
            f"bad = sorted(m for m in sys.modules if m.split('.')[0] in "
            f"{ROS_OR_QT + ['cv2', 'mediapipe']!r})\n"
            "print(','.join(bad))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout.strip()


def _modules(folder, package):
    return sorted(package + "." + ".".join(p.relative_to(folder).with_suffix("").parts)
                  for p in folder.rglob("*.py") if p.name != "__init__.py")


def test_importing_every_core_module_loads_no_ros_qt_opencv_or_mediapipe():
    assert _imported_after(_modules(CORE, "peppertrace.core")) == ""


def test_importing_every_io_module_loads_no_ros_or_qt():
    loaded = _imported_after(_modules(IO, "peppertrace.io"))
    assert [m for m in loaded.split(",") if m and m.split(".")[0] in ROS_OR_QT] == []


def test_architecture_doc_shows_the_rule_the_checker_enforces():
    from peppertrace.apps import docs

    text = (SRC.parent / "docs" / "ARCHITECTURE.md").read_text(encoding="utf-8")
    assert docs.architecture(text) == text, "run 'make docs' and commit docs/ARCHITECTURE.md"
    assert "```mermaid" in text and "| core | `src/peppertrace/core/` | - |" in text


def test_every_executable_runs_its_ros_nodes_module_through_bootstrap():
    import re

    scripts = sorted(p for p in (SRC.parent / "nodes").iterdir() if p.name != "_bootstrap.py")
    modules = {p.stem for p in (SRC / "peppertrace" / "ros" / "nodes").glob("*.py")} - {"__init__"}
    named = {}
    for script in scripts:
        m = re.search(r'^run\("peppertrace\.ros\.nodes\.(\w+)", __file__\)$', script.read_text(),
                      re.M)
        assert m, f"{script.name} does not run a peppertrace.ros.nodes module via _bootstrap"
        named[script.name] = m.group(1)
    assert set(named.values()) == modules, (named, modules)
    for module in modules:
        text = (SRC / "peppertrace" / "ros" / "nodes" / f"{module}.py").read_text()
        assert re.search(r"^def main\(", text, re.M), module
