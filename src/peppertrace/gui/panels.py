"""The window's panels, built in code: one function per group box or column.

Each takes the MainWindow `w` and sets the widgets on it that the window and its tests use
(w.connect_button, w.kind_boxes, ...); gated widgets go into w._gated, so the window's state
decides when they are enabled.
"""
from PyQt5.QtCore import Qt
from PyQt5.QtGui import QKeySequence
from PyQt5.QtWidgets import (QButtonGroup, QCheckBox, QGridLayout, QGroupBox, QHBoxLayout, QLabel,
                             QLineEdit, QPushButton, QRadioButton, QSplitter, QVBoxLayout, QWidget)

from peppertrace.gui import model
from peppertrace.gui.bridge import PART_JOINTS
from peppertrace.gui.plots import JointPlots
from peppertrace.gui.recording_details import RecordingDetails
from peppertrace.gui.recordings import RecordingsPanel
from peppertrace.gui.stick_figure import StickFigure
from peppertrace.gui.tracked import TrackedView
from peppertrace.gui.widgets import FeedView, LogView, StatusLight
from peppertrace.io.inputs.keyboard import KeyBindings


def button(w, text, key, description, command=None, extra=None):
    """A push button with its shortcut and tooltip; gated by `command` when given."""
    push = QPushButton(w)
    shortcut = w.shortcuts.get(key, "")
    push.setText(f"{text}  ({shortcut})" if shortcut else text)
    if shortcut:
        seq = QKeySequence(shortcut)
        if seq.isEmpty():
            w._pending_logs.append(
                f"[WARN] [GUI] shortcut '{shortcut}' for {key} is not a key sequence Qt "
                "knows: fix button_shortcuts in the config")
        push.setShortcut(seq)
    push.setObjectName(key)
    push.setProperty("description", description)
    if command is not None:
        w._gated.append((push, command, description, extra))
    else:
        push.setToolTip(tip(description, push))
    return push


def tip(text, widget):
    shortcut = widget.shortcut().toString() if hasattr(widget, "shortcut") else ""
    return f"{text}  [{shortcut}]" if shortcut else text


def robot_box(w):
    """IP, port, CONNECT and DISCONNECT."""
    c = w.config
    robot = QGroupBox("Robot")
    grid = QGridLayout(robot)
    w.ip_edit = QLineEdit(c["robot_ip"])
    w.ip_edit.setToolTip("Pepper's IP address")
    w.port_edit = QLineEdit(str(c["robot_port"]))
    w.port_edit.setToolTip("NAOqi port (9559 by default)")
    w.port_edit.setMaximumWidth(70)
    w.connect_button = button(w, "CONNECT", "connect",
                              "Connect to the robot and enable its controllers", "CONNECT")
    w.disconnect_button = button(w, "DISCONNECT", "disconnect",
                                 "Stop the controllers and disconnect", "DISCONNECT")
    w.connect_button.clicked.connect(w.on_connect)
    w.disconnect_button.clicked.connect(lambda: w.send("DISCONNECT"))
    grid.addWidget(QLabel("IP"), 0, 0)
    grid.addWidget(w.ip_edit, 0, 1)
    grid.addWidget(QLabel("Port"), 0, 2)
    grid.addWidget(w.port_edit, 0, 3)
    grid.addWidget(w.connect_button, 1, 0, 1, 2)
    grid.addWidget(w.disconnect_button, 1, 2, 1, 2)
    return robot


def demonstrate_box(w):
    """START and STOP demonstrating."""
    demo = QGroupBox("Demonstrate")
    row = QHBoxLayout(demo)
    w.start_demonstrate_button = button(w, "START", "start_demonstrate",
                                        "Start imitating the person in front of the camera",
                                        "START_DEMONSTRATE")
    w.stop_demonstrate_button = button(w, "STOP", "stop_demonstrate", "Stop imitating",
                                       "STOP_DEMONSTRATE")
    w.start_demonstrate_button.clicked.connect(lambda: w.send("START_DEMONSTRATE"))
    w.stop_demonstrate_button.clicked.connect(lambda: w.send("STOP_DEMONSTRATE"))
    row.addWidget(w.start_demonstrate_button)
    row.addWidget(w.stop_demonstrate_button)
    return demo


