"""The selected recording's details: its quality figures and picture, and EXPORT.

Both run the `peppertrace` command itself in a QProcess (gui.gesture_model builds the command
lines): `report` into a folder of this panel when a recording is selected, `export` when
EXPORT is pressed and a file chosen. Nothing blocks the Qt thread, and a failure shows the
command's own one-line message in the log box.
"""
import json
import tempfile
from pathlib import Path

from PyQt5.QtCore import QProcess, Qt, pyqtSignal
from PyQt5.QtGui import QPixmap
from PyQt5.QtWidgets import (QComboBox, QFileDialog, QGridLayout, QHBoxLayout, QLabel,
                             QLineEdit, QPushButton, QSizePolicy, QVBoxLayout, QWidget)

from peppertrace.core.gesture_formats import EXTENSIONS, FORMATS
from peppertrace.gui import gesture_model

FILTERS = {"choregraphe": "Choregraphe Python script (*.py)",
           "qianim": "NAOqi animation (*.qianim)", "json": "JSON (*.json)", "csv": "CSV (*.csv)"}


def _key(entry):
    """A recording renamed, re-recorded or grown is another one to measure."""
    return entry.ref, tuple(entry.paths), entry.duration_s, entry.active


class RecordingDetails(QWidget):
    #: (level, text) for the log box
    problem = pyqtSignal(str, str)
    #: the figures of the shown recording arrived (its ref)
    figures_ready = pyqtSignal(str)
    #: an export finished (exit status, file)
    exported = pyqtSignal(int, str)

    def __init__(self, parent=None):
        super().__init__(parent)
        self._dir = tempfile.TemporaryDirectory(prefix="peppertrace-quality-")
        self.entry = None
        self.figures = None
        self._report = None
        self._export = None
        self._cache = {}          # (ref, paths, duration) -> (figures, png path)
        self.figures_label = QLabel("Select a recording to see its quality figures.", self)
        self.figures_label.setWordWrap(True)
        self.figures_label.setMinimumWidth(120)
        self.figures_label.setTextInteractionFlags(Qt.TextSelectableByMouse)
        self.picture = QLabel(self)
        self.picture.setAlignment(Qt.AlignCenter)
        self.picture.setMinimumHeight(90)
        self.picture.setSizePolicy(QSizePolicy.Ignored, QSizePolicy.Ignored)
        self.format_box = QComboBox(self)
        self.format_box.addItems(FORMATS)
        self.format_box.setToolTip("choregraphe: a Python script playing it over NAOqi; "
                                   "qianim: a QiSDK animation; json / csv: the keys")
        self.start_edit = QLineEdit(self)
        self.end_edit = QLineEdit(self)
        self.speed_edit = QLineEdit("1", self)
        for edit, tip in ((self.start_edit, "trim start, s from the first command (empty: 0)"),
                          (self.end_edit, "trim end, s from the first command (empty: the end)"),
                          (self.speed_edit, "time scale: 2 = twice as fast (re-timed where too "
                                            "fast for Pepper)")):
            edit.setToolTip(tip)
            edit.setPlaceholderText("all" if edit is not self.speed_edit else "1")
        self.export_button = QPushButton("EXPORT", self)
        self.export_button.setObjectName("export_gesture")
        self.export_button.setToolTip("Write the selected recording as a gesture for Pepper "
                                      "apps (asks for a file)")
        self.export_button.clicked.connect(self.export_selected)
        row = QGridLayout()
        row.addWidget(self.format_box, 0, 0, 1, 4)
        row.addWidget(self.export_button, 0, 4, 1, 2)
        for col, (text, w) in enumerate((("from", self.start_edit), ("to", self.end_edit),
                                         ("speed", self.speed_edit))):
            w.setMinimumWidth(30)
            row.addWidget(QLabel(text, self), 1, 2 * col)
            row.addWidget(w, 1, 2 * col + 1)
        left = QVBoxLayout()
        left.addWidget(self.figures_label, 1)
        left.addLayout(row)
        lay = QHBoxLayout(self)
        lay.setContentsMargins(2, 2, 2, 2)
        lay.addLayout(left, 3)
        lay.addWidget(self.picture, 2)
        self.set_entry(None)

    # --- quality ------------------------------------------------------------------------
    def set_entry(self, entry):
        """Show recording `entry` (a gui.model.RecordingEntry) or nothing."""
        if entry is not None and self.entry is not None and _key(entry) == _key(self.entry):
            return
        self.entry = entry
        self.figures = None
        self.export_button.setEnabled(entry is not None and not entry.active)
        self.picture.clear()
        if entry is None:
            self.figures_label.setText("Select a recording to see its quality figures.")
            return
        if _key(entry) in self._cache:
            self._show(entry.ref, *self._cache[_key(entry)])
            return
        try:
            folder = Path(self._dir.name) / f"{entry.ref.replace('/', '_')}_{len(self._cache)}"
            argv = gesture_model.report_argv(entry, folder)
        except ValueError as exc:
            self.figures_label.setText(str(exc))
            return
        self.figures_label.setText(f"{entry.ref}: measuring...")
        self._report = self._start(argv, lambda code, out: self._report_done(entry, folder,
                                                                             code, out),
                                   self._report)

    def _report_done(self, entry, folder, code, output):
        if code != 0:
            self.figures_label.setText(f"{entry.ref}: {gesture_model.last_line(output)}")
            return
        try:
            figures = json.loads((folder / "quality.json").read_text())
        except (OSError, ValueError) as exc:
            self.figures_label.setText(f"{entry.ref}: quality.json unreadable ({exc})")
            return
        self._cache[_key(entry)] = (figures, folder / "quality.png")
        if self.entry is not None and _key(self.entry) == _key(entry):
            self._show(entry.ref, figures, folder / "quality.png")

    def _show(self, ref, figures, png):
        self.figures = figures
        self.figures_label.setText(f"<b>{ref}</b><br>" + "<br>".join(
            gesture_model.summary(figures)))
        self._pixmap = QPixmap(str(png))
        self._scale()
        self.figures_ready.emit(ref)

    def resizeEvent(self, event):
        super().resizeEvent(event)
        self._scale()

    def _scale(self):
        pixmap = getattr(self, "_pixmap", None)
        if pixmap is not None and not pixmap.isNull() and self.figures is not None:
            self.picture.setPixmap(pixmap.scaled(self.picture.size(), Qt.KeepAspectRatio,
                                                 Qt.SmoothTransformation))

    # --- export -------------------------------------------------------------------------
    def export_selected(self, folder=None):
        entry = self.entry
        if entry is None:
            self.problem.emit("WARN", "[GUI] select a recording in the list first")
            return
        fmt = self.format_box.currentText()
        try:   # check the fields before asking for a file
            gesture_model.export_argv(entry, fmt, "x", self.start_edit.text(),
                                      self.end_edit.text(), self.speed_edit.text())
        except ValueError as exc:
            self.problem.emit("WARN", f"[GUI] {exc}")
            return
        start = folder or str(Path(entry.paths[0]).parent)
        path, _ = QFileDialog.getSaveFileName(self, "Export the gesture",
                                              gesture_model.default_file(entry, fmt, start),
                                              FILTERS[fmt],
                                              options=QFileDialog.DontUseNativeDialog)
        if not path:
            return
        if not path.endswith(EXTENSIONS[fmt]):
            path += EXTENSIONS[fmt]
        argv = gesture_model.export_argv(entry, fmt, path, self.start_edit.text(),
                                         self.end_edit.text(), self.speed_edit.text())
        self.export_button.setEnabled(False)
        self._export = self._start(argv, lambda code, out: self._export_done(path, code, out),
                                   self._export)

    def _export_done(self, path, code, output):
        self.export_button.setEnabled(self.entry is not None and not self.entry.active)
        lines = [line for line in output.splitlines() if line.startswith("peppertrace export")]
        if code == 0:
            for line in lines:
                level = "WARN" if ": warning:" in line else "INFO"
                self.problem.emit(level, f"[GUI] {line}")
        else:
            self.problem.emit("ERROR", f"[GUI] {gesture_model.last_line(output)}")
        self.exported.emit(code, path)

    # --- processes ----------------------------------------------------------------------
    def _start(self, argv, done, previous):
        if previous is not None and previous.state() != QProcess.NotRunning:
            previous.finished.disconnect()
            previous.kill()
            previous.waitForFinished(1000)
        proc = QProcess(self)
        proc.setProcessChannelMode(QProcess.MergedChannels)
        proc.finished.connect(lambda code, _status: done(
            code, bytes(proc.readAll()).decode(errors="replace")))
        proc.errorOccurred.connect(lambda err: err == QProcess.FailedToStart and done(
            -1, f"cannot start {argv[0]}: {proc.errorString()}"))
        proc.start(argv[0], argv[1:])
        return proc

    def close_processes(self):
        for proc in (self._report, self._export):
            if proc is not None and proc.state() != QProcess.NotRunning:
                proc.kill()
                proc.waitForFinished(1000)
        self._dir.cleanup()
