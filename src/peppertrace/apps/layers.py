"""The dependency rule of src/peppertrace: its folders are the layers, this module checks them.

    python -m peppertrace.apps.layers [SRC]     print every violation (exit 1) or "ok"

`check(src)` reads every module's imports (also those inside functions) with `ast`, without
importing anything, so it runs on any tree: the real one (test/unit/test_layers.py) and a
made-up one with a violation in it (the same test, so the checker is seen to fail).
`table()` is the package table of docs/ARCHITECTURE.md (apps/docs.py keeps it in step).
"""
import ast
import sys
from pathlib import Path

PACKAGE = "peppertrace"
MAX_LINES = 400
MAX_NODE_LINES = 80   # ros/nodes/*: config, init_node, spin; the work lives in ros/
MAX_LOOSE = 3   # modules at the top of src/peppertrace, __init__.py not counted

ROS = {"rospy", "rosbag", "roslib", "rospkg", "rosgraph", "rostest", "genpy", "cv_bridge",
       "message_filters", "tf", "tf2_ros", "actionlib"}
QT = {"PyQt5", "PyQt6", "PySide2", "PySide6", "pyqtgraph", "sip"}
CORE_THIRD_PARTY = {"numpy", "scipy", "yaml", "transitions"}

# layer -> (what it is, the layers it may import). A layer is a folder; "ros.nodes" is the
# ros/nodes folder (the executables: they compose every layer below them and nothing imports
# them); "top" is a loose module such as paths.py.
LAYERS = {
    "core": ("pure logic: numpy, scipy, yaml, transitions and the standard library only",
             {"core"}),
    "io": ("devices and files without ROS: MediaPipe, frame sources, RealSense, drawing, "
           "input devices", {"core", "io"}),
    "ros": ("ROS 1 adapters (core.interfaces implementations, node bodies) and ROS utilities",
            {"core", "io", "ros", "top"}),
    "ros.nodes": ("one thin module per executable: config, init_node, spin",
                  {"core", "io", "ros", "gui", "showcase", "top"}),
    "gui": ("PyQt5 window, widgets, view model; ROS only through gui/ros_bridge.py",
            {"core", "io", "gui", "top"}),
    "apps": ("the `peppertrace` command (offline, camera, statecharts), generated docs",
             {"core", "io", "ros", "apps", "top"}),
    "showcase": ("`make demo`: run, report, the demo_script steps", {"core", "io", "ros",
                                                                   "showcase", "top"}),
    "bench": ("`make bench`: measures every layer", {"core", "io", "ros", "gui", "apps",
                                                     "showcase", "bench", "top"}),
    "top": ("loose modules (paths.py: where config/ and statecharts/ are)", {"top"}),
}
# Named seams: the only modules through which one layer reaches a layer its rule leaves out.
# (importing module or package prefix, imported module) pairs.
SEAMS = {
    ("peppertrace.gui.ros_bridge", "peppertrace.ros.images"),   # the GUI's one ROS bridge
    ("peppertrace.apps.docs", "peppertrace.gui.config"),        # documents the GUI's schema
    ("peppertrace.apps.screenshot", "peppertrace.gui"),         # make docs: the GUI picture
    ("peppertrace.apps.gui_sample", "peppertrace.gui"),
}
# External packages a layer must not import, and the one module of a layer allowed to.
FORBIDDEN = {
    "io": ROS | QT,
    "ros": QT,
    "gui": ROS,
}
EXTERNAL_SEAMS = {"peppertrace.gui.ros_bridge"}   # gui's only module that imports rospy


