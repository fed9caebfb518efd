"""Autosave and recovery, Qt-free: the recovery file is written atomically while
the film has unsaved changes, removed once it is saved or the editor closes, and offered only
when its editor is gone (a kill -9 drops the lock)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from aohm import DATA_DIR
from aohm.editor import commands as C
from aohm.editor.autosave import Autosaver, discard, orphans, read_recovery, recover
from aohm.editor.disk_watch import DiskWatch
from aohm.editor.session import Session
from aohm.io.film import load_film, save_film

WAVE = DATA_DIR.parent / "films" / "wave.film"


@pytest.fixture
def session(tmp_path):
    film_path = tmp_path / "wave.film"
    save_film(load_film(WAVE), film_path)
    return Session(load_film(film_path), path=film_path)


def test_a_modified_film_is_autosaved_and_saving_removes_it(session, tmp_path):
    saver = Autosaver(session, tmp_path / "recovery")
    assert not saver.tick() and not saver.path.exists()  # nothing unsaved: nothing written
    C.History().push(C.TranslateBody(session, by=(5, 0, 0)))
    assert saver.tick() and saver.path.exists()
    assert not saver.tick()  # unchanged since: not rewritten
    film = load_film(saver.path)
    assert np.array_equal(film.roots, session.film.roots) and np.array_equal(film.angles, session.film.angles)
    info = read_recovery(saver.path)
    assert info.original == session.path and info.name == "wave.film" and info.frames == len(session.film)
    assert orphans(saver.folder) == []  # its editor is alive
    session.save()
    saver.tick()
    assert not saver.path.exists()
    saver.close()
    assert list(saver.folder.iterdir()) == []


def test_a_clean_exit_removes_the_recovery_file(session, tmp_path):
    saver = Autosaver(session, tmp_path / "recovery")
    C.History().push(C.TranslateBody(session, by=(5, 0, 0)))
    saver.tick()
    saver.close()
    assert list(saver.folder.iterdir()) == [] and orphans(saver.folder) == []


KILLED_EDITOR = """
import sys, time
from aohm.editor import commands as C
from aohm.editor.autosave import Autosaver
from aohm.editor.session import Session
from aohm.io.film import load_film
session = Session(load_film(sys.argv[1]), path=sys.argv[1])
saver = Autosaver(session, sys.argv[2])
h = C.History()
for k in range(10**6):
    h.push(C.TranslateBody(session, by=(1, 0, 0)))
    saver.tick()
    if k == 3:
        print("autosaving", flush=True)
"""


@pytest.mark.parametrize("run", range(3))
def test_after_kill_9_the_recovery_file_is_whole_and_offered(session, tmp_path, run):
    """Killed in the middle of autosaving over and over: the file left is a whole film."""
    folder = tmp_path / "recovery"
    proc = subprocess.Popen(
        [sys.executable, "-c", KILLED_EDITOR, str(session.path), str(folder)],
        stdout=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)},
    )
    try:
        assert proc.stdout.readline().strip() == "autosaving"
        time.sleep(0.05 * run)  # a different moment of the save loop each run
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(30)
    found = orphans(folder)
    assert len(found) == 1 and found[0].original == session.path
    film = recover(found[0])
    assert film.roots[0, 0] >= session.film.roots[0, 0] + 4  # at least the edits before the print
    discard(found[0])
    assert orphans(folder) == [] and not any(p.suffix == ".film" for p in folder.iterdir())


def test_the_disk_watch_notices_another_program_saving(session, tmp_path):
    watch = DiskWatch()
    watch.taken(session.path)
    assert not watch.changed_behind(session.path)
    assert not watch.changed_behind(tmp_path / "elsewhere.film")
    session.path.write_text(session.path.read_text() + "# edited elsewhere\n")
    assert watch.changed_behind(session.path)
    watch.taken(session.path)  # read or written again by us
    assert not watch.changed_behind(session.path)
    os.replace(session.path, tmp_path / "moved.film")
    assert watch.changed_behind(session.path)  # gone: also a change
