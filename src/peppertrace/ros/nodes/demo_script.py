"""demo_script node executable: runs a showcase script (peppertrace.showcase.script) against the
recorder.
"""
import json
import sys
from pathlib import Path

import rospy

from peppertrace.core.showcase_script import ScriptError, load_script
from peppertrace.paths import config_dir
from peppertrace.ros.recorder_client import StepFailed
from peppertrace.showcase.script import COMPONENT, DemoScript
from peppertrace.core import topics


def _write_result(path, result):
    if path:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")


def main(argv=None):
    rospy.init_node("demo_script")
    path = rospy.get_param("~script", str(config_dir() / "demo_script.yaml"))
    result_path = rospy.get_param("~result", "")
    result = {"ok": False, "script": path, "message": "", "recording": None, "steps": []}
    try:
        probe = load_script(path)
        overrides = {k: rospy.get_param("~" + k) for k in probe.defaults
                     if rospy.has_param("~" + k) and rospy.get_param("~" + k) != ""}
        script = load_script(path, overrides)
    except ScriptError as exc:
        rospy.logfatal(f"[{COMPONENT}] {exc}")
        result["message"] = str(exc)
        _write_result(result_path, result)
        return 2
    node = DemoScript(script, *(rospy.get_param("~" + k, d) for k, d in (
        ("commands_topic", topics.GUI_COMMANDS), ("state_topic", topics.STATE),
        ("demos_topic", topics.RECORDINGS), ("logs_topic", topics.SYSTEM_LOGS))))
    code = 0
    try:
        node.run()
        result.update(ok=True, message="every step succeeded")
    except StepFailed as exc:
        step = len(node.done) + 1
        text = f"step {step} failed: {exc}"
        node.log("ERROR", text)
        result["message"] = text
        code = 1
    result["recording"] = node.values.get("recording")
    result["recording_paths"] = node.values.get("recording_paths", [])
    result["steps"] = node.done
    _write_result(result_path, result)
    rospy.sleep(0.3)   # let the last log line leave
    return code


if __name__ == "__main__":
    sys.exit(main())
