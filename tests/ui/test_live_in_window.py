"""Live animation in the window: after INTER-POL, a key set in the spin box moves the frames on
either side; undo gives the film back to the bit; the timeline shows a joint's own keys."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("PySide6")

from aohm.editor import commands as C  # noqa: E402
from aohm.interp import live  # noqa: E402
from aohm.ui import dialogs  # noqa: E402
from ui.conftest import WAVE  # noqa: E402


def _bits(film):
    return [getattr(film, n).tobytes() for n in ("roots", "angles", "keys", "joint_keys", "baked")]


def test_a_key_set_in_the_spin_box_moves_its_neighbours_and_undo_gives_the_film_back(open_window, monkeypatch):
    w = open_window(film=WAVE)
    monkeypatch.setattr(dialogs, "ask_interpolation", lambda parent, modes: (8, "spline"))
    w.actions["interpolate"].trigger()
    s = w.session
    key = s.film.key_numbers[2]
    s.go_to(key)
    j = s.skeleton.joint_index("RELBOW")
    s.select(j)
    before = s.film.copy()
    editor = w.panel.joint_editor
    editor.spins[0].setValue(float(s.film.angles[key - 1, j, 0]) + 30.0)
    assert s.film.angles[key - 1, j, 0] == pytest.approx(before.angles[key - 1, j, 0] + 30.0)
    # the inbetweens either side follow the key at once
    assert s.film.angles[key - 2, j, 0] != before.angles[key - 2, j, 0]
    assert s.film.angles[key, j, 0] != before.angles[key, j, 0]
    assert live.disagreement(s.film) is None
    w.actions["undo"].trigger()
    assert _bits(s.film) == _bits(before)


def test_the_timeline_marks_a_joint_keyed_on_its_own(open_window):
    w = open_window(film=WAVE)
    s = w.session
    w.push(lambda: C.Interpolate(s, 6), quiet=True)
    inb = int(np.flatnonzero(~s.film.keys)[0]) + 1
    s.go_to(inb)
    s.select(s.skeleton.joint_index("LELBOW"))
    w.actions["key_joint"].trigger()
    assert s.film.joint_key_numbers() == {"LELBOW": [inb]}
    strip = w.timeline.strip
    assert list(strip.joint_keys) == [inb] and list(strip.selected_keys) == [inb]
    s.select(s.skeleton.joint_index("RELBOW"))
    assert list(strip.selected_keys) == [] and list(strip.joint_keys) == [inb]


def test_a_wrist_drag_on_a_key_settles_its_inbetweens_on_release_and_undoes_to_the_bit(open_window):
    w = open_window(film=WAVE)
    s = w.session
    w.push(lambda: C.Interpolate(s, 6), quiet=True)
    w.undo_stack.clear()
    key = s.film.key_numbers[2]
    s.go_to(key)
    before = s.film.copy()
    j = s.skeleton.joint_index("RWRIST")
    start = s.posed().positions[j].copy()
    w.positioning.drag_started(j)
    for step in range(1, 4):
        w.positioning.dragged(j, start + [0.0, -3.0 * step, 4.0 * step])
        # the key follows the mouse at once; its inbetweens wait for the release
        assert not np.array_equal(s.film.angles[key - 1], before.angles[key - 1])
        assert np.array_equal(s.film.angles[key - 2], before.angles[key - 2])
    w.positioning.drag_finished(j, start + [0.0, -9.0, 12.0])
    assert s.film.stale is None and live.disagreement(s.film) is None
    assert not np.array_equal(s.film.angles[key - 2], before.angles[key - 2])
    assert w.undo_stack.count() == 1  # the drag is one undo step
    w.actions["undo"].trigger()
    assert _bits(s.film) == _bits(before)


def test_a_film_whose_inbetweens_contradict_its_keys_is_refused_with_its_line(open_window, tmp_path):
    from aohm.io.film import save_film

    w = open_window(film=WAVE)
    s = w.session
    w.push(lambda: C.Interpolate(s, 4), quiet=True)
    path = tmp_path / "edited.film"
    save_film(s.film, path)
    lines = path.read_text().splitlines()
    at = next(i for i, ln in enumerate(lines) if ln.startswith("I "))
    words = lines[at].split()
    words[2] = str(float(words[2]) + 5.0)  # the root 5 cm higher than its keys give
    lines[at] = " ".join(words)
    path.write_text("\n".join(lines) + "\n")
    before = s.film
    assert not w.open_path(path)
    text = w.message_bar.message_label.toolTip() or w.message_bar.message_label.text()
    assert f"edited.film:{at + 1}" in text and "keys give another pose" in text
    assert s.film is before
