"""Plain-Python events the views subscribe to (docs/design.md section 2, napari's EventedModel idea).

The editing session knows nothing about Qt: a view connects a callback and schedules its own
redraw. Callbacks run in the order they were connected; one that raises does not stop the
others from hearing the event (a broken view must not break the session).
"""

from __future__ import annotations

import logging
from collections.abc import Callable

log = logging.getLogger(__name__)


class Event:
    """One kind of change; ``emit(*args)`` calls every connected callback with ``args``."""

    def __init__(self, name: str):
        self.name = name
        self._callbacks: list[Callable] = []

    def connect(self, callback: Callable) -> Callable:
        if callback not in self._callbacks:
            self._callbacks.append(callback)
        return callback

    def disconnect(self, callback: Callable) -> None:
        if callback in self._callbacks:
            self._callbacks.remove(callback)

    def emit(self, *args) -> None:
        for cb in list(self._callbacks):
            try:
                cb(*args)
            except Exception:  # a view's bug is logged, the session carries on
                log.exception("event %s: callback %r failed", self.name, cb)

    def __len__(self) -> int:
        return len(self._callbacks)


class SessionEvents:
    """The events of an editing session."""

    def __init__(self):
        self.film = Event("film")  # (film) the film was replaced or its frames changed
        self.frame = Event("frame")  # (current frame number or None)
        self.pose = Event("pose")  # (pose) the pose on show changed
        self.selection = Event("selection")  # (joint index or None)
        self.message = Event("message")  # (text, level) level: "info" | "warning" | "error"
        self.modified = Event("modified")  # (bool) unsaved changes
        self.path = Event("path")  # (path or None) the film's file
