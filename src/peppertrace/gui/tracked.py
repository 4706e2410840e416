"""Which parts of the person are imitated now: the skeletal model's per-part tracking.

The skeletal model says it two ways: the latched status JSON on /skeletal_model/status holds
``"tracked": {"left_arm": bool, "right_arm": bool, "head": bool, "left_hand": bool,
"right_hand": bool}`` (about once a second), and its events topic says ``left_arm_found`` /
``left_arm_lost`` / ``right_arm_found`` / ``right_arm_lost`` the moment an arm comes or goes
(``person_lost``: nothing is tracked). `Tracking` keeps what they say; `TrackedView` shows it
as five lights; the stick figure dims the arms that are not imitated.
"""
import json

from PyQt5.QtWidgets import QHBoxLayout, QLabel, QSizePolicy, QWidget

PARTS = ("left_arm", "right_arm", "head", "left_hand", "right_hand")
LABELS = {"left_arm": "L arm", "right_arm": "R arm", "head": "head", "left_hand": "L hand",
          "right_hand": "R hand"}
EVENTS = {f"{arm}_{what}": (arm, what == "found") for arm in ("left_arm", "right_arm")
          for what in ("found", "lost")}
ON = "background: #1f6f3a; color: #f0f0f0; border-radius: 3px; padding: 0 3px; font-size: 8pt;"
OFF = "background: #2a2a2a; color: #777777; border-radius: 3px; padding: 0 3px; font-size: 8pt;"


class Tracking:
    """{part: bool or None} (None: not said yet) from status texts and event lines."""

    def __init__(self):
        self.parts = dict.fromkeys(PARTS)

    def from_status(self, text):
        """Take the status JSON's "tracked"; True when it said anything. ValueError for a
        malformed one (the caller tells the user once)."""
        try:
            status = json.loads(text)
        except ValueError:
            raise ValueError("/skeletal_model/status is not JSON: the skeletal model sends a "
                             "JSON object") from None
        tracked = status.get("tracked") if isinstance(status, dict) else None
        if tracked is None:
            return False          # a skeletal model that does not track per part
        if not isinstance(tracked, dict):
            raise ValueError('/skeletal_model/status: "tracked" must map left_arm, right_arm, '
                             "head, left_hand, right_hand to true or false")
        for part in PARTS:
            if isinstance(tracked.get(part), bool):
                self.parts[part] = tracked[part]
        return True

    def from_event(self, line):
        """Take one event line; True when it changed what is known."""
        line = str(line).strip()
        if line in EVENTS:
            part, found = EVENTS[line]
            changed = self.parts[part] != found
            self.parts[part] = found
            return changed
        if line == "person_lost":
            changed = any(v for v in self.parts.values())
            self.parts = dict.fromkeys(PARTS, False)
            return changed
        return False

    def arms(self):
        """{"L": bool, "R": bool}: the arms the stick figure shows as imitated (unknown: yes)."""
        return {"L": self.parts["left_arm"] is not False,
                "R": self.parts["right_arm"] is not False}


class TrackedView(QWidget):
    """Five lights, one a part: lit while that part is imitated."""

    def __init__(self, parent=None):
        super().__init__(parent)
        row = QHBoxLayout(self)
        row.setContentsMargins(2, 0, 2, 0)
        title = QLabel("Imitating:")
        title.setStyleSheet("font-size: 8pt;")
        row.addWidget(title)
        self.labels = {}
        for part in PARTS:
            label = QLabel(LABELS[part])
            label.setObjectName(f"tracked_{part}")
            self.labels[part] = label
            row.addWidget(label)
        row.addStretch(1)
        # Never what sets the column's width: the lights may be cut, the column not widened.
        self.setSizePolicy(QSizePolicy.Ignored, QSizePolicy.Fixed)
        self.show_tracking(Tracking())

    def show_tracking(self, tracking):
        for part, label in self.labels.items():
            state = tracking.parts[part]
            label.setStyleSheet(ON if state else OFF)
            label.setToolTip(f"{LABELS[part]}: " + {True: "imitated", False: "not in view, "
                             "holding its last command", None: "not reported yet"}[state])
            label.setProperty("tracked", state)
