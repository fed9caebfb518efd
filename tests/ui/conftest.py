"""Shared fixtures of the window tests: the editor window shown on the test's X server."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

WAVE = Path(__file__).resolve().parents[2] / "films" / "wave.film"


@pytest.fixture
def open_window(qtbot):
    """Make, show and return a MainWindow: ``open_window(session=None, film=None, size=None,
    clear_undo=True)`` — ``film`` is opened (and the undo history cleared after it), ``size`` is
    (width, height). Closing at the end of the test asks nothing (the session is marked saved)."""
    from aohm.editor.session import Session
    from aohm.ui.main_window import MainWindow

    def make(session=None, film=None, size=None, clear_undo=True):
        w = MainWindow(session if session is not None else Session())
        qtbot.addWidget(w, before_close_func=lambda w: w.session.mark_saved())
        if size is not None:
            w.resize(*size)
        w.show()
        qtbot.waitExposed(w)
        if film is not None:
            assert w.open_path(film)
            if clear_undo:
                w.undo_stack.clear()
        return w

    return make


@pytest.fixture(autouse=True)
def own_settings(tmp_path, monkeypatch):
    """The editor's QSettings (the folder last saved to, INTER-POL's last answer, autosave) stay
    in the test's tmp_path: no test reads what another, or the animator, left there."""
    from PySide6.QtCore import QSettings

    QSettings.setPath(QSettings.NativeFormat, QSettings.UserScope, str(tmp_path / "settings"))
    yield
    QSettings.setPath(
        QSettings.NativeFormat,
        QSettings.UserScope,
        str(Path(os.environ.get("XDG_CONFIG_HOME", Path.home() / ".config"))),
    )


def put_film(window, frames, keys):
    """A film of ``frames`` frames keyed at ``keys`` (1-based), random roots, put in ``window``
    as one undo step and the history cleared."""
    import numpy as np

    from aohm.editor import commands as C
    from aohm.model.film import Film

    sk = window.session.skeleton
    k = np.zeros(frames, bool)
    k[np.asarray(keys) - 1] = True
    rng = np.random.default_rng(frames)
    film = Film(sk, rng.uniform(-20, 20, (frames, 3)), np.zeros((frames, len(sk), 3)), k)
    window.push(lambda: C.ReplaceFilm(window.session, film, "test film"))
    window.undo_stack.clear()
    return film
