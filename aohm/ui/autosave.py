"""The editor's autosave, recovery offer and 'changed on disk' check; the logic is
Qt-free in :mod:`aohm.editor.autosave` and :mod:`aohm.editor.disk_watch`.

- Every N seconds (QSettings ``autosave/interval_seconds``, default 60, 0 switches it off) a
  film with unsaved changes is written to this editor's recovery file, atomically.
- At start, recovery files a crashed editor left are offered (``aohm gui --recover`` takes the
  newest without asking); a clean exit removes this editor's own.
- Before a save overwrites the film's file, a change another program made to it since it was
  read or written is noticed and the animator asked.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QObject, QSettings, QTimer
from PySide6.QtWidgets import QApplication, QMessageBox

from aohm.editor import commands as C
from aohm.editor.autosave import DEFAULT_INTERVAL_S, Autosaver, discard, orphans, recover
from aohm.editor.disk_watch import DiskWatch
from aohm.errors import AohmError

INTERVAL_KEY = "autosave/interval_seconds"


def settings() -> QSettings:
    return QSettings("AOHM", "AOHM")


def interval_seconds() -> int:
    """The autosave interval from the settings (default 60 s; 0 = off; nonsense = default)."""
    value = settings().value(INTERVAL_KEY, DEFAULT_INTERVAL_S)
    try:
        seconds = int(float(value))
    except (TypeError, ValueError):
        return DEFAULT_INTERVAL_S
    return max(seconds, 0)


def ask_overwrite_changed(parent, path) -> bool:
    """The file changed on disk since it was read: overwrite it anyway?"""
    box = QMessageBox(
        QMessageBox.Warning,
        "File changed on disk",
        f"{Path(path).name} was changed by another program since you opened or saved it.",
        QMessageBox.Save | QMessageBox.Cancel,
        parent,
    )
    box.setInformativeText("Overwrite it with this film? (Cancel keeps the file on disk; Save As can keep both.)")
    box.button(QMessageBox.Save).setText("Overwrite")
    box.setDefaultButton(QMessageBox.Cancel)
    return box.exec() == QMessageBox.Save


def ask_recover(parent, text: str) -> str:
    """'recover' | 'discard' | 'later' for an orphaned recovery file."""
    box = QMessageBox(
        QMessageBox.Question,
        "Recover unsaved changes",
        "AOHM did not close properly last time.",
        QMessageBox.NoButton,
        parent,
    )
    box.setInformativeText(f"Recover {text}?")
    rec = box.addButton("Recover", QMessageBox.AcceptRole)
    dis = box.addButton("Discard", QMessageBox.DestructiveRole)
    box.addButton("Not now", QMessageBox.RejectRole)
    box.setDefaultButton(rec)
    box.exec()
    clicked = box.clickedButton()
    return "recover" if clicked is rec else "discard" if clicked is dis else "later"


class AutosaveHook(QObject):
    """Autosave, the disk check and the clean-exit cleanup of one main window."""

    def __init__(self, window, folder=None):
        super().__init__(window)
        self.window = window
        self.autosaver = Autosaver(window.session, folder)
        self.watch = DiskWatch()
        self.watch.taken(window.session.path)
        self._warned = False
        self.timer = QTimer(self)
        self.timer.timeout.connect(self.tick)
        self.set_interval(interval_seconds())
        self._wrap(window)
        window.session.events.path.connect(self._path_changed)
        app = QApplication.instance()
        if app is not None:
            app.aboutToQuit.connect(self.close)
        window.destroyed.connect(lambda *_: self.autosaver.close())

    def set_interval(self, seconds: int) -> None:
        self.timer.stop()
        if seconds > 0:
            self.timer.start(int(seconds * 1000))

    def tick(self) -> None:
        self.autosaver.tick()
        if self.autosaver.last_error and not self._warned:  # said once, tried again every tick
            self._warned = True
            self.window.say(self.autosaver.last_error, "warning")
        elif not self.autosaver.last_error:
            self._warned = False

    def close(self) -> None:
        self.timer.stop()
        self.autosaver.close()

    def _path_changed(self, path) -> None:
        if path is None or self.watch.path is None or Path(path).resolve() != self.watch.path.resolve():
            self.watch.taken(path)

    def _wrap(self, window) -> None:
        """Hook the window's open and save (the menus, drops and the command line go through them)."""
        files = window.files
        opened, saved = files.open_path, files.save

        def open_path(path) -> bool:
            ok = opened(path)
            if ok:
                self.watch.taken(window.session.path)
            return ok

        def save(path) -> bool:
            if self.watch.changed_behind(path) and not ask_overwrite_changed(window, path):
                window.say(
                    f"{Path(path).name} changed on disk and was not overwritten; use Save As to keep both", "warning"
                )
                return False
            ok = saved(path)
            if ok and str(path).lower().endswith(".film"):
                self.watch.taken(path)
                self.autosaver.tick()  # saved: the recovery file goes
            return ok

        files.open_path, files.save = open_path, save


def install(window, folder=None) -> AutosaveHook:
    window.autosave = AutosaveHook(window, folder)
    return window.autosave


def offer_recovery(window, ask: bool = True) -> bool:
    """Offer what a crashed editor left (``ask`` False: take the newest, as ``--recover``).
    True if a film was recovered."""
    hook = getattr(window, "autosave", None)
    folder = hook.autosaver.folder if hook is not None else None
    found = orphans(folder)
    if not found:
        if not ask:
            window.say("nothing to recover: no editor left unsaved changes behind", "warning")
        return False
    for r in found if ask else found[:1]:
        answer = ask_recover(window, r.describe()) if ask else "recover"
        if answer == "later":
            continue
        if answer == "discard":
            discard(r)
            continue
        try:
            film = recover(r)
        except AohmError as e:
            window.say(f"could not recover {r.name}: {e}", "error")
            continue
        cmd = window.push(
            lambda: C.ReplaceFilm(window.session, film, f"recover {r.name}", path=r.original, name=r.name, clean=False),
            quiet=True,
        )
        if cmd is None:
            continue
        window.undo_stack.clear()  # the recovered film is where editing starts
        if hook is not None:
            hook.watch.taken(r.original)
            hook.autosaver.tick()  # our own recovery file holds it before the orphan goes
        discard(r)
        window.say(f"recovered {r.describe()}; save it to keep it", "warning")
        return True
    return False