def record_box(w):
    """What to record, the recording's name, START and STOP."""
    c = w.config
    record = QGroupBox("Record")
    grid = QGridLayout(record)
    w.kind_boxes = {}
    for i, kind in enumerate(c["record_kinds"]):
        box = QCheckBox(kind.replace("_", " "))
        box.setObjectName(kind)
        box.setChecked(kind in c["record_default"])
        box.clicked.connect(w.on_kinds_changed)
        w.kind_boxes[kind] = box
        w._gated.append((box, "RECORD", f"Record {kind} with the next demo", None))
        grid.addWidget(box, i // 2, i % 2)
    n = (len(c["record_kinds"]) + 1) // 2
    w.name_edit = QLineEdit()
    w.name_edit.setPlaceholderText("demo name (empty: automatic)")
    w.name_edit.setToolTip("Name of the next recording; letters, digits, '-' and '_'")
    grid.addWidget(w.name_edit, n, 0, 1, 2)
    w.start_record_button = button(w, "START", "start_record",
                                   "Record the demonstration (Demonstrate must be on)",
                                   "START_RECORD")
    w.stop_record_button = button(w, "STOP", "stop_record", "Stop recording", "STOP_RECORD")
    w.start_record_button.clicked.connect(w.on_start_record)
    w.stop_record_button.clicked.connect(lambda: w.send("STOP_RECORD"))
    grid.addWidget(w.start_record_button, n + 1, 0)
    grid.addWidget(w.stop_record_button, n + 1, 1)
    return record


def replay_box(w):
    """A recording's path or name, BROWSE, START and STOP."""
    c = w.config
    replay = QGroupBox("Replay")
    grid = QGridLayout(replay)
    w.path_edit = QLineEdit()
    w.path_edit.setPlaceholderText(".bag path or demo name")
    w.path_edit.setToolTip("A recording to replay: a .bag path or a demo's name. A RealSense "
                           "camera recording (.bag) plays as the camera")
    w.browse_button = button(w, "BROWSE", "browse", f"Choose a .bag file in {c['data_dir']}: a "
                             f"demonstration or a RealSense camera recording")
    w.browse_button.clicked.connect(w.browse)
    w.start_replay_button = button(w, "START", "start_replay", "Replay the recording on the robot",
                                   "START_REPLAY")
    w.stop_replay_button = button(w, "STOP", "stop_replay", "Stop the replay", "STOP_REPLAY")
    w.start_replay_button.clicked.connect(w.on_start_replay)
    w.stop_replay_button.clicked.connect(lambda: w.send("STOP_REPLAY"))
    grid.addWidget(w.path_edit, 0, 0)
    grid.addWidget(w.browse_button, 0, 1)
    grid.addWidget(w.start_replay_button, 1, 0)
    grid.addWidget(w.stop_replay_button, 1, 1)
    return replay


def filter_box(w):
    """One radio button per filter of the registry."""
    c = w.config
    filters = QGroupBox("Filter")
    grid = QGridLayout(filters)
    w.filter_group = QButtonGroup(w)
    w.filter_buttons = {}
    for i, name in enumerate(model.filter_names()):
        radio = QRadioButton(name.replace("_", " "))
        shortcut = w.shortcuts.get(f"filter_{i + 1}", "")
        if shortcut:
            # setText() resets a button's shortcut to the text's mnemonic: text first.
            radio.setText(f"{radio.text()}  ({shortcut})")
            radio.setShortcut(QKeySequence(shortcut))
        radio.setObjectName(f"filter_{name}")
        radio.setChecked(name == c["default_filter"])
        radio.clicked.connect(lambda _=False, n=name: w.send(model.filter_command(n)))
        w.filter_group.addButton(radio)
        w.filter_buttons[name] = radio
        w._gated.append((radio, "FILTER", f"Smooth the angles with the {name} filter", None))
        grid.addWidget(radio, i // 2, i % 2)
    return filters


def status_box(w):
    """The status lights."""
    status = QGroupBox("Status")
    grid = QGridLayout(status)
    w.lights = {}
    for i, (key, label) in enumerate(model.LIGHT_LABELS.items()):
        light = StatusLight(label)
        w.lights[key] = light
        grid.addWidget(light, i // 2, i % 2)
    return status


def keys_label(w):
    """The recorder's key bindings, as a reminder."""
    w.key_bindings = KeyBindings(w.config["key_bindings"])
    keys = ", ".join(f"{k}: {c.lower().replace('_', ' ')}"
                     for k, c in w.key_bindings.as_dict().items())
    w.keys_label = QLabel(f"Keys (as in the recorder's terminal): {keys}")
    w.keys_label.setWordWrap(True)
    w.keys_label.setStyleSheet("color: #8a8a8a; font-size: 8pt;")
    return w.keys_label


def middle_column(w):
    """Camera feed, which parts are imitated, stick figure and the log box."""
    w.feed = FeedView()
    w.tracked_view = TrackedView()
    w.stick = StickFigure()
    figure = QWidget()
    figure_lay = QVBoxLayout(figure)
    figure_lay.setContentsMargins(0, 0, 0, 0)
    figure_lay.setSpacing(2)
    figure_lay.addWidget(w.tracked_view)
    figure_lay.addWidget(w.stick, 1)
    logs = QWidget()
    lay = QVBoxLayout(logs)
    lay.setContentsMargins(0, 0, 0, 0)
    head = QHBoxLayout()
    head.addWidget(QLabel("System logs"))
    head.addStretch(1)
    w.clear_button = button(w, "CLEAR", "clear_log", "Empty the log box")
    w.clear_button.clicked.connect(w.clear_log)
    head.addWidget(w.clear_button)
    w.log_view = LogView(w.config["log_max_lines"])
    lay.addLayout(head)
    lay.addWidget(w.log_view)
    middle = QSplitter(Qt.Vertical)
    for widget, stretch in ((w.feed, 5), (figure, 3), (logs, 4)):
        middle.addWidget(widget)
        middle.setStretchFactor(middle.count() - 1, stretch)
    return middle


def right_column(w):
    """Live plots (arms; head and hands) over the recordings library and the selected
    recording's details."""
    w.plots = JointPlots(w.config["plot_window_s"], w.config["limit_margin_rad"])
    w.part_plots = JointPlots(w.config["plot_window_s"], w.config["limit_margin_rad"],
                              joints=PART_JOINTS)
    w.library = RecordingsPanel()
    w.library.setObjectName("library")
    lib = w.library
    for push, key, text, command in (
            (lib.refresh_button, "list_demos", "Ask the recorder for the demos",
             "LIST_DEMOS"),
            (lib.replay_button, "replay_demo", "Replay the selected recording",
             "START_REPLAY"),
            (lib.rename_button, "rename_demo", "Rename the selected recording's demo",
             "RENAME_DEMO"),
            (lib.delete_button, "delete_demo",
             "Delete the selected recording's demo (asks first)", "DELETE_DEMO")):
        shortcut = w.shortcuts.get(key, "")
        if shortcut:
            push.setText(f"{push.text()}  ({shortcut})")
            push.setShortcut(QKeySequence(shortcut))
        push.setObjectName(key)
        extra = None if command == "LIST_DEMOS" else w._need_selection
        w._gated.append((push, command, text, extra))
    library_box = QGroupBox("Recordings")
    QVBoxLayout(library_box).addWidget(w.library)
    w.details = RecordingDetails()
    w.details.setObjectName("recording_details")
    details_box = QGroupBox("Selected recording: quality and export")
    QVBoxLayout(details_box).addWidget(w.details)
    right = QSplitter(Qt.Vertical)
    for part, stretch in ((w.plots, 5), (w.part_plots, 2), (library_box, 2), (details_box, 2)):
        right.addWidget(part)
        right.setStretchFactor(right.count() - 1, stretch)
    h = w.height()
    right.setSizes([int(h * 0.42), int(h * 0.18), int(h * 0.2), int(h * 0.2)])
    return right
