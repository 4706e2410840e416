"""Documentation generated from the code, so it cannot drift: the configuration reference.

    python -m peppertrace.apps.docs config OUT.md     (make docs)
    python -m peppertrace.apps.docs check OUT.md      (make test: fails when OUT.md is stale)
"""
import sys
from pathlib import Path

from peppertrace.core.config import describe

HEADER = """# Configuration reference

Generated from the schemas in the code by `make docs`; `make test` fails when this file is
stale. Every node checks its file at start: a missing key takes the default below, an unknown
or mistyped key stops the node with a message naming the file, the key and the fix.
"""


def _sections():
    from peppertrace.core import recorder_config, robot_config, skeletal_config
    from peppertrace.gui import config as gui_config

    return [
        ("config/skeletal_model.yaml (skeletal_model node)", skeletal_config.SCHEMA),
        ("config/demonstration_recorder.yaml (demonstration_recorder node)", recorder_config.SCHEMA),
        ("config/demonstration_recorder.yaml: data_logger (spec table 4)", recorder_config.DATA_LOGGER),
        ("config/demonstration_recorder.yaml: replay", recorder_config.REPLAY),
        ("config/demonstration_recorder.yaml: inputs", recorder_config.INPUTS),
        ("config/robot.yaml (robot handlers)", robot_config.ROBOT_SCHEMA),
        ("config/robot.yaml: sim, pepper and any other robot's section", robot_config.HANDLER_SCHEMA),
        ("config/pepper_sim.yaml (pepper_sim node)", robot_config.PEPPER_SIM_SCHEMA),
        ("config/demonstration_gui.yaml (demonstration_gui node)", gui_config.SCHEMA),
    ]


def config_reference():
    parts = [HEADER]
    for title, schema in _sections():
        parts.append(f"\n## {title}\n\n{describe(schema)}\n")
    return "".join(parts)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 2 or argv[0] not in ("config", "check"):
        print(__doc__, file=sys.stderr)
        return 2
    out = Path(argv[1])
    text = config_reference()
    if argv[0] == "config":
        out.write_text(text, encoding="utf-8")
        print(f"wrote {out}")
        return 0
    if not out.exists() or out.read_text(encoding="utf-8") != text:
        print(f"{out} is stale: regenerate it with 'make docs' and commit it", file=sys.stderr)
        return 1
    print(f"{out} is up to date")
    return 0


if __name__ == "__main__":
    sys.exit(main())
