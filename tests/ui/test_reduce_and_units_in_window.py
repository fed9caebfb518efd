"""Film → Reduce keys and the unit question of Import BVH."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from aohm.editor.commands import ReplaceFilm  # noqa: E402
from aohm.interp import inbetween  # noqa: E402
from aohm.io.bvh_export import save_bvh  # noqa: E402
from aohm.io.units import scaled_film  # noqa: E402
from aohm.kinematics.fk import forward  # noqa: E402
from aohm.model.film import Film  # noqa: E402
from aohm.ui import dialogs  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def window(open_window):
    return open_window(film=ROOT / "films" / "wave.film")


def points(film):
    p = forward(film.skeleton, film.roots, film.angles)
    return np.concatenate([p.positions, p.effectors], axis=1)


def test_reduce_keys_thins_a_dense_film_within_the_tolerance_as_one_undo_step(window, monkeypatch):
    s = window.session
    dense, _ = inbetween(s.film, 6)  # the wave, every frame made a key
    dense = Film(dense.skeleton, dense.roots, dense.angles, fps=dense.fps, figure=dense.figure)
    window.push(lambda: ReplaceFilm(s, dense, "dense"), quiet=True)
    window.undo_stack.clear()
    asked = []
    monkeypatch.setattr(dialogs, "ask_float", lambda parent, title, *a, **k: asked.append(title) or 0.5)
    window.actions["reduce_keys"].trigger()
    assert asked == ["Reduce keys"]
    film = s.film
    assert len(film) == len(dense) and film.keys.sum() < len(dense)
    again, _ = inbetween(film, None)
    assert np.linalg.norm(points(again) - points(dense), axis=-1).max() <= 0.5 + 1e-9
    assert "kept" in window.message_bar.last_message[0] and "worst error" in window.message_bar.last_message[0]
    window.undo_stack.undo()
    assert s.film.keys.all()


def test_a_capture_in_inches_asks_its_unit_and_comes_in_in_centimetres(window, monkeypatch, tmp_path):
    s = window.session
    inches = scaled_film(s.film, 1 / 2.54)
    path = tmp_path / "inches.bvh"
    save_bvh(inches, path)
    offered = []
    monkeypatch.setattr(dialogs, "ask_units", lambda parent, name, why, guess, units: offered.append(guess) or guess)
    monkeypatch.setattr(dialogs, "ask_destination", lambda *a, **k: "new")
    window.import_path(path)
    assert offered == ["in"]
    assert s.skeleton.height == pytest.approx(inches.skeleton.height * 2.54, rel=1e-6)
    assert "inches" in window.message_bar.last_message[0]
    # cancelling the unit question imports nothing
    before = s.film
    monkeypatch.setattr(dialogs, "ask_units", lambda *a: None)
    assert window.import_path(path) is None and s.film is before


def test_a_capture_in_inches_opened_as_it_is_says_what_it_looks_like(window, monkeypatch, tmp_path):
    path = tmp_path / "inches.bvh"
    save_bvh(scaled_film(window.session.film, 1 / 2.54), path)
    monkeypatch.setattr(dialogs, "ask_units", lambda *a: pytest.fail("Open asked for the unit"))
    assert window.open_path(path)
    text, level = window.message_bar.last_message[:2]
    assert text.startswith("inches.bvh looks like inches") and "Import BVH" in text and level == "warning"
    cm = tmp_path / "cm.bvh"
    save_bvh(scaled_film(window.session.film, 2.54), cm)
    assert window.open_path(cm)
    assert "Import BVH" not in window.message_bar.last_message[0]


def test_a_capture_in_centimetres_is_not_asked_about(window, monkeypatch, tmp_path):
    path = tmp_path / "cm.bvh"
    save_bvh(window.session.film, path)
    monkeypatch.setattr(dialogs, "ask_units", lambda *a: pytest.fail("asked for the unit of a cm capture"))
    monkeypatch.setattr(dialogs, "ask_destination", lambda *a, **k: "new")
    assert window.import_path(path)


def test_spread_last_edit_layers_a_pose_edit_over_the_selection_as_one_undo_step(window, monkeypatch):
    from aohm.motion.layer import falloff_weights

    s = window.session
    n = 30
    dense = Film(
        s.skeleton,
        np.broadcast_to(s.skeleton.rest_root(), (n, 3)),
        np.broadcast_to(s.skeleton.rest_state, (n, len(s.skeleton), 3)),
    )
    window.push(lambda: ReplaceFilm(s, dense, "dense"), quiet=True)
    s.go_to(12)
    j = s.skeleton.joint_index("RELBOW")
    assert window.rotate(j, 0, float(s.pose.angles[j, 0]) + 30.0) is not None
    window.timeline.strip.set_selection(10, 15)
    monkeypatch.setattr(dialogs, "ask_int", lambda *a, **k: 4)
    before_steps = window.undo_stack.index()
    window.actions["spread_edit"].trigger()
    assert window.undo_stack.index() == before_steps + 1
    delta = s.film.angles[:, j, 0] - dense.angles[:, j, 0]
    np.testing.assert_allclose(delta, 30.0 * falloff_weights(n, 10, 15, 4), atol=1e-9)
    assert s.current == 12
    window.undo_stack.undo()  # back to the one-frame edit
    delta = s.film.angles[:, j, 0] - dense.angles[:, j, 0]
    assert np.count_nonzero(delta) == 1 and delta[11] == pytest.approx(30.0)
