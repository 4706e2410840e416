"""What the data logger records: kinds of data (spec table 4's topics_list) or topic names.

Kinds stand for groups of topics whose names come from configuration; any other valid ROS
topic name is recorded as it is (spec 8.3: "record any type of data").
"""
import re
from types import MappingProxyType

from peppertrace.core.interfaces import InterfaceError
from peppertrace.core.pepper import ARM_COMMAND_TOPICS
from . import topics

# Roles of the topics the kinds refer to, with the topic contract's names as defaults.
DEFAULT_TOPICS = MappingProxyType({
    "left_arm_command": ARM_COMMAND_TOPICS["left"],
    "right_arm_command": ARM_COMMAND_TOPICS["right"],
    "head_command": topics.HEAD_COMMAND,
    "left_hand_command": topics.LEFT_HAND_COMMAND,
    "right_hand_command": topics.RIGHT_HAND_COMMAND,
    "joint_angles": topics.JOINT_ANGLES,
    "joint_states": topics.JOINT_STATES,
    "color": topics.COLOR_IMAGE,
    "color_info": topics.CAMERA_INFO,
    "depth": topics.DEPTH_IMAGE,
    "skeleton_feed": topics.SKELETON_FEED,
})

KINDS = MappingProxyType({
    "estimated_angles": ("left_arm_command", "right_arm_command", "head_command",
                         "left_hand_command", "right_hand_command", "joint_angles"),
    "measured_angles": ("joint_states",),
    "camera": ("color", "color_info", "depth"),
    "skeleton_feed": ("skeleton_feed",),
})

ARM_COMMAND_ROLES = ("left_arm_command", "right_arm_command")
# The head's and the hands' controllers, replayed through the rule like the arms. Recordings
# made before they were imitated lack them, and still hold estimated_angles in full.
PART_COMMAND_ROLES = {"head": "head_command", "left_hand": "left_hand_command",
                      "right_hand": "right_hand_command"}
OPTIONAL_ROLES = frozenset(PART_COMMAND_ROLES.values())

# Each topic is one `rosbag record` process: a cap keeps a RECORD[...] from anyone on the ROS
# network from starting hundreds (data_logger.max_record_topics changes it).
MAX_RECORD_TOPICS = 32

# ROS graph resource names: segments start with a letter, then letters, digits, '_'.
_TOPIC = re.compile(r"^/[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*$")


def topic_roles(topics=None):
    """The role -> topic table: defaults overridden by `topics` (unknown roles refused)."""
    table = dict(DEFAULT_TOPICS)
    for role, name in (topics or {}).items():
        if role not in table:
            raise InterfaceError(f"unknown topic role {role!r} in the data logger's topics: "
                                 f"use one of {', '.join(DEFAULT_TOPICS)}")
        table[role] = check_topic(name)
    return table


def check_topic(name):
    """Return a global topic name, or raise InterfaceError naming the rule.

    A name without a leading '/' is refused rather than made global, so a mistyped kind
    ("estimated_angle") is reported instead of silently recording an empty topic.
    """
    if not isinstance(name, str) or not _TOPIC.match(name.strip()):
        shown = repr(name) if len(repr(name)) <= 60 else repr(name)[:57] + "..."
        raise InterfaceError(
            f"{shown} is neither a kind of data nor a topic name: use one of "
            f"{', '.join(KINDS)}, or a global topic like /demonstration_recorder/unit_test "
            "(segments of letters, digits and '_', each starting with a letter)")
    return name.strip()


def resolve_selection(selection, topics=None, max_topics=MAX_RECORD_TOPICS):
    """Kinds and topic names -> the ordered list of distinct topics to record (at most
    `max_topics` of them)."""
    roles = topic_roles(topics)
    if isinstance(selection, str):
        selection = [selection]
    items = [s.strip() if isinstance(s, str) else s for s in (selection or [])]
    items = [s for s in items if s != ""]
    if not items:
        raise InterfaceError("nothing to record: name at least one of "
                             f"{', '.join(KINDS)} or a topic, e.g. RECORD[estimated_angles]")
    if len(items) > max_topics:
        raise InterfaceError(f"RECORD names {len(items)} kinds or topics; at most "
                             f"{max_topics} can be recorded at once (one rosbag record each): "
                             "name fewer, or raise data_logger.max_record_topics")
    resolved = []
    for item in items:
        names = ([roles[r] for r in KINDS[item]] if item in KINDS else [check_topic(item)])
        for name in names:
            if name not in resolved:
                resolved.append(name)
    if len(resolved) > max_topics:
        raise InterfaceError(f"RECORD[{', '.join(items)[:200]}] means {len(resolved)} topics; "
                             f"at most {max_topics} can be recorded at once (one rosbag record "
                             "each): name fewer, or raise data_logger.max_record_topics")
    return resolved


def arm_command_topics(topics=None):
    roles = topic_roles(topics)
    return [roles[r] for r in ARM_COMMAND_ROLES]


def kinds_of(recorded_topics, topics=None):
    """Describe recorded topics as the kinds they touch, plus any other topics."""
    roles = topic_roles(topics)
    recorded = list(recorded_topics)
    described, covered = [], set()
    for kind, kind_roles in KINDS.items():
        names = {roles[r] for r in kind_roles}
        if names & set(recorded):
            described.append(kind)
            covered |= names
    return described + [t for t in recorded if t not in covered]
