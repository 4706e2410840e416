"""The demonstration window, built in code. Widgets are touched only from the Qt thread."""
import os
import time

import numpy as np
from PyQt5.QtCore import Qt, QTimer
from PyQt5.QtGui import QKeySequence
from PyQt5.QtWidgets import (QButtonGroup, QCheckBox, QFileDialog, QGridLayout, QGroupBox,
                             QHBoxLayout, QLabel, QLineEdit, QMainWindow, QPushButton,
                             QRadioButton, QScrollArea, QShortcut, QSplitter, QVBoxLayout,
                             QWidget)

from peppertrace.core.pepper import ARM_JOINTS
from peppertrace.io.inputs.keyboard import KeyBindings
from peppertrace.gui import model
from peppertrace.gui.recordings import DemoLibrary
from peppertrace.gui.plots import JointPlots
from peppertrace.gui.stick_figure import StickFigure, figure_positions
from peppertrace.gui.widgets import FeedView, LogView, StatusLight

STYLE = """
QMainWindow, QWidget { background: #202124; color: #e0e0e0; }
QGroupBox { border: 1px solid #3c3c3c; border-radius: 4px; margin-top: 14px; padding: 4px; }
QGroupBox::title { subcontrol-origin: margin; left: 8px; padding: 0 3px; color: #9ad0f5;
                   font-weight: bold; }
QPushButton { background: #34373b; border: 1px solid #4a4d52; border-radius: 3px;
              padding: 4px 8px; }
QPushButton:hover { background: #3f4348; }
QPushButton:disabled { color: #6c6c6c; background: #27292c; border-color: #303236; }
QLineEdit, QTableWidget { background: #161616; border: 1px solid #3c3c3c; padding: 2px; }
QHeaderView::section { background: #2a2c2f; color: #c0c0c0; border: 0; padding: 3px; }
QToolTip { background: #fff8c4; color: #202020; border: 1px solid #a08c00; }
QCheckBox:disabled, QRadioButton:disabled { color: #6c6c6c; }
"""


