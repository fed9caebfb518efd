"""What an edit is (docs/design.md section 2; glue's core/command.py pattern): a
:class:`Command` with do() / undo() and a label; gestures, whose steps merge into one undo step
by one routine (:func:`merge_steps`) behind both undo stacks; and :class:`History`, the plain
undo history of scripts and tests (the window's is a QUndoStack, ``aohm.ui.undo``).

A command computes its result when it is made: a refused edit (a joint limit, an unreachable
goal, a bad frame number) raises its typed error there, before anything changes — the pose and
the film stay as they were and the error's message is the one to show (thesis section 2.3).

Gestures: commands made with the same ``gesture`` token (one slider drag, one joint drag) merge
into one undo step that goes from the state before the gesture to the state after it.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence


_gestures = itertools.count(1)


def new_gesture(kind: str = "gesture") -> tuple[str, int]:
    """A token no other gesture has: every slider drag and joint drag takes a fresh one, so
    its commands merge with each other and never with the previous gesture's."""
    return (kind, next(_gestures))


class Command:
    label = "edit"
    gesture = None  # equal, non-None tokens on consecutive commands of one kind merge
    notes: Sequence[str] = ()  # things to tell the animator beside the label

    def do(self) -> None:
        raise NotImplementedError

    def undo(self) -> None:
        raise NotImplementedError

    def merge(self, later: "Command") -> bool:
        """Absorb ``later`` (already done) into this step; True if merged."""
        return False

    def is_noop(self) -> bool:
        """Does this step (after merging a gesture) change nothing? Then it is dropped."""
        return False


def merge_steps(earlier: Command, later: Command) -> bool | None:
    """The one merge of a gesture's steps, behind every undo stack (:class:`History` here, the
    window's QUndoStack in ``aohm.ui.undo``): ``later`` (already done) is absorbed into
    ``earlier``. None: they do not merge (``later`` is a step of its own); True: merged; False:
    merged into a step that changes nothing (a drag back where it began), already undone, so
    the stack drops it and the film is not 'modified'."""
    if not earlier.merge(later):
        return None
    if earlier.is_noop():
        earlier.undo()  # (puts back the revision)
        return False
    return True


class History:
    def __init__(self):
        self.done: list[Command] = []
        self.undone: list[Command] = []

    def push(self, command: Command) -> Command:
        command.do()
        self.undone.clear()
        merged = merge_steps(self.done[-1], command) if self.done else None
        if merged is not None:
            step = self.done[-1]
            if merged is False:  # a gesture back where it began leaves no step
                self.done.pop()
            return step
        self.done.append(command)
        return command

    def undo(self) -> Command | None:
        if not self.done:
            return None
        c = self.done.pop()
        c.undo()
        self.undone.append(c)
        return c

    def redo(self) -> Command | None:
        if not self.undone:
            return None
        c = self.undone.pop()
        c.do()
        self.done.append(c)
        return c
