"""The GUI monkey test: a seeded stream of random clicks, drags, wheel turns, keys,
menu actions and dialog answers on the real window. No exception may reach the event loop or
be swallowed as an 'internal error' (a logging handler and an excepthook fail the test), and
the session's invariants hold at the end: every number finite, every state inside its joint
limits, the pose the frame on show, and undoing every step gives back the film it began with.

Short by default (150 actions on seeds 1 and 2); ``pytest --fuzz`` runs 3000 actions on 5 seeds.
"""

from __future__ import annotations

import logging
import random
import shutil
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QPoint, QPointF, Qt, QTimer  # noqa: E402
from PySide6.QtGui import QAction, QWheelEvent  # noqa: E402
from PySide6.QtWidgets import QAbstractButton, QApplication, QComboBox, QSlider, QWidget  # noqa: E402

from aohm.editor.session import Session  # noqa: E402
from aohm.io.film import load_film  # noqa: E402
from aohm.model.pose import limit_mask  # noqa: E402
from aohm.ui import autosave, dialogs, playblast  # noqa: E402
from aohm.ui.main_window import MainWindow  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
SKIP_ACTIONS = {"QUIT", "Export images or video…", "Load raster film…"}  # closes the window; renders every frame
KEYS = [
    Qt.Key_Left,
    Qt.Key_Right,
    Qt.Key_Up,
    Qt.Key_Down,
    Qt.Key_Home,
    Qt.Key_End,
    Qt.Key_Space,
    Qt.Key_Tab,
    Qt.Key_Escape,
    Qt.Key_Delete,
    Qt.Key_Return,
    Qt.Key_PageUp,
    Qt.Key_PageDown,
    Qt.Key_0,
    Qt.Key_1,
    Qt.Key_5,
    Qt.Key_Minus,
    Qt.Key_Plus,
    Qt.Key_A,
    Qt.Key_C,
    Qt.Key_F,
    Qt.Key_K,
    Qt.Key_P,
    Qt.Key_Q,
    Qt.Key_S,
    Qt.Key_V,
    Qt.Key_Z,
    Qt.Key_Y,
]
MODIFIERS = [Qt.NoModifier, Qt.NoModifier, Qt.ShiftModifier, Qt.ControlModifier]


class Errors(logging.Handler):
    def __init__(self):
        super().__init__(logging.ERROR)
        self.records: list[str] = []

    def emit(self, record):
        self.records.append(self.format(record))


def _answers(rng: random.Random, folder: Path, monkeypatch):
    """Every dialog answered at random (or cancelled), never left open."""
    films = [
        folder / "wave.film",
        folder / "walk.film",
        ROOT / "tests" / "io" / "data" / "bvh" / "branching.bvh",
        ROOT / "tests" / "io" / "data" / "bvh" / "bad_nan.bvh",
        folder / "missing.film",
        ROOT / "data" / "joint.file",
    ]
    maybe = lambda value: None if rng.random() < 0.2 else value  # noqa: E731
    monkeypatch.setattr(dialogs, "ask_int", lambda p, t, l, v, lo, hi: maybe(rng.randint(lo, min(hi, lo + 40))))
    monkeypatch.setattr(
        dialogs, "ask_float", lambda p, t, l, v, lo, hi, decimals=1: maybe(rng.choice([lo, hi, v, rng.uniform(lo, hi)]))
    )
    monkeypatch.setattr(dialogs, "ask_item", lambda p, t, l, items: maybe(rng.choice(items)) if items else None)
    monkeypatch.setattr(dialogs, "ask_figure", lambda p, this: maybe(rng.choice(["this", "default"])))
    monkeypatch.setattr(
        dialogs, "ask_command", lambda p, t, l, commands: maybe(rng.choice(commands)[0]) if commands else None
    )
    monkeypatch.setattr(dialogs, "ask_text", lambda p, t, l, text="": maybe(rng.choice(["MINE", "x y", "", "A-1"])))
    monkeypatch.setattr(
        dialogs,
        "ask_two_frames",
        lambda p, t, a, b, first, second, *args, **kw: maybe((rng.randint(0, 12), rng.randint(0, 12))),
    )
    monkeypatch.setattr(
        dialogs, "ask_interpolation", lambda p, modes: maybe((rng.choice([None, 0, 1, 3]), rng.choice(modes)))
    )
    monkeypatch.setattr(dialogs, "show_text", lambda *a, **k: None)
    monkeypatch.setattr(dialogs, "ask_walk", lambda p: maybe({"steps": rng.randint(1, 3)}))
    monkeypatch.setattr(dialogs, "ask_open_path", lambda *a, **k: maybe(str(rng.choice(films))))
    monkeypatch.setattr(
        dialogs,
        "ask_save_path",
        lambda *a, **k: maybe(str(folder / rng.choice(["out.film", "out.bvh", "wave.film", "sub/none.film"]))),
    )
    monkeypatch.setattr(dialogs, "confirm", lambda *a: rng.random() < 0.5)
    monkeypatch.setattr(dialogs, "ask_save_changes", lambda p, name: rng.choice(["save", "discard", "cancel"]))
    monkeypatch.setattr(
        dialogs,
        "ask_position",
        lambda p, joints, joint, start: maybe(
            (rng.choice(joints), [float(x) + rng.uniform(-30, 30) for x in start], "closest")
        ),
    )
    monkeypatch.setattr(
        playblast,
        "ask",
        lambda w, path: maybe(
            replace(playblast.offered(w, str(folder / rng.choice(["blast.png", "blast", "sub/none.png"]))), last=1)
        ),
    )
    monkeypatch.setattr(autosave, "ask_overwrite_changed", lambda p, path: rng.random() < 0.5)
    monkeypatch.setattr(autosave, "ask_recover", lambda p, text: rng.choice(["recover", "discard", "later"]))


