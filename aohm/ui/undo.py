"""QUndoCommand around an editor command (docs/design.md section 2: the UI wraps the Qt-free
commands of aohm.editor on a QUndoStack). Consecutive commands of one gesture merge, so a
slider drag or a joint drag is one undo step."""

from __future__ import annotations

from PySide6.QtGui import QUndoCommand

from aohm.editor.commands import Command

#: one merge id for all editor commands; Command.merge decides whether two really merge
MERGE_ID = 0xA0A


class EditorUndoCommand(QUndoCommand):
    def __init__(self, command: Command):
        super().__init__(command.label)
        self.command = command

    def redo(self) -> None:
        self.command.do()

    def undo(self) -> None:
        self.command.undo()

    def id(self) -> int:
        return MERGE_ID if self.command.gesture is not None else -1

    def mergeWith(self, other) -> bool:
        if not isinstance(other, EditorUndoCommand):
            return False
        if self.command.merge(other.command):
            self.setText(self.command.label)
            if self.command.is_noop():  # a gesture that ended where it began: no undo step
                self.command.undo()     # (puts back the revision, so the film is not 'modified')
                self.setObsolete(True)
            return True
        return False
