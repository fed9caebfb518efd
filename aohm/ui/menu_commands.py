"""MENU-COM in the window (Appendix B, Figs. B.8–B.10): DO-COM, CHANGE-PAR with Prev / Ok /
Next over a command's primitive operations, and DEL-COM for the animator's own commands.
DEFINE-COM's panel is :mod:`aohm.ui.recording_panel`.

The library is aohm.editor.menu_library's (read for the figure, saved all or nothing); this
module only asks and shows.
"""

from __future__ import annotations

from PySide6.QtWidgets import QDialog, QDoubleSpinBox, QGridLayout, QHBoxLayout, QLabel, QPushButton, QVBoxLayout

from aohm.editor import commands as C
from aohm.editor.menu_library import MenuLibrary, delete_user_command
from aohm.motion.library import skipped_messages
from aohm.ui import dialogs

KIND_WORDS = {
    "rotate": "ROTATION",
    "translate": "TRANSLATION",
    "position": "POSITIONING",
    "call": "CALL",
    "support": "SUPPORT",
}


class ChangeParameterDialog(QDialog):
    """CHANGE-PAR: one primitive operation at a time; Prev / Next keep what was typed, Ok ends."""

    def __init__(self, command, parent=None):
        super().__init__(parent)
        self.command = command
        self.setWindowTitle(f"CHANGE-PAR — {command.name}")
        self.index = 0
        self.values: dict[int, tuple] = {}
        self.title = QLabel()
        self.nature = QLabel()
        self.grid = QGridLayout()
        self.spins: list[QDoubleSpinBox] = []
        self.prev_button, self.ok_button, self.next_button = QPushButton("Prev"), QPushButton("Ok"), QPushButton("Next")
        self.reset_button = QPushButton("Reset all")
        self.reset_button.setToolTip("forget every changed value: the command as defined")
        lay = QVBoxLayout(self)
        lay.addWidget(self.title)
        lay.addWidget(self.nature)
        lay.addLayout(self.grid)
        row = QHBoxLayout()
        for b in (self.prev_button, self.ok_button, self.next_button, self.reset_button):
            row.addWidget(b)
        lay.addLayout(row)
        self.prev_button.clicked.connect(lambda: self.go(self.index - 1))
        self.next_button.clicked.connect(lambda: self.go(self.index + 1))
        self.ok_button.clicked.connect(self.finish)
        self.reset_button.clicked.connect(self.reset)
        self.show_operation()

    @property
    def operations(self):
        return self.command.effective

    def show_operation(self):
        op = self.operations[self.index]
        n = len(self.operations)
        self.title.setText(
            f"<b>{KIND_WORDS.get(op.kind, op.kind.upper())}</b> {op.joint or ''} (operation {self.index + 1} of {n})"
        )
        self.nature.setText("relative" if op.relative else "absolute")
        while self.grid.count():
            w = self.grid.takeAt(0).widget()
            if w is not None:
                w.deleteLater()
        self.spins = []
        axis = getattr(op, "axis", 1)
        rotated = axis if isinstance(axis, str) else "θ φ ψ".split()[axis - 1]  # 'flexion' or θ φ ψ
        names = {"rotate": [rotated], "translate": ["X", "Y", "Z"], "position": ["X", "Y", "Z"]}.get(op.kind, [])
        values = self.values.get(self.index, op.parameters)
        for k, (name, v) in enumerate(zip(names, values)):
            sp = QDoubleSpinBox(decimals=3, minimum=-100000, maximum=100000, value=float(v))
            self.grid.addWidget(QLabel(name), k, 0)
            self.grid.addWidget(sp, k, 1)
            self.spins.append(sp)
        if not names:
            what = f"calls {op.command}" if op.kind == "call" else op.describe()
            self.grid.addWidget(QLabel(f"{what}: nothing to change"), 0, 0)
        self.prev_button.setEnabled(self.index > 0)
        self.next_button.setEnabled(self.index < n - 1)

    def note(self):
        if self.spins:
            self.values[self.index] = tuple(sp.value() for sp in self.spins)

    def go(self, i):
        self.note()
        self.index = min(max(i, 0), len(self.operations) - 1)
        self.show_operation()

    def finish(self):
        """Ok: keep the values that differ from what the operation now has."""
        self.note()
        for i, vals in self.values.items():
            if tuple(vals) != tuple(self.operations[i].parameters):
                self.command.change_parameter(i, vals)
        self.accept()

    def reset(self):
        self.command.reset()
        self.values.clear()
        self.show_operation()


class MenuCommands:
    """The window's DO-COM, CHANGE-PAR and DEL-COM on the library of the figure being edited."""

    def __init__(self, window):
        self.window = window
        self.menus = MenuLibrary(window.session)

    def library(self):
        """The library for the film's figure; commands its file could not give are said once."""
        library, errors = self.menus.current()
        for line in skipped_messages(errors):
            self.window.say(line, "warning")
        return library

    def _none_apply(self, library) -> bool:
        """An empty library (a capture's figure: the system commands name the default figure's
        joints) is said, instead of offering an empty list."""
        if library.names():
            return False
        self.window.say(
            "no menu command applies to this figure: the commands name joints it does not have "
            "(DEFINE-COM records one of its own)",
            "warning",
        )
        return True

    def do_com(self):
        w = self.window
        lib = self.library()
        if self._none_apply(lib):
            return
        name = dialogs.ask_command(w, "DO-COM", "menu command:", [(n, lib.get(n).summary()) for n in lib.names()])
        if name:
            w.push(lambda: C.ApplyMenuCommand(w.session, name, lib))

    def change_parameters(self):
        w, library = self.window, self.library()
        if self._none_apply(library):
            return
        name = dialogs.ask_item(w, "CHANGE-PAR", "menu command:", list(library.names()))
        if not name:
            return
        command = library.get(name)
        if not command.operations:
            return w.say(f"{name} has no operations", "warning")
        dlg = ChangeParameterDialog(command, w)
        if dlg.exec() == QDialog.Accepted:
            w.say(
                f"{name}: "
                + ("parameters changed; DO-COM uses them" if command.is_changed else "the parameters as defined")
            )
            if not command.system:
                library.save_user()

    def delete_command(self):
        w, library = self.window, self.library()
        names = list(library.user_names())
        if not names:
            return w.say("there are no user-defined menu commands to delete (system commands stay)", "warning")
        name = dialogs.ask_item(w, "DEL-COM", "delete your menu command:", names)
        if name and dialogs.confirm(w, "DEL-COM", f"Delete the menu command {name}?"):
            delete_user_command(library, name)  # not saved: raised, and the library still has it
            w.say(f"menu command {name} deleted")
