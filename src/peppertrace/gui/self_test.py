"""The spec's GUI unit test (`demonstration_gui.launch unit_test:=true`), automated.

Presses every button in the spec's order, one a step, opens the file dialog and clears the
log box, then checks that each expected command came back on the commands topic.
"""
from PyQt5.QtCore import QObject, QTimer, pyqtSignal
from PyQt5.QtWidgets import QApplication

from peppertrace.gui import model

COMMANDS = ("CONNECT", "DISCONNECT", "START_DEMONSTRATE", "STOP_DEMONSTRATE", "RECORD",
            "START_RECORD", "STOP_RECORD", "START_REPLAY", "STOP_REPLAY", "FILTER",
            "LIST_DEMOS", "DELETE_DEMO", "RENAME_DEMO")


class SelfTest(QObject):
    """Runs the button sequence on `window`; `finished(ok)` at the end."""

    finished = pyqtSignal(bool)
    _heard = pyqtSignal(str)

    def __init__(self, window, step_s=1.0, parent=None):
        super().__init__(parent)
        self.window = window
        self.step_ms = int(step_s * 1000)
        self.received = []
        self.expected = []
        self.dialog_seen = False
        self.failures = []
        self._heard.connect(self.received.append)
        self._stop_listening = window.bridge.listen_commands(self._heard.emit)
        w = window
        # The recorder is not needed: the buttons are enabled locally for the test.
        w.ignore_state = True
        w.set_state(model.permissive_state(COMMANDS))
        w.path_edit.setText(f"{w.config['data_dir']}/unit_test/demo_1_unit_test.bag")
        self.steps = [
            ("CONNECT", w.connect_button,
             [model.connect_command(w.ip_edit.text(), w.port_edit.text())]),
            ("DISCONNECT", w.disconnect_button, ["DISCONNECT"]),
            ("START_DEMONSTRATE", w.start_demonstrate_button, ["START_DEMONSTRATE"]),
            ("STOP_DEMONSTRATE", w.stop_demonstrate_button, ["STOP_DEMONSTRATE"]),
            ("START_RECORD", w.start_record_button,
             [model.record_command(w.selected_kinds()), "START_RECORD"]),
            ("STOP_RECORD", w.stop_record_button, ["STOP_RECORD"]),
            ("START_REPLAY", w.start_replay_button, [f"START_REPLAY,{w.path_edit.text()}"]),
            ("STOP_REPLAY", w.stop_replay_button, ["STOP_REPLAY"]),
            ("BROWSE", w.browse_button, []),
            ("CLEAR", w.clear_button, []),
        ]

    def start(self):
        self.window.bridge.loginfo("Running unit tests...")
        QTimer.singleShot(self.step_ms, self._next)

    def _next(self):
        if not self.steps:
            QTimer.singleShot(self.step_ms, self._finish)
            return
        name, button, expected = self.steps.pop(0)
        self.window.bridge.loginfo(f"Testing {name} button...")
        self.expected += expected
        if name == "BROWSE":
            # The dialog is modal: close it from a timer once it is up.
            QTimer.singleShot(min(self.step_ms, 1500), self._close_dialog)
        if name == "CLEAR":
            self.window.append_log("[INFO] [GUI] this line is cleared by the CLEAR test")
        button.click()
        if name == "CLEAR" and self.window.log_view.lines():
            self.failures.append(f"CLEAR left {len(self.window.log_view.lines())} lines")
        QTimer.singleShot(self.step_ms, self._next)

    def _close_dialog(self):
        dialog = QApplication.activeModalWidget()
        if dialog is not None:
            self.dialog_seen = True
            self.window.bridge.loginfo(f"File dialog opened in {self.window.config['data_dir']}; "
                                      "closing it")
            dialog.reject()

    def _finish(self):
        self._stop_listening()
        missing = [c for c in self.expected if c not in self.received]
        if missing:
            self.failures.append(f"not seen on {self.window.config['gui_commands_topic']}: "
                                 f"{missing}")
        if not self.dialog_seen:
            self.failures.append("the file dialog did not open")
        for failure in self.failures:
            self.window.bridge.logerr(f"Unit test failed: {failure}")
        if not self.failures:
            self.window.bridge.loginfo("All tests completed.")
        self.finished.emit(not self.failures)
