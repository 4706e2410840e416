"""The topic contract: each default topic name is written once, in core/topics.py."""
import ast
import functools
import pathlib

import pytest

from peppertrace.core import topics
from peppertrace.core import recorder_config, robot_config, skeletal_config
from peppertrace.gui import config as gui_config

SRC = pathlib.Path(__file__).resolve().parents[2] / "src" / "peppertrace"
NAMES = [name for name, _, _ in topics.CONTRACT]


@functools.lru_cache(maxsize=None)
def _literals(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant)
            and isinstance(n.value, str)}


@pytest.mark.parametrize("name", NAMES)
def test_each_topic_name_is_a_literal_in_one_module_only(name):
    """A default is typed once; prose (docstrings, messages) may still name the topic."""
    holders = sorted(str(p.relative_to(SRC)) for p in SRC.rglob("*.py") if name in _literals(p))
    assert holders == ["core/topics.py"], holders


def test_the_gui_commands_topic_is_in_one_module():
    holders = [p for p in SRC.rglob("*.py") if "/gui/commands" in p.read_text(encoding="utf-8")]
    assert [p.name for p in holders] == ["topics.py"]


def test_the_contract_names_each_topic_once():
    assert len(NAMES) == len(set(NAMES)) and all(n.startswith("/") for n in NAMES)


def test_config_schemas_take_their_defaults_from_the_contract():
    defaults = {key: spec[1] for schema in (skeletal_config.SCHEMA, recorder_config.SCHEMA,
                                            gui_config.SCHEMA)
                for key, spec in schema.items() if key.endswith(("_topic", "_service"))}
    assert defaults and set(defaults.values()) <= set(NAMES), defaults
    assert robot_config.PEPPER_SIM_SCHEMA["joint_states_topic"][1] == topics.JOINT_STATES


def test_the_log_history_follows_the_logs_topic():
    assert topics.log_history_topic(topics.SYSTEM_LOGS) == topics.SYSTEM_LOG_HISTORY
    assert topics.log_history_topic("/site/logs/") == "/site/logs/history"
