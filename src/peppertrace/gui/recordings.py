"""The demo library panel: the recorder's recordings with replay, rename and delete.

Nothing here touches files: every action is a command string that the recorder serves,
and the list refreshes from its latched /peppertrace/demos answer. A row is one recording
(`<demo>/demo_<N>`); replay plays that recording, rename and delete act on its whole demo,
as the grammar's RENAME_DEMO and DELETE_DEMO take a demo name.
"""
from PyQt5.QtCore import Qt, pyqtSignal
from PyQt5.QtWidgets import (QAbstractItemView, QHBoxLayout, QHeaderView, QInputDialog,
                             QMessageBox, QPushButton, QTableWidget, QTableWidgetItem,
                             QVBoxLayout, QWidget)

from peppertrace.gui import model


class RecordingsPanel(QWidget):
    command = pyqtSignal(str)
    #: the selected row changed (the window re-evaluates which buttons are enabled)
    selection_changed = pyqtSignal()
    #: (level, text) for the log box when the user's input cannot be sent.
    problem = pyqtSignal(str, str)

    COLUMNS = ("demo", "#", "date", "length", "recorded")

    def __init__(self, parent=None):
        super().__init__(parent)
        self.recordings = []
        self.table = QTableWidget(0, len(self.COLUMNS), self)
        self.table.setHorizontalHeaderLabels(self.COLUMNS)
        self.table.setSelectionBehavior(QAbstractItemView.SelectRows)
        self.table.setSelectionMode(QAbstractItemView.SingleSelection)
        self.table.setEditTriggers(QAbstractItemView.NoEditTriggers)
        self.table.verticalHeader().setVisible(False)
        head = self.table.horizontalHeader()
        head.setSectionResizeMode(QHeaderView.ResizeToContents)
        head.setStretchLastSection(True)
        self.table.doubleClicked.connect(lambda _: self.replay_button.click())
        self.refresh_button = QPushButton("REFRESH", self)
        self.replay_button = QPushButton("REPLAY", self)
        self.rename_button = QPushButton("RENAME", self)
        self.delete_button = QPushButton("DELETE", self)
        self.refresh_button.clicked.connect(lambda: self.command.emit("LIST_DEMOS"))
        self.replay_button.clicked.connect(self.replay_selected)
        self.rename_button.clicked.connect(self.rename_selected)
        self.delete_button.clicked.connect(self.delete_selected)
        self.table.itemSelectionChanged.connect(self.selection_changed.emit)
        buttons = QHBoxLayout()
        for b in (self.refresh_button, self.replay_button, self.rename_button,
                  self.delete_button):
            buttons.addWidget(b)
        lay = QVBoxLayout(self)
        lay.setContentsMargins(4, 4, 4, 4)
        lay.addWidget(self.table)
        lay.addLayout(buttons)

    def set_recordings(self, recordings):
        selected = self.selected()
        self.recordings = list(recordings)
        self.table.setRowCount(len(self.recordings))
        for row, r in enumerate(self.recordings):
            length = "recording..." if r.active else model.format_duration(r.duration_s)
            # "YYYY-MM-DD HH:MM:SS" without the seconds: room for what was recorded.
            date = r.date[:16] if len(r.date) == 19 else r.date
            cells = (r.demo, str(r.index), date, length,
                     ", ".join(model.summarise_whats(r.whats)))
            tip = f"{r.ref}, {r.date}\n" + "\n".join(r.paths)
            for col, text in enumerate(cells):
                item = QTableWidgetItem(text)
                item.setToolTip(tip)
                if col in (1, 3):
                    item.setTextAlignment(Qt.AlignRight | Qt.AlignVCenter)
                self.table.setItem(row, col, item)
            if selected is not None and r.ref == selected.ref:
                self.table.selectRow(row)
        self.selection_changed.emit()

    def selected(self):
        """The selected RecordingEntry, or None."""
        rows = self.table.selectionModel().selectedRows()
        if not rows or rows[0].row() >= len(self.recordings):
            return None
        return self.recordings[rows[0].row()]

    def selection_problem(self):
        """Why the selection cannot be replayed/renamed/deleted now, or None."""
        r = self.selected()
        if r is None:
            return "select a recording in the list first"
        if r.active:
            return f"{r.ref} is still being recorded: press Record STOP first"
        return None

    def select(self, ref):
        """Select the row of recording `ref` (`<demo>/demo_<N>`) or of a demo's newest one."""
        rows = [i for i, r in enumerate(self.recordings) if ref in (r.ref, r.demo)]
        if rows:
            self.table.selectRow(rows[-1])
        return bool(rows)

    def replay_selected(self):
        r = self.selected()
        if r is not None:
            self._emit(lambda: model.start_replay_command(r.ref))

    def rename_selected(self):
        r = self.selected()
        if r is None:
            return
        new, ok = QInputDialog.getText(self, "Rename demo",
                                       f"New name for the demo '{r.demo}' (all its "
                                       "recordings):", text=r.demo)
        if not ok or not new.strip() or new.strip() == r.demo:
            return
        self._emit(lambda: model.rename_command(r.demo, new))

    def delete_selected(self):
        r = self.selected()
        if r is None:
            return
        count = sum(1 for x in self.recordings if x.demo == r.demo)
        answer = QMessageBox.question(
            self, "Delete demo",
            f"Delete the demo '{r.demo}' and its {count} recording(s)? This cannot be undone.",
            QMessageBox.Yes | QMessageBox.No, QMessageBox.No)
        if answer == QMessageBox.Yes:
            self._emit(lambda: model.delete_command(r.demo))

    def _emit(self, build):
        try:
            self.command.emit(build())
        except ValueError as exc:
            self.problem.emit("WARN", f"[GUI] {exc}")