class MainWindow(QMainWindow):
    """The window. `bridge` is a RosBridge (or anything with its signals, buffers, publish)."""

    def __init__(self, config, bridge, parent=None):
        super().__init__(parent)
        self.config = config
        self.bridge = bridge
        self.state = model.StateView()
        self.current_filter = None
        self.ignore_state = False
        self.redraw_count = 0
        self._seen = {"commanded": -1, "frame": -1}
        self._closed = False
        self.shortcuts = dict(config["button_shortcuts"])
        self.setWindowTitle("PepperTrace - Programming by Demonstration")
        self.setStyleSheet(STYLE)
        self.resize(*config["window_size"][:2])
        self._gated = []  # (widget, command key, description, extra reason or None)
        self._pending_logs = []  # found while building, before the log box exists
        self._build()
        for line in self._pending_logs:
            self.append_log(line)
        self._bind_keys()
        bridge.log_received.connect(self.append_log)
        bridge.state_received.connect(self.on_state_text)
        bridge.demos_received.connect(self.on_demos_text)
        bridge.skeletal_status_received.connect(self.on_skeletal_status)
        bridge.problem.connect(self.log_local)
        self.library.command.connect(self.send)
        self.library.problem.connect(self.log_local)
        self.library.selection_changed.connect(self.apply_state)
        self.apply_state()
        self.timer = QTimer(self)
        self.timer.setTimerType(Qt.PreciseTimer)
        self.timer.setInterval(max(1, int(round(1000.0 / config["redraw_hz"]))))
        self.timer.timeout.connect(self.redraw)
        self.timer.start()

    # ------------------------------------------------------------------ building
    def _button(self, text, key, description, command=None, extra=None):
        button = QPushButton(self)
        shortcut = self.shortcuts.get(key, "")
        button.setText(f"{text}  ({shortcut})" if shortcut else text)
        if shortcut:
            seq = QKeySequence(shortcut)
            if seq.isEmpty():
                self._pending_logs.append(
                    f"[WARN] [GUI] shortcut '{shortcut}' for {key} is not a key sequence Qt "
                    "knows: fix button_shortcuts in the config")
            button.setShortcut(seq)
        button.setObjectName(key)
        button.setProperty("description", description)
        if command is not None:
            self._gated.append((button, command, description, extra))
        else:
            button.setToolTip(self._tip(description, button))
        return button

    def _tip(self, text, widget):
        shortcut = widget.shortcut().toString() if hasattr(widget, "shortcut") else ""
        return f"{text}  [{shortcut}]" if shortcut else text

    def _build(self):
        c = self.config
        controls = QWidget()
        col = QVBoxLayout(controls)
        col.setContentsMargins(4, 4, 4, 4)

        robot = QGroupBox("Robot")
        grid = QGridLayout(robot)
        self.ip_edit = QLineEdit(c["robot_ip"])
        self.ip_edit.setToolTip("Pepper's IP address")
        self.port_edit = QLineEdit(str(c["robot_port"]))
        self.port_edit.setToolTip("NAOqi port (9559 by default)")
        self.port_edit.setMaximumWidth(70)
        self.connect_button = self._button("CONNECT", "connect",
                                           "Connect to the robot and enable its controllers",
                                           "CONNECT")
        self.disconnect_button = self._button("DISCONNECT", "disconnect",
                                              "Stop the controllers and disconnect",
                                              "DISCONNECT")
        self.connect_button.clicked.connect(self.on_connect)
        self.disconnect_button.clicked.connect(lambda: self.send("DISCONNECT"))
        grid.addWidget(QLabel("IP"), 0, 0)
        grid.addWidget(self.ip_edit, 0, 1)
        grid.addWidget(QLabel("Port"), 0, 2)
        grid.addWidget(self.port_edit, 0, 3)
        grid.addWidget(self.connect_button, 1, 0, 1, 2)
        grid.addWidget(self.disconnect_button, 1, 2, 1, 2)
        col.addWidget(robot)

        demo = QGroupBox("Demonstrate")
        row = QHBoxLayout(demo)
        self.start_demonstrate_button = self._button(
            "START", "start_demonstrate", "Start imitating the person in front of the camera",
            "START_DEMONSTRATE")
        self.stop_demonstrate_button = self._button(
            "STOP", "stop_demonstrate", "Stop imitating", "STOP_DEMONSTRATE")
        self.start_demonstrate_button.clicked.connect(lambda: self.send("START_DEMONSTRATE"))
        self.stop_demonstrate_button.clicked.connect(lambda: self.send("STOP_DEMONSTRATE"))
        row.addWidget(self.start_demonstrate_button)
        row.addWidget(self.stop_demonstrate_button)
        col.addWidget(demo)

        record = QGroupBox("Record")
        grid = QGridLayout(record)
        self.kind_boxes = {}
        for i, kind in enumerate(c["record_kinds"]):
            box = QCheckBox(kind.replace("_", " "))
            box.setObjectName(kind)
            box.setChecked(kind in c["record_default"])
            box.clicked.connect(self.on_kinds_changed)
            self.kind_boxes[kind] = box
            self._gated.append((box, "RECORD", f"Record {kind} with the next demo", None))
            grid.addWidget(box, i // 2, i % 2)
        n = (len(c["record_kinds"]) + 1) // 2
        self.name_edit = QLineEdit()
        self.name_edit.setPlaceholderText("demo name (empty: automatic)")
        self.name_edit.setToolTip("Name of the next recording; letters, digits, '-' and '_'")
        grid.addWidget(self.name_edit, n, 0, 1, 2)
        self.start_record_button = self._button(
            "START", "start_record", "Record the demonstration (Demonstrate must be on)",
            "START_RECORD")
        self.stop_record_button = self._button("STOP", "stop_record", "Stop recording",
                                               "STOP_RECORD")
        self.start_record_button.clicked.connect(self.on_start_record)
        self.stop_record_button.clicked.connect(lambda: self.send("STOP_RECORD"))
        grid.addWidget(self.start_record_button, n + 1, 0)
        grid.addWidget(self.stop_record_button, n + 1, 1)
        col.addWidget(record)

        replay = QGroupBox("Replay")
        grid = QGridLayout(replay)
        self.path_edit = QLineEdit()
        self.path_edit.setPlaceholderText(".bag path or demo name")
        self.path_edit.setToolTip("A recording to replay: a .bag path or a demo's name. A "
                                  "RealSense camera recording (.bag) plays as the camera")
        self.browse_button = self._button("BROWSE", "browse",
                                          f"Choose a .bag file in {c['data_dir']}: a "
                                          f"demonstration or a RealSense camera recording")
        self.browse_button.clicked.connect(self.browse)
        self.start_replay_button = self._button("START", "start_replay",
                                                "Replay the recording on the robot",
                                                "START_REPLAY")
        self.stop_replay_button = self._button("STOP", "stop_replay", "Stop the replay",
                                               "STOP_REPLAY")
        self.start_replay_button.clicked.connect(self.on_start_replay)
        self.stop_replay_button.clicked.connect(lambda: self.send("STOP_REPLAY"))
        grid.addWidget(self.path_edit, 0, 0)
        grid.addWidget(self.browse_button, 0, 1)
        grid.addWidget(self.start_replay_button, 1, 0)
        grid.addWidget(self.stop_replay_button, 1, 1)
        col.addWidget(replay)

        filters = QGroupBox("Filter")
        grid = QGridLayout(filters)
        self.filter_group = QButtonGroup(self)
        self.filter_buttons = {}
        for i, name in enumerate(model.filter_names()):
            radio = QRadioButton(name.replace("_", " "))
            shortcut = self.shortcuts.get(f"filter_{i + 1}", "")
            if shortcut:
                # setText() resets a button's shortcut to the text's mnemonic: text first.
                radio.setText(f"{radio.text()}  ({shortcut})")
                radio.setShortcut(QKeySequence(shortcut))
            radio.setObjectName(f"filter_{name}")
            radio.setChecked(name == c["default_filter"])
            radio.clicked.connect(lambda _=False, n=name: self.send(model.filter_command(n)))
            self.filter_group.addButton(radio)
            self.filter_buttons[name] = radio
            self._gated.append((radio, "FILTER", f"Smooth the angles with the {name} filter",
                                None))
            grid.addWidget(radio, i // 2, i % 2)
        col.addWidget(filters)

        status = QGroupBox("Status")
        grid = QGridLayout(status)
        self.lights = {}
        for i, (key, label) in enumerate(model.LIGHT_LABELS.items()):
            light = StatusLight(label)
            self.lights[key] = light
            grid.addWidget(light, i // 2, i % 2)
        col.addWidget(status)

        self.key_bindings = KeyBindings(self.config["key_bindings"])
        keys = ", ".join(f"{k}: {c.lower().replace('_', ' ')}"
                         for k, c in self.key_bindings.as_dict().items())
        self.keys_label = QLabel(f"Keys (as in the recorder's terminal): {keys}")
        self.keys_label.setWordWrap(True)
        self.keys_label.setStyleSheet("color: #8a8a8a; font-size: 8pt;")
        col.addWidget(self.keys_label)
        col.addStretch(1)
        scroll = QScrollArea()
        scroll.setWidget(controls)
        scroll.setWidgetResizable(True)
        scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        # Never narrower than the controls need: the scroll area only scrolls vertically.
        left_w = (controls.minimumSizeHint().width()
                  + scroll.verticalScrollBar().sizeHint().width() + 6)
        scroll.setMinimumWidth(left_w)

        # Middle: camera feed, stick figure, log box.
        self.feed = FeedView()
        self.stick = StickFigure()
        logs = QWidget()
        lay = QVBoxLayout(logs)
        lay.setContentsMargins(0, 0, 0, 0)
        head = QHBoxLayout()
        head.addWidget(QLabel("System logs"))
        head.addStretch(1)
        self.clear_button = self._button("CLEAR", "clear_log", "Empty the log box")
        self.clear_button.clicked.connect(self.clear_log)
        head.addWidget(self.clear_button)
        self.log_view = LogView(self.config["log_max_lines"])
        lay.addLayout(head)
        lay.addWidget(self.log_view)
        middle = QSplitter(Qt.Vertical)
        for w, stretch in ((self.feed, 5), (self.stick, 3), (logs, 4)):
            middle.addWidget(w)
            middle.setStretchFactor(middle.count() - 1, stretch)

        # Right: live plots over the demo library.
        self.plots = JointPlots(self.config["plot_window_s"], self.config["limit_margin_rad"])
        self.library = DemoLibrary()
        self.library.setObjectName("library")
        lib = self.library
        for button, key, text, command in (
                (lib.refresh_button, "list_demos", "Ask the recorder for the demos",
                 "LIST_DEMOS"),
                (lib.replay_button, "replay_demo", "Replay the selected recording",
                 "START_REPLAY"),
                (lib.rename_button, "rename_demo", "Rename the selected recording's demo",
                 "RENAME_DEMO"),
                (lib.delete_button, "delete_demo",
                 "Delete the selected recording's demo (asks first)", "DELETE_DEMO")):
            shortcut = self.shortcuts.get(key, "")
            if shortcut:
                button.setText(f"{button.text()}  ({shortcut})")
                button.setShortcut(QKeySequence(shortcut))
            button.setObjectName(key)
            extra = None if command == "LIST_DEMOS" else self._need_selection
            self._gated.append((button, command, text, extra))
        library_box = QGroupBox("Demo library")
        QVBoxLayout(library_box).addWidget(self.library)
        right = QSplitter(Qt.Vertical)
        right.addWidget(self.plots)
        right.addWidget(library_box)
        right.setStretchFactor(0, 3)
        right.setStretchFactor(1, 1)
        h = self.height()
        right.setSizes([int(h * 0.72), int(h * 0.28)])

        main = QSplitter(Qt.Horizontal)
        main.addWidget(scroll)
        main.addWidget(middle)
        main.addWidget(right)
        main.setStretchFactor(0, 0)
        main.setStretchFactor(1, 2)
        main.setStretchFactor(2, 3)
        main.setChildrenCollapsible(False)
        rest = self.width() - left_w
        main.setSizes([left_w, int(rest * 0.4), int(rest * 0.6)])
        self.setCentralWidget(main)
        self.statusBar().showMessage("Waiting for the recorder's state on "
                                     f"{self.config['state_topic']}")

    def _need_selection(self):
        return self.library.selection_problem()

    def _bind_keys(self):
        """The recorder's key bindings as window shortcuts: same key names, same commands.

        Shortcuts rather than keyPressEvent, so a focused button does not eat Space; a text
        field still gets its typing (Qt gives it printable keys first).
        """
        self.key_shortcuts = {}
        for key in self.key_bindings.as_dict():
            sc = QShortcut(QKeySequence(model.qt_key_sequence(key)), self)
            sc.setContext(Qt.WindowShortcut)
            sc.activated.connect(lambda k=key: self.on_bound_key(k))
            self.key_shortcuts[key] = sc

    def on_bound_key(self, key):
        command = self.key_bindings.command_for(key)
        if command is not None:
            self.send(command)

    # ------------------------------------------------------------------ state
    def on_state_text(self, text):
        if self.ignore_state:
            return
        try:
            self.state = model.parse_state(text)
        except ValueError as exc:
            self.log_local("ERROR", f"[GUI] {exc}")
            return
        self.apply_state()

    def set_state(self, state):
        self.state = state
        self.apply_state()

    def apply_state(self):
        for widget, command, text, extra in self._gated:
            reason = self.state.refusal(command)
            if reason is None and extra is not None:
                reason = extra()
            widget.setEnabled(reason is None)
            widget.setToolTip(self._tip(text if reason is None else reason, widget))
        colours = self.state.lights()
        for key, light in self.lights.items():
            colour = colours.get(key, model.UNKNOWN)
            light.set_colour(colour, model.light_tooltip(key, colour))
        if self.state.filter is not None:
            self.show_filter(self.state.filter)
        if self.state.received:
            self.statusBar().showMessage("State: " + (", ".join(self.state.states) or "-"))

    def on_demos_text(self, text):
        try:
            self.library.set_recordings(model.parse_demos(text))
        except ValueError as exc:
            self.log_local("ERROR", f"[GUI] {exc}")

    def on_skeletal_status(self, text):
        name = model.skeletal_filter(text)
        if name is not None:
            self.show_filter(name)

    def show_filter(self, name):
        """Select the radio button of the filter in use (no command is sent)."""
        if name not in self.filter_buttons:
            return
        self.current_filter = name
        self.filter_buttons[name].setChecked(True)

    # ------------------------------------------------------------------ actions
    def send(self, command):
        if self._closed:
            return
        self.bridge.publish(command)

    def on_connect(self):
        try:
            self.send(model.connect_command(self.ip_edit.text(), self.port_edit.text()))
        except ValueError as exc:
            self.log_local("WARN", f"[GUI] {exc}")

    def selected_kinds(self):
        return [k for k, box in self.kind_boxes.items() if box.isChecked()]

    def on_kinds_changed(self):
        try:
            self.send(model.record_command(self.selected_kinds()))
        except ValueError as exc:
            self.log_local("WARN", f"[GUI] {exc}")

    def on_start_record(self):
        try:
            record = model.record_command(self.selected_kinds())
            start = model.start_record_command(self.name_edit.text())
        except ValueError as exc:
            self.log_local("WARN", f"[GUI] {exc}")
            return
        self.send(record)
        self.send(start)

    def on_start_replay(self):
        try:
            self.send(model.start_replay_command(self.path_edit.text()))
        except ValueError as exc:
            self.log_local("WARN", f"[GUI] {exc}")

    def browse(self):
        start = self.config["data_dir"]
        if not os.path.isdir(start):
            self.log_local("INFO", f"[GUI] data_dir {start} does not exist yet: "
                                   "showing your home folder")
            start = os.path.expanduser("~")
        # Qt's own dialog: the same on every desktop, and closable by the self test.
        path, _ = QFileDialog.getOpenFileName(self, "Choose a recording to replay", start,
                                              "Rosbag recordings (*.bag)",
                                              options=QFileDialog.DontUseNativeDialog)
        if path:
            self.path_edit.setText(path)

    def clear_log(self):
        self.log_view.clear()

    def append_log(self, line):
        self.log_view.append_line(line)

    def log_local(self, level, text):
        """A message from the GUI itself, shown like the system's (e.g. bad input)."""
        self.log_view.append_line(f"[{level}] {text}")

    # ------------------------------------------------------------------ drawing
    def redraw(self):
        now = time.monotonic()
        since = now - self.config["plot_window_s"]
        b = self.bridge
        self.plots.update_data(now, b.commanded.snapshot(since), b.measured.snapshot(since))
        if b.commanded.version != self._seen["commanded"]:
            self._seen["commanded"] = b.commanded.version
            self._update_figure(b.commanded.latest())
        version, frame = b.frame.get()
        if version != self._seen["frame"] and frame is not None:
            self._seen["frame"] = version
            self.feed.set_frame(frame)
        self.redraw_count += 1

    def _update_figure(self, latest):
        if latest is None or not np.all(np.isfinite(latest)):
            return
        try:
            positions = figure_positions(dict(zip(ARM_JOINTS, latest.tolist())))
        except ValueError as exc:
            self.stick.set_message(f"cannot draw the arms: {exc}")
            return
        self.stick.set_positions(positions)

    # ------------------------------------------------------------------ closing
    def closeEvent(self, event):
        self.shutdown()
        super().closeEvent(event)

    def shutdown(self):
        """Stop drawing and release the ROS side; safe to call twice."""
        if self._closed:
            return
        self._closed = True
        self.timer.stop()
        self.bridge.close()
