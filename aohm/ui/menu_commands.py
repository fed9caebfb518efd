"""MENU-COM in the window (Appendix B, Figs. B.8–B.10): DO-COM, CHANGE-PAR with Prev / Ok /
Next over a command's primitive operations, DEFINE-COM recording with the relative/absolute
switch and DONE / CANCEL, and DEL-COM for the animator's own commands.

The library and the recorder are aohm.motion's; this module only asks and shows. A gesture
(one slider drag, one joint drag) is recorded as one operation: its last state.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (QCheckBox, QDialog, QDoubleSpinBox, QGridLayout, QHBoxLayout, QLabel, QPushButton,
                               QVBoxLayout)

from aohm.editor import commands as C
from aohm.errors import AohmError
from aohm.ui import dialogs

KIND_WORDS = {"rotate": "ROTATION", "translate": "TRANSLATION", "position": "POSITIONING", "call": "CALL"}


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
        self.title.setText(f"<b>{KIND_WORDS.get(op.kind, op.kind.upper())}</b> {op.joint or ''} "
                           f"(operation {self.index + 1} of {n})")
        self.nature.setText("relative" if op.relative else "absolute")
        while self.grid.count():
            w = self.grid.takeAt(0).widget()
            if w is not None:
                w.deleteLater()
        self.spins = []
        names = {"rotate": ["θ φ ψ".split()[getattr(op, "axis", 1) - 1]], "translate": ["X", "Y", "Z"],
                 "position": ["X", "Y", "Z"]}.get(op.kind, [])
        values = self.values.get(self.index, op.parameters)
        for k, (name, v) in enumerate(zip(names, values)):
            sp = QDoubleSpinBox(decimals=3, minimum=-100000, maximum=100000, value=float(v))
            self.grid.addWidget(QLabel(name), k, 0)
            self.grid.addWidget(sp, k, 1)
            self.spins.append(sp)
        if not names:
            self.grid.addWidget(QLabel(f"calls {op.command}: nothing to change"), 0, 0)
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


class DefineCommandDialog(QDialog):
    """DEFINE-COM (Fig. B.10): says that what the animator does is recorded; relative/absolute; DONE/CANCEL."""

    def __init__(self, window):
        super().__init__(window)
        self.window = window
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
        self.relative.toggled.connect(lambda on: window._recorder.set_relative(on))
        self.done_button.clicked.connect(lambda: window._guard(finish_recording, window))
        self.cancel_button.clicked.connect(lambda: cancel_recording(window))
        self.setWindowFlag(Qt.WindowStaysOnTopHint, True)

    def refresh(self):
        r = self.window._recorder
        n = len(r.operations) + (1 if self.window._pending_record else 0) if r else 0
        self.count.setText(f"{n} operation{'s' if n != 1 else ''} recorded")


# --- the window's MENU-COM functions -------------------------------------------------------------
def change_parameters(window, library):
    name = dialogs.ask_item(window, "CHANGE-PAR", "menu command:", list(library.names()))
    if not name:
        return
    command = library.get(name)
    if not command.operations:
        return window.say(f"{name} has no operations", "warning")
    dlg = ChangeParameterDialog(command, window)
    if dlg.exec() == QDialog.Accepted:
        window.say(f"{name}: " + ("parameters changed; DO-COM uses them" if command.is_changed
                                  else "the parameters as defined"))
        if not command.system:
            library.save_user()


def delete_command(window, library):
    names = list(library.user_names())
    if not names:
        return window.say("there are no user-defined menu commands to delete (system commands stay)", "warning")
    name = dialogs.ask_item(window, "DEL-COM", "delete your menu command:", names)
    if name and dialogs.confirm(window, "DEL-COM", f"Delete the menu command {name}?"):
        command = library.get(name)
        library.delete(name)
        try:
            library.save_user()
        except (AohmError, OSError) as e:  # the file still has it: so does the library
            library.add_user(command)
            raise AohmError(f"menu command {name} not deleted: {e}") from None
        window.say(f"menu command {name} deleted")


def define_command(window, on: bool):
    """The DEFINE-COM action toggled: start recording, or (off) finish as DONE would."""
    from aohm.motion import Recorder

    if on:
        if window._recorder is not None:
            return
        window._recorder = Recorder(window.session.skeleton, relative=True)
        window._recorder.start()
        window._pending_record = None
        window._define_dialog = DefineCommandDialog(window)
        window._define_dialog.show()
        window.say("DEFINE-COM: recording; DONE names the command, CANCEL drops it")
    elif window._recorder is not None:
        if not window._guard(finish_recording, window):
            window.actions["define_com"].setChecked(True)  # still recording: DONE was not completed


def finish_recording(window) -> bool:
    flush(window)
    rec = window._recorder
    if rec is None:
        return False
    if not rec.operations:
        raise AohmError("nothing was recorded: do some operations before DONE, or CANCEL")
    name = dialogs.ask_text(window, "DEFINE-COM", "name of the new menu command:")
    if not name:
        return False
    library = window._library()
    replaced = library.get(name) if name in library else None
    command = rec.done(name)
    try:
        library.add_user(command)
    except AohmError:
        _resume(rec, command)  # keep recording what was there, so a better name can be given
        raise
    try:
        path = library.save_user()
    except (AohmError, OSError) as e:  # not in the file: not in the library, and still recording
        if replaced is not None:
            library.add_user(replaced)
        else:
            library.delete(command.name)
        _resume(rec, command)
        raise AohmError(f"menu command {command.name} not saved: {e}; still recording (DONE tries again)") from None
    _stop(window)
    window.say(f"menu command {command.name} defined ({len(command.operations)} operations, saved in {path})")
    return True


def _resume(rec, command) -> None:
    """Go on recording with the operations of ``command`` already there."""
    rec.start()
    for op in command.operations:
        rec.record(op)


def cancel_recording(window):
    if window._recorder is not None:
        window._recorder.cancel()
    _stop(window)
    window.say("DEFINE-COM cancelled: nothing recorded")


def _stop(window):
    window._recorder = None
    window._pending_record = None
    a = window.actions["define_com"]
    a.blockSignals(True)
    a.setChecked(False)
    a.blockSignals(False)
    dlg = getattr(window, "_define_dialog", None)
    if dlg is not None:
        dlg.close()
        window._define_dialog = None


def record(window, command):
    """Called for every pose edit pushed while recording; a gesture is recorded once, at its end."""
    pending = window._pending_record
    if pending is not None and (command.gesture is None or command.gesture != pending[1].gesture):
        flush(window)
    if command.gesture is not None:
        first = pending[0] if pending is not None and pending[1].gesture == command.gesture else command.before
        window._pending_record = (first, command)
    else:
        _record_now(window, command, command.before)
    if getattr(window, "_define_dialog", None) is not None:
        window._define_dialog.refresh()


def flush(window):
    pending = getattr(window, "_pending_record", None)
    if pending is not None:
        window._pending_record = None
        _record_now(window, pending[1], pending[0])


def _record_now(window, command, before):
    from aohm.motion import Call, Positioning, Rotation, Translation
    from aohm.motion.recorder import record_pose_change

    rec = window._recorder
    sk = window.session.skeleton
    if isinstance(command, C.RotateJoint):
        rec.record(Rotation(sk.names[command.joint], command.dof + 1,
                            float(command.after.angles[command.joint, command.dof]), relative=False), before)
    elif isinstance(command, C.TranslateBody):
        rec.record(Translation(*map(float, command.after.root), relative=False), before)
    elif isinstance(command, C.PositionJoint) and command.result.status == "reached":
        rec.record(Positioning(sk.names[command.joint], *map(float, command.goal), relative=False), before)
    elif isinstance(command, C.ApplyMenuCommand):
        rec.record(Call(command.name))
    else:
        record_pose_change(rec, before, command.after)