def _close_any_modal():
    """The safety net: a dialog nobody answered (or a popup menu) is closed, not waited on."""
    for w in (QApplication.activeModalWidget(), QApplication.activePopupWidget()):
        if w is not None:
            w.close()


def _visible(window, kind):
    return [w for w in window.findChildren(kind) if w.isVisible() and w.isEnabled() and w.width() > 2]


def _act(rng, window, qtbot):
    roll = rng.random()
    canvas = window.canvas
    if roll < 0.25:  # menus are rebuilt (the user commands), so the actions are looked up each time
        actions = [a for a in window.findChildren(QAction) if a.text() and a.text() not in SKIP_ACTIONS]
        a = rng.choice(actions)
        if a.isEnabled():
            a.trigger()
        return "action"
    if roll < 0.45:  # a drag on the views: joints, IK goals, the 3-D cursor
        start = QPoint(rng.randrange(canvas.width()), rng.randrange(canvas.height()))
        qtbot.mousePress(canvas, rng.choice([Qt.LeftButton, Qt.LeftButton, Qt.RightButton]), pos=start)
        for _ in range(rng.randint(1, 4)):
            start += QPoint(rng.randint(-60, 60), rng.randint(-60, 60))
            qtbot.mouseMove(canvas, start)
        qtbot.mouseRelease(canvas, Qt.LeftButton, pos=start)
        return "drag"
    if roll < 0.65:  # a click on any visible control
        widgets = _visible(window, QAbstractButton) + _visible(window, QSlider) + _visible(window, QComboBox)
        w = rng.choice(widgets or [window])
        qtbot.mouseClick(
            w, Qt.LeftButton, pos=QPoint(rng.randrange(max(w.width(), 1)), rng.randrange(max(w.height(), 1)))
        )
        return "click"
    if roll < 0.85:
        target = rng.choice(_visible(window, QWidget) or [window])
        qtbot.keyClick(target, rng.choice(KEYS), rng.choice(MODIFIERS))
        return "key"
    if roll < 0.92:
        pos = QPointF(rng.randrange(canvas.width()), rng.randrange(canvas.height()))
        ev = QWheelEvent(
            pos,
            canvas.mapToGlobal(pos),
            QPoint(),
            QPoint(0, rng.choice([-240, -120, 120, 240])),
            Qt.NoButton,
            Qt.NoModifier,
            Qt.NoScrollPhase,
            False,
        )
        QApplication.sendEvent(canvas, ev)
        return "wheel"
    if roll < 0.95:  # an autosave tick, as the timer would give one every minute
        window.autosave.tick()
        return "autosave"
    (window.undo_stack.undo if rng.random() < 0.6 else window.undo_stack.redo)()
    return "undo/redo"


def _check_session(window, start_film):
    s = window.session
    recovery = window.autosave.autosaver.path
    if recovery.exists():  # what a crash now would leave is a whole film: the film being edited
        kept = load_film(recovery)
        if s.revision == window.autosave.autosaver._written_revision:
            assert np.array_equal(kept.angles, s.film.angles) and np.array_equal(kept.roots, s.film.roots)
    film = s.film
    assert np.isfinite(film.roots).all() and np.isfinite(film.angles).all()
    assert np.isfinite(s.pose.root).all() and np.isfinite(s.pose.angles).all()
    if len(film):
        assert limit_mask(film.skeleton, film.angles).all()
    if s.current is not None:
        shown = film.load_frame(s.current)
        assert np.array_equal(shown.root, s.pose.root) and np.array_equal(shown.angles, s.pose.angles)
    if window.undo_stack.undoLimit() == 0:
        window.undo_stack.setIndex(0)
        back = window.session.film
        assert np.array_equal(back.roots, start_film.roots) and np.array_equal(back.angles, start_film.angles)
        assert np.array_equal(back.keys, start_film.keys)


SEEDS = {"short": (1, 2), "long": (1, 2, 3, 4, 5)}
ACTIONS = {"short": 150, "long": 3000}
DONE = {"actions": 0}


@pytest.mark.parametrize("seed", SEEDS["long"])
def test_monkey(qtbot, tmp_path, monkeypatch, request, seed):
    run = "long" if request.config.getoption("--fuzz") else "short"
    if seed not in SEEDS[run]:
        pytest.skip("a --fuzz seed")
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    for name in ("wave.film", "walk.film"):
        shutil.copy(ROOT / "films" / name, tmp_path / name)
    rng = random.Random(seed)
    _answers(rng, tmp_path, monkeypatch)
    errors = Errors()
    logging.getLogger("aohm").addHandler(errors)
    hooked: list = []
    monkeypatch.setattr(sys, "excepthook", lambda *exc: hooked.append(exc))
    net = QTimer()
    net.timeout.connect(_close_any_modal)
    net.start(30)
    window = MainWindow(Session())
    qtbot.addWidget(window, before_close_func=lambda w: w.session.mark_saved())
    try:
        window.show()
        qtbot.waitExposed(window)
        assert window.open_path(tmp_path / "wave.film")
        window.undo_stack.clear()
        start_film = window.session.film.copy()
        done: dict[str, int] = {}
        for _ in range(ACTIONS[run]):
            kind = _act(rng, window, qtbot)
            done[kind] = done.get(kind, 0) + 1
            QApplication.processEvents()
            assert not hooked, f"an exception reached the event loop: {hooked[0][1]!r}"
            assert not errors.records, errors.records[0]
        window.timeline.set_playing(False)
        DONE["actions"] += sum(done.values())
        print(f"monkey seed {seed}: {sum(done.values())} actions {done}")
        _check_session(window, start_film)
    finally:
        net.stop()
        logging.getLogger("aohm").removeHandler(errors)
