"""The Qt-free editing session and its undoable commands (docs/design.md section 2)."""

from aohm.editor.events import Event, SessionEvents
from aohm.editor.session import Session

__all__ = ["Event", "Session", "SessionEvents"]