def module_name(path, src):
    parts = list(path.relative_to(src).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def layer_of(module):
    parts = module.split(".")
    if parts[0] != PACKAGE:
        return None
    if len(parts) < 2:
        return "top"
    if parts[1] == "ros" and len(parts) > 2 and parts[2] == "nodes":
        return "ros.nodes"
    return parts[1] if parts[1] in LAYERS else "top"


def imports(path, module, src):
    """(line, imported module) for every import statement in the file.

    `from peppertrace.gui import config` imports the module peppertrace.gui.config; a name
    that is no module (`from peppertrace.core.pepper import ARM_JOINTS`) counts as its module.
    """
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                yield node.lineno, sub if _is_module(sub, src) else target


def _is_module(name, src):
    rel = Path(*name.split("."))
    return (src / rel).with_suffix(".py").exists() or (src / rel / "__init__.py").exists()


def _seam(importer, imported):
    return any((importer == a or importer.startswith(a + ".")) and
               (imported == b or imported.startswith(b + ".")) for a, b in SEAMS)


def check(src):
    """Every violation of the rule in the tree under `src` (the folder holding peppertrace/)."""
    src = Path(src)
    root = src / PACKAGE
    problems = []
    loose = sorted(p.name for p in root.glob("*.py") if p.name != "__init__.py")
    if len(loose) > MAX_LOOSE:
        problems.append(f"{root}: {len(loose)} loose modules ({', '.join(loose)}); at most "
                        f"{MAX_LOOSE}: move them into the folder of their layer")
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(src.parent) if src.name == "src" else path.relative_to(src)
        module = module_name(path, src)
        layer = layer_of(module)
        n = len(path.read_text(encoding="utf-8").splitlines())
        if n > MAX_LINES:
            problems.append(f"{rel}: {n} lines, more than {MAX_LINES}: split it by job")
        elif layer == "ros.nodes" and n > MAX_NODE_LINES:
            problems.append(f"{rel}: {n} lines, more than {MAX_NODE_LINES} for an executable's "
                            "module: move the work into ros/ and keep config, init_node, spin")
        if layer == "top" and path.parent != root:
            problems.append(f"{rel}: folder {path.parent.name}/ is no layer: add it to "
                            "peppertrace.apps.layers.LAYERS or move the module")
        allowed = LAYERS[layer][1]
        for line, target in imports(path, module, src):
            top = target.split(".")[0]
            if top == PACKAGE:
                other = layer_of(target) or "top"
                if other == "ros.nodes" and layer != "ros.nodes":
                    problems.append(f"{rel}:{line}: imports {target}: nothing imports an "
                                    "executable's module; move the shared code into ros/")
                elif other not in allowed and other != layer and not _seam(module, target):
                    problems.append(f"{rel}:{line}: {layer} imports {target} ({other}); {layer} "
                                    f"may import {', '.join(sorted(allowed))} only")
            elif layer == "core":
                if top not in CORE_THIRD_PARTY and top not in sys.stdlib_module_names:
                    problems.append(f"{rel}:{line}: core imports {target}; core imports only "
                                    f"{', '.join(sorted(CORE_THIRD_PARTY))} and the standard "
                                    "library: move the code to io/ (or ros/, gui/)")
            elif top in FORBIDDEN.get(layer, ()) and module not in EXTERNAL_SEAMS:
                problems.append(f"{rel}:{line}: {layer} imports {target}, which {layer} must not "
                                f"import: {', '.join(sorted(FORBIDDEN[layer] & {top}))}")
    return problems


def table(src=None):
    """The layer table of docs/ARCHITECTURE.md, from LAYERS and SEAMS (the rule, not the
    modules: adding a module changes no documentation)."""
    rows = ["```mermaid", "graph TD"]
    for layer, (_, allowed) in LAYERS.items():
        for other in sorted(allowed - {layer}):
            rows.append(f"  {layer.replace('.', '_')}[{layer}] --> {other.replace('.', '_')}[{other}]")
    rows += ["```", "", "| layer | folder | may import | what it holds |", "|---|---|---|---|"]
    for layer, (what, allowed) in LAYERS.items():
        folder = ("src/peppertrace/*.py" if layer == "top"
                  else f"src/peppertrace/{layer.replace('.', '/')}/")
        may = ", ".join(sorted(allowed - {layer})) or "-"
        rows.append(f"| {layer} | `{folder}` | {may} | {what} |")
    external = [f"{layer} never imports {', '.join(sorted(names))}"
                for layer, names in FORBIDDEN.items()]
    rows += ["", f"Besides: core imports only {', '.join(sorted(CORE_THIRD_PARTY))} and the "
             "standard library; " + "; ".join(external) + f" (except "
             f"{', '.join(sorted(EXTERNAL_SEAMS))}); no module has more than {MAX_LINES} lines, no "
             f"executable's module (ros/nodes) more than {MAX_NODE_LINES}; "
             f"at most {MAX_LOOSE} modules lie loose in src/peppertrace.", "",
             "Named seams (the only crossings the rule leaves open):", ""]
    rows += [f"- `{a}` -> `{b}`" for a, b in sorted(SEAMS)]
    return "\n".join(rows) + "\n"


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    src = Path(argv[0]) if argv else Path(__file__).resolve().parents[2]
    problems = check(src)
    for p in problems:
        print(p)
    print("ok" if not problems else f"{len(problems)} violation(s) of the layer rule")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
