"""The editor's autosave and recovery: the interval comes from QSettings (default
60 s), a modified film is autosaved, a crashed (kill -9) editor's changes are offered at the next
start and taken by ``aohm gui --recover``, and a film another program changed on disk is not
overwritten without asking."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QSettings  # noqa: E402

from aohm.editor import commands as C  # noqa: E402
from aohm.editor.autosave import orphans, read_recovery  # noqa: E402
from aohm.editor.session import Session  # noqa: E402
from aohm.io.film import load_film, save_film  # noqa: E402
from aohm.ui import autosave  # noqa: E402
from aohm.ui.main_window import MainWindow  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
WAVE = ROOT / "films" / "wave.film"


@pytest.fixture(autouse=True)
def own_places(tmp_path, monkeypatch):
    """Settings and recovery files of these tests stay in tmp_path."""
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    QSettings.setPath(QSettings.NativeFormat, QSettings.UserScope, str(tmp_path / "config"))
    yield
    QSettings.setPath(
        QSettings.NativeFormat,
        QSettings.UserScope,
        str(Path(os.environ.get("XDG_CONFIG_HOME", Path.home() / ".config"))),
    )


def _window(qtbot, path=None):
    w = MainWindow(Session())
    qtbot.addWidget(w, before_close_func=lambda w: w.session.mark_saved())
    if path is not None:
        assert w.open_path(path)
    return w


@pytest.fixture
def film_path(tmp_path):
    p = tmp_path / "wave.film"
    save_film(load_film(WAVE), p)
    return p


def test_the_interval_is_a_setting_of_60_seconds_by_default(qtbot):
    w = _window(qtbot)
    assert w.autosave.timer.isActive() and w.autosave.timer.interval() == 60_000
    autosave.settings().setValue(autosave.INTERVAL_KEY, 5)
    assert _window(qtbot).autosave.timer.interval() == 5_000
    autosave.settings().setValue(autosave.INTERVAL_KEY, 0)
    assert not _window(qtbot).autosave.timer.isActive()


def test_a_crashed_editors_changes_are_recovered(qtbot, film_path):
    w = _window(qtbot, film_path)
    w.push(lambda: C.TranslateBody(w.session, by=(7, 0, 0)))
    w.autosave.tick()
    recovery = w.autosave.autosaver.path
    assert read_recovery(recovery).original == film_path
    w.autosave.autosaver._drop_lock()  # what a kill -9 does: the lock goes, the file stays
    again = _window(qtbot)
    assert autosave.offer_recovery(again, ask=False)
    assert again.session.modified and again.session.path == film_path
    assert np.array_equal(again.session.film.roots, w.session.film.roots)
    assert not recovery.exists() and orphans() == []
    again.autosave.close()
    assert not any(p.suffix == ".film" for p in again.autosave.autosaver.folder.iterdir())


def test_the_start_up_question_can_discard_or_wait(qtbot, film_path, monkeypatch):
    w = _window(qtbot, film_path)
    w.push(lambda: C.TranslateBody(w.session, by=(7, 0, 0)))
    w.autosave.tick()
    w.autosave.autosaver._drop_lock()
    monkeypatch.setattr(autosave, "ask_recover", lambda parent, text: "later")
    assert not autosave.offer_recovery(_window(qtbot)) and len(orphans()) == 1
    monkeypatch.setattr(autosave, "ask_recover", lambda parent, text: "discard")
    assert not autosave.offer_recovery(_window(qtbot)) and orphans() == []


def test_a_film_changed_on_disk_is_not_overwritten_without_asking(qtbot, film_path, monkeypatch):
    w = _window(qtbot, film_path)
    w.push(lambda: C.TranslateBody(w.session, by=(7, 0, 0)))
    theirs = film_path.read_text().replace("fps 25", "fps 30")
    film_path.write_text(theirs)  # another program saves the film
    asked = []
    monkeypatch.setattr(autosave, "ask_overwrite_changed", lambda parent, path: asked.append(path) or False)
    assert not w.files.save_film()
    assert asked == [film_path] and film_path.read_text() == theirs and w.session.modified
    monkeypatch.setattr(autosave, "ask_overwrite_changed", lambda parent, path: True)
    assert w.files.save_film() and not w.session.modified
    assert load_film(film_path).roots[0, 0] == w.session.film.roots[0, 0]
    monkeypatch.setattr(autosave, "ask_overwrite_changed", lambda parent, path: pytest.fail("asked again"))
    w.push(lambda: C.TranslateBody(w.session, by=(1, 0, 0)))
    assert w.files.save_film()  # our own save is no change 'behind our back'


EDITOR = """
import sys
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication
from aohm.editor import commands as C
from aohm.ui.app import make_window
app = QApplication(sys.argv[:1])
w = make_window(sys.argv[1])
w.autosave.set_interval(1)
w.push(lambda: C.TranslateBody(w.session, by=(11, 0, 0)))
def told():
    if w.autosave.autosaver.path.exists():
        print("autosaved", flush=True)
    else:
        QTimer.singleShot(50, told)
QTimer.singleShot(50, told)
app.exec()
"""


def _env(tmp_path):
    return {
        **os.environ,
        "PYTHONPATH": os.pathsep.join(sys.path),
        "XDG_STATE_HOME": str(tmp_path / "state"),
        "XDG_CONFIG_HOME": str(tmp_path / "config"),
    }


@pytest.mark.parametrize("run", range(2))
def test_kill_9_then_aohm_gui_recover(tmp_path, film_path, run):
    """A real editor process autosaves, is killed with SIGKILL, and the next start recovers it."""
    env = _env(tmp_path)
    proc = subprocess.Popen([sys.executable, "-c", EDITOR, str(film_path)], stdout=subprocess.PIPE, text=True, env=env)
    try:
        assert proc.stdout.readline().strip() == "autosaved"
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(60)
    folder = tmp_path / "state" / "aohm" / "recovery"
    found = orphans(folder)
    assert len(found) == 1 and found[0].original == film_path
    assert load_film(found[0].path).roots[0, 0] == load_film(film_path).roots[0, 0] + 11
    shot = tmp_path / "recovered.png"
    done = subprocess.run(
        [sys.executable, "-m", "aohm", "gui", "--recover", "--screenshot", str(shot), "--quit-after", "1500"],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert shot.exists() and orphans(folder) == []
    assert not any(p.suffix == ".film" for p in folder.iterdir())  # the clean exit removed its own


def test_recover_with_a_film_is_refused(tmp_path, film_path):
    done = subprocess.run(
        [sys.executable, "-m", "aohm", "gui", str(film_path), "--recover"],
        env=_env(tmp_path),
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 2 and "--recover" in done.stderr


def test_recover_with_nothing_to_recover_says_so(tmp_path):
    done = subprocess.run(
        [sys.executable, "-m", "aohm", "gui", "--recover"],
        env=_env(tmp_path),
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 2 and "nothing to recover" in done.stderr
