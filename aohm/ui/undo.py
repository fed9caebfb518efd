"""QUndoCommand around an editor command (docs/design.md section 2: the UI wraps the Qt-free
commands of aohm.editor on a QUndoStack). Consecutive commands of one gesture merge, so a
slider drag or a joint drag is one undo step. The undo keys are the window's in its spin boxes too."""

from __future__ import annotations

from PySide6.QtCore import QEvent, QObject
from PySide6.QtGui import QKeySequence, QUndoCommand
from PySide6.QtWidgets import QAbstractSpinBox

from aohm.editor.commands import Command, merge_steps

#: one merge id for all editor commands; Command.merge decides whether two really merge
MERGE_ID = 0xA0A


class EditorUndoCommand(QUndoCommand):
    def __init__(self, command: Command):
        super().__init__(command.label)
        self.command = command
        self._cancelled = False

    def redo(self) -> None:
        self.command.do()

    def undo(self) -> None:
        self.command.undo()
        if self._cancelled:  # QUndoStack drops a command made obsolete by its undo
            self.setObsolete(True)

    def cancel(self) -> None:
        """A drag cancelled with Esc: the next undo of this step puts it back and removes it
        from the stack, so it cannot be redone."""
        self._cancelled = True

    def id(self) -> int:
        return MERGE_ID if self.command.gesture is not None else -1

    def mergeWith(self, other) -> bool:
        if not isinstance(other, EditorUndoCommand):
            return False
        merged = merge_steps(self.command, other.command)  # the editor's one merge
        if merged is None:
            return False
        self.setText(self.command.label)
        if merged is False:  # a gesture that ended where it began: no undo step
            self.setObsolete(True)
        return True


class UndoKeysToWindow(QObject):
    """Ctrl+Z, Ctrl+Shift+Z and Ctrl+Y in a spin box of the window undo and redo the window's
    edits. A spin box's line edit claims those keys for its own text undo (Qt's
    ShortcutOverride), so with a box focused — after typing a joint's angle, the usual case —
    the window's Undo never fired. The window's undo is what the animator means: a typed value
    is already an edit on the stack (and the box shows the pose again after the undo)."""

    KEYS = (QKeySequence.Undo, QKeySequence.Redo)

    def __init__(self, window, actions):
        super().__init__(window)
        self.sequences = [s for a in actions for s in a.shortcuts()]

    def _window_key(self, event) -> bool:
        if any(event.matches(k) for k in self.KEYS):
            return True
        pressed = QKeySequence(event.keyCombination())
        return any(pressed.matches(s) == QKeySequence.ExactMatch for s in self.sequences)

    def eventFilter(self, obj, event) -> bool:
        if event.type() == QEvent.ShortcutOverride and self._window_key(event):
            event.ignore()  # not the box's: the window's shortcut takes the key
            return True
        return False


def undo_keys_to_window(window) -> UndoKeysToWindow:
    """Give the window's Undo / Redo keys back to it in every spin box it holds."""
    keys = UndoKeysToWindow(window, (window.actions["undo"], window.actions["redo"]))
    for box in window.findChildren(QAbstractSpinBox):
        box.installEventFilter(keys)
    return keys
