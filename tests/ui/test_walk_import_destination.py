"""WALK and Import ask where the frames go: a new film, after the last
frame or at the current frame; one undo step; the views frame the whole film after."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from aohm.ui import dialogs  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def window(open_window):
    return open_window(film=ROOT / "films" / "wave.film")


def test_walk_asks_and_appends_from_the_last_pose_as_one_undo_step(window, monkeypatch):
    s = window.session
    asked = []
    monkeypatch.setattr(
        dialogs, "ask_walk", lambda parent: {"steps": 2, "step_length": 50.0, "step_height": 8.0, "cadence": 100.0}
    )
    monkeypatch.setattr(
        dialogs, "ask_destination", lambda parent, title, what, *a, **k: asked.append(title) or "append"
    )
    before = s.film.copy()
    window.actions["walk"].trigger()
    assert asked == ["WALK"]
    assert len(s.film) > len(before) and np.array_equal(s.film.angles[: len(before)], before.angles)
    assert window.undo_stack.count() == 1 and "after the last frame" in window.undo_stack.text(0)
    window.actions["undo"].trigger()
    assert len(s.film) == len(before)


def test_walk_inserted_at_the_current_frame_keeps_the_frames_after_it(window):
    s = window.session
    s.go_to(3)
    before = s.film.copy()
    cmd = window.film_operations.place_walk("insert", steps=2)
    assert cmd is not None and s.current == 4  # the first new frame, right after the pose it starts from
    assert np.array_equal(s.film.angles[:3], before.angles[:3])
    assert np.array_equal(s.film.angles[-2:], before.angles[-2:])


def test_import_of_a_film_on_the_same_figure_can_be_inserted(window):
    s = window.session
    s.go_to(2)
    walk = ROOT / "films" / "walk.film"
    cmd = window.import_path(walk, "insert")
    from aohm.io.film import load_film

    w = load_film(walk)
    assert cmd is not None and len(s.film) == 5 + len(w)
    assert np.allclose(s.film.angles[1 : 1 + len(w)], w.angles)
    assert "at the current frame" in window.message_bar.last_message[0]


def test_a_capture_on_another_figure_can_only_become_a_new_film(window, monkeypatch, tmp_path):
    from aohm.io.film import load_film
    from aohm.io.registry import save_any

    bvh = tmp_path / "walk.bvh"
    save_any(load_film(ROOT / "films" / "walk.film"), bvh)
    offered = []
    monkeypatch.setattr(
        dialogs,
        "ask_destination",
        lambda parent, title, what, can_join=True, why_not="": offered.append((can_join, why_not)) or "new",
    )
    window.import_path(bvh)
    assert offered and offered[0][0] is False and "another figure" in offered[0][1]
    assert window.session.name == "walk.bvh" and not window.session.modified
