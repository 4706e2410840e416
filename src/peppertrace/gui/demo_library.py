"""The demo library panel: the recorder's list of demos with replay, rename and delete.

Nothing here touches files: every action is a /gui/commands string that the recorder serves,
and the list refreshes from its latched /peppertrace/demos answer.
"""
from PyQt5.QtCore import Qt, pyqtSignal
from PyQt5.QtWidgets import (QAbstractItemView, QHBoxLayout, QHeaderView, QInputDialog,
                             QMessageBox, QPushButton, QTableWidget, QTableWidgetItem,
                             QVBoxLayout, QWidget)

from peppertrace.gui import model


class DemoLibrary(QWidget):
    command = pyqtSignal(str)
    #: the selected row changed (the window re-evaluates which buttons are enabled)
    selection_changed = pyqtSignal()
    #: (level, text) for the log box when the user's input cannot be sent.
    problem = pyqtSignal(str, str)

    COLUMNS = ("name", "date", "length", "recorded")

    def __init__(self, parent=None):
        super().__init__(parent)
        self.demos = []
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

    def set_demos(self, demos):
        selected = self.selected_name()
        self.demos = list(demos)
        self.table.setRowCount(len(self.demos))
        for row, d in enumerate(self.demos):
            cells = (d.name, d.date, model.format_duration(d.duration_s), ", ".join(d.kinds))
            for col, text in enumerate(cells):
                item = QTableWidgetItem(text)
                item.setToolTip("\n".join(d.bags) or d.name)
                if col == 2:
                    item.setTextAlignment(Qt.AlignRight | Qt.AlignVCenter)
                self.table.setItem(row, col, item)
            if d.name == selected:
                self.table.selectRow(row)
        self.selection_changed.emit()

    def selected_name(self):
        rows = self.table.selectionModel().selectedRows()
        if not rows or rows[0].row() >= len(self.demos):
            return None
        return self.demos[rows[0].row()].name

    def select(self, name):
        for row, d in enumerate(self.demos):
            if d.name == name:
                self.table.selectRow(row)
                return True
        return False

    def replay_selected(self):
        name = self.selected_name()
        if name:
            self.command.emit(model.start_replay_command(name))

    def rename_selected(self):
        name = self.selected_name()
        if not name:
            return
        new, ok = QInputDialog.getText(self, "Rename demo", f"New name for '{name}':",
                                       text=name)
        if not ok or not new.strip() or new.strip() == name:
            return
        try:
            self.command.emit(model.rename_command(name, new))
        except ValueError as exc:
            self.problem.emit("WARN", f"[GUI] {exc}")

    def delete_selected(self):
        name = self.selected_name()
        if not name:
            return
        answer = QMessageBox.question(
            self, "Delete demo",
            f"Delete the demo '{name}' and its recordings? This cannot be undone.",
            QMessageBox.Yes | QMessageBox.No, QMessageBox.No)
        if answer == QMessageBox.Yes:
            self.command.emit(model.delete_command(name))
