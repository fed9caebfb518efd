"""Starting the editor: the QApplication, the window, an optional film, and the
``--screenshot OUT.png --quit-after MS`` check that tests, CI and people use to see the window."""

from __future__ import annotations

import logging
import sys

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication

from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.ui import autosave
from aohm.ui.main_window import MainWindow


def make_window(path=None, demo: bool = False):
    """A main window on ``path`` (a film, figure file or BVH) or on a new film. A ``demo`` film
    (shipped with the program) opens as a new film: SAVE-FILM asks where, never writing into
    the installation."""
    window = MainWindow(Session())
    if path is not None:
        if not window.open_path(path):
            raise OpenFailed(window.message_bar.last_message[0])
        window.undo_stack.clear()  # opening the film at start-up is not an edit to undo
        if demo:
            window.session.path = None
            window.session.events.path.emit(None)
    return window


class OpenFailed(Exception):
    pass


def install_excepthook(window):
    """A bug in a Qt slot becomes a message in the window (and the log), never a dead editor."""
    log = logging.getLogger("aohm.ui")

    def hook(kind, value, tb):
        if isinstance(value, AohmError):
            window.say(str(value), "error")
            return
        log.error("internal error", exc_info=(kind, value, tb))
        window.say(f"internal error: {kind.__name__}: {value}", "error")

    sys.excepthook = hook


def run(
    path=None,
    screenshot=None,
    quit_after: int | None = None,
    size=(1360, 860),
    demo: bool = False,
    recover: bool = False,
) -> int:
    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setApplicationName("AOHM")
    try:
        window = make_window(path, demo)
    except OpenFailed as e:
        raise AohmError(str(e)) from None
    window.resize(*size)
    window.show()
    install_excepthook(window)
    # what a crashed editor left, offered (or taken: --recover)
    if recover:
        autosave.offer_recovery(window, ask=False)
    elif screenshot is None and quit_after is None:  # never a modal question in a scripted run
        QTimer.singleShot(0, lambda: autosave.offer_recovery(window))
    status = {"code": 0}
    if screenshot is not None:

        def shoot():
            try:
                window.save_screenshot(screenshot)
            except AohmError as e:
                print(f"aohm: {e}", file=sys.stderr)
                status["code"] = 2
            window.session.mark_saved()  # quitting for a screenshot loses nothing
            app.quit()

        QTimer.singleShot(quit_after if quit_after is not None else 1000, shoot)
    elif quit_after is not None:

        def leave():
            window.session.mark_saved()
            app.quit()

        QTimer.singleShot(quit_after, leave)
    app.exec()
    return status["code"]
