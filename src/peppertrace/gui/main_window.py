"""The demonstration window, built in code. Widgets are touched only from the Qt thread."""
import os
import time

import numpy as np
from PyQt5.QtCore import Qt, QTimer
from PyQt5.QtGui import QKeySequence
from PyQt5.QtWidgets import (QFileDialog, QMainWindow, QScrollArea, QShortcut, QSplitter,
                             QVBoxLayout, QWidget)

from peppertrace.core.pepper import ARM_JOINTS
from peppertrace.gui import log_history, model, panels
from peppertrace.gui.slots import guarded
from peppertrace.gui.bridge import PART_JOINTS
from peppertrace.gui.stick_figure import figure_positions
from peppertrace.gui.tracked import Tracking

# The stick figure follows the newest command at most this often: an antialiased figure
# costs a few milliseconds to paint, and 15 poses a second move as smoothly to the eye as 30.
FIGURE_MAX_HZ = 15.0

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
        self._seen = {"commanded": -1, "parts": -1, "frame": -1}
        self.tracking = Tracking()
        self._figure_at = -np.inf
        self._closed = False
        self._history_taken = False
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
        bridge.skeletal_event_received.connect(self.on_skeletal_event)
        bridge.log_history_received.connect(self.on_log_history)
        bridge.problem.connect(self.log_local)
        self.library.command.connect(self.send)
        self.library.problem.connect(self.log_local)
        self.library.selection_changed.connect(self.apply_state)
        self.library.selection_changed.connect(
            lambda: self.details.set_entry(self.library.selected()))
        self.details.problem.connect(self.log_local)
        self.apply_state()
        self.timer = QTimer(self)
        self.timer.setTimerType(Qt.PreciseTimer)
        self.timer.setInterval(max(1, int(round(1000.0 / config["redraw_hz"]))))
        self.timer.timeout.connect(self.redraw)
        self.timer.start()
        # What came before the window (latched state, log history) once the event loop runs,
        # so whoever made the window has connected to the bridge's signals too.
        QTimer.singleShot(0, bridge.attach)

    # ------------------------------------------------------------------ building
    def _build(self):
        controls = QWidget()
        col = QVBoxLayout(controls)
        col.setContentsMargins(4, 4, 4, 4)
        for box in (panels.robot_box, panels.demonstrate_box, panels.record_box,
                    panels.replay_box, panels.filter_box, panels.status_box, panels.keys_label):
            col.addWidget(box(self))
        col.addStretch(1)
        scroll = QScrollArea()
        scroll.setWidget(controls)
        scroll.setWidgetResizable(True)
        scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        # Never narrower than the controls need: the scroll area only scrolls vertically.
        left_w = (controls.minimumSizeHint().width()
                  + scroll.verticalScrollBar().sizeHint().width() + 6)
        scroll.setMinimumWidth(left_w)
        middle = panels.middle_column(self)
        right = panels.right_column(self)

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
    @guarded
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
            widget.setToolTip(panels.tip(text if reason is None else reason, widget))
        colours = self.state.lights()
        for key, light in self.lights.items():
            colour = colours.get(key, model.UNKNOWN)
            light.set_colour(colour, model.light_tooltip(key, colour))
        if self.state.filter is not None:
            self.show_filter(self.state.filter)
        if self.state.received:
            self.statusBar().showMessage("State: " + (", ".join(self.state.states) or "-"))

    @guarded
    def on_demos_text(self, text):
        try:
            self.library.set_recordings(model.parse_demos(text))
        except ValueError as exc:
            self.log_local("ERROR", f"[GUI] {exc}")

    @guarded
    def on_skeletal_status(self, text):
        problems = []
        try:
            if self.tracking.from_status(text):
                self._show_tracking()
        except ValueError as exc:
            problems.append(str(exc))
        try:
            name = model.skeletal_filter(text)
        except ValueError as exc:
            problems.append(str(exc))
            name = None
        problem = "; ".join(dict.fromkeys(problems)) or None
        # Latched and sent every second: say it when it changes, not each time.
        if problem is not None and problem != getattr(self, "_status_problem", None):
            self.log_local("ERROR", f"[GUI] {problem}")
        self._status_problem = problem
        if name is not None:
            self.show_filter(name)

    @guarded
    def on_skeletal_event(self, text):
        if self.tracking.from_event(text):
            self._show_tracking()

    def _show_tracking(self):
        self.tracked_view.show_tracking(self.tracking)
        self.stick.set_tracked(self.tracking.arms())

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

    @guarded
    def append_log(self, line):
        self.log_view.append_line(line)

    @guarded
    def on_log_history(self, text):
        """The recorder's lines from before this window: put the unseen ones on top (once)."""
        if self._history_taken:
            return
        try:
            history = log_history.parse_history(text)
        except ValueError as exc:
            self.log_local("ERROR", f"[GUI] {exc}")
            return
        self._history_taken = True
        shown = self.log_view.lines()
        earlier = log_history.earlier_lines(history, shown)
        if earlier:
            self.log_view.clear()
            for line in earlier + shown:
                self.append_log(line)

    def log_local(self, level, text):
        """A message from the GUI itself, shown like the system's (e.g. bad input)."""
        self.log_view.append_line(f"[{level}] {text}")

    # ------------------------------------------------------------------ drawing
    @guarded
    def redraw(self):
        now = time.monotonic()
        since = now - self.config["plot_window_s"]
        b = self.bridge
        self.plots.update_data(now, b.commanded.snapshot(since), b.measured.snapshot(since))
        self.part_plots.update_data(now, b.parts_commanded.snapshot(since),
                                    b.parts_measured.snapshot(since))
        versions = (b.commanded.version, b.parts_commanded.version)
        if (versions != (self._seen["commanded"], self._seen["parts"])
                and now - self._figure_at >= 1.0 / FIGURE_MAX_HZ):
            self._seen["commanded"], self._seen["parts"] = versions
            self._figure_at = now
            self._update_figure(b.commanded.latest(), b.parts_commanded.latest())
        version, frame = b.frame.get()
        if version != self._seen["frame"] and frame is not None:
            self._seen["frame"] = version
            self.feed.set_frame(frame)
        self.redraw_count += 1

    def _update_figure(self, latest, parts=None):
        if latest is None or not np.all(np.isfinite(latest)):
            return
        extra = {} if parts is None else dict(zip(PART_JOINTS, parts.tolist()))
        try:
            positions = figure_positions({**dict(zip(ARM_JOINTS, latest.tolist())), **extra})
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
        self.details.close_processes()
        self.bridge.close()
