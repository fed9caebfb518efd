"""DEFINE-COM in the window (Appendix B, Fig. B.10): the panel that says what the animator does
is being recorded, with the relative/absolute switch and DONE / CANCEL. What is recorded, and
what DONE keeps when saving fails, is :class:`aohm.editor.recording.CommandRecording`'s; this
module only shows it and asks for the name."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QCheckBox, QDialog, QHBoxLayout, QLabel, QPushButton, QVBoxLayout

from aohm.editor.recording import CommandRecording
from aohm.ui import dialogs


class DefineCommandDialog(QDialog):
    """The recording panel: the count of operations so far, relative/absolute, DONE/CANCEL."""

    def __init__(self, panel: RecordingPanel):
        window = panel.window
        super().__init__(window)
        self.setWindowTitle("DEFINE-COM")
        self.setModal(False)
        self.info = QLabel("Everything you do now is recorded as a new menu command.")
        self.count = QLabel("0 operations recorded")
        self.relative = QCheckBox("relative (record changes; off: record results)")
        self.relative.setChecked(True)
        self.done_button, self.cancel_button = QPushButton("DONE"), QPushButton("CANCEL")
        lay = QVBoxLayout(self)
        for w in (self.info, self.count, self.relative):
            lay.addWidget(w)
        row = QHBoxLayout()
        row.addWidget(self.done_button)
        row.addWidget(self.cancel_button)
        lay.addLayout(row)
        self.relative.toggled.connect(lambda on: panel.recording.set_relative(on))
        self.done_button.clicked.connect(lambda: window._guard(panel.finish))
        self.cancel_button.clicked.connect(panel.cancel)
        self.setWindowFlag(Qt.WindowStaysOnTopHint, True)

    def show_count(self, n: int) -> None:
        self.count.setText(f"{n} operation{'s' if n != 1 else ''} recorded")


class RecordingPanel:
    """The window's DEFINE-COM: the action toggled starts it; DONE, CANCEL or the action end it."""

    def __init__(self, window):
        self.window = window
        self.recording: CommandRecording | None = None
        self.dialog: DefineCommandDialog | None = None

    @property
    def active(self) -> bool:
        return self.recording is not None

    def toggled(self, on: bool):
        """The DEFINE-COM action toggled: start recording, or (off) finish as DONE would."""
        w = self.window
        if on:
            if self.recording is not None:
                return
            self.recording = CommandRecording(w.session.skeleton, relative=True)
            self.dialog = DefineCommandDialog(self)
            self.dialog.show()
            w.say("DEFINE-COM: recording; DONE names the command, CANCEL drops it")
        elif self.recording is not None:
            if not w._guard(self.finish):
                w.actions["define_com"].setChecked(True)  # still recording: DONE was not completed

    def record(self, command) -> None:
        """A pose edit the window pushed while recording."""
        self.recording.record(command)
        if self.dialog is not None:
            self.dialog.show_count(self.recording.count)

    def finish(self) -> bool:
        """DONE: ask the name; the command is in the library and the animator's file, or the
        error is raised and the recording goes on (a better name, DONE again)."""
        w = self.window
        rec = self.recording
        if rec is None:
            return False
        rec.ready()
        name = dialogs.ask_text(w, "DEFINE-COM", "name of the new menu command:")
        if not name:
            return False
        command, path = rec.done(name, w.menu_commands.library())
        self._stop()
        w.say(f"menu command {command.name} defined ({len(command.operations)} operations, saved in {path})")
        return True

    def cancel(self):
        if self.recording is not None:
            self.recording.cancel()
        self._stop()
        self.window.say("DEFINE-COM cancelled: nothing recorded")

    def _stop(self):
        self.recording = None
        a = self.window.actions["define_com"]
        a.blockSignals(True)
        a.setChecked(False)
        a.blockSignals(False)
        if self.dialog is not None:
            self.dialog.close()
            self.dialog = None
