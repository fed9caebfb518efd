"""Undoable pin edits; a dragged pelvis leaves the pinned feet where they are."""

from __future__ import annotations

import numpy as np

from aohm.editor.commands import History, TranslateBody, new_gesture
from aohm.editor.pin_commands import AddPin, RemovePin, joint_place, toggle_pin
from aohm.editor.session import Session
from aohm.interp import live
from aohm.model.film import Film
from aohm.model.pose import Pose


def standing(skeleton, n=9):
    """A still stand, keys at 1, 5 and 9 (the feet on the floor)."""
    pose = Pose.initial(skeleton)
    film = Film(
        skeleton, np.repeat(pose.root[None], n, 0), np.repeat(pose.angles[None], n, 0), np.isin(np.arange(n), [0, 4, 8])
    )
    film.baked[:] = False
    return live.evaluate(film)


def test_dragging_the_pelvis_with_both_feet_pinned_leaves_the_feet(skeleton):
    s = Session(standing(skeleton))
    h = History()
    for foot in ("LANKLE", "RANKLE"):
        h.push(AddPin(s, foot, 1, 9))
    feet = {f: np.array([joint_place(s.film, f, k) for k in range(1, 10)]) for f in ("LANKLE", "RANKLE")}
    s.go_to(5)
    g = new_gesture("drag")
    s.begin_gesture()
    for _ in range(6):
        h.push(TranslateBody(s, by=(1.0, -2.5, 0.5), gesture=g))
        for f in feet:  # at every step of the drag
            assert np.linalg.norm(joint_place(s.film, f, 5) - feet[f][4]) < 0.01
    s.settle()
    assert np.linalg.norm(s.film.roots[4] - s.film.roots[0] - [6, -15, 3]) < 1e-9
    for f, was in feet.items():
        now = np.array([joint_place(s.film, f, k) for k in range(1, 10)])
        assert np.linalg.norm(now - was, axis=1).max() < 0.01
    assert live.disagreement(s.film) is None


def test_a_pin_and_its_release_are_undone_to_the_bit(skeleton):
    s = Session(standing(skeleton))
    h = History()
    plain = s.film.angles.copy()
    h.push(AddPin(s, "RWRIST", 2, 8, at=joint_place(s.film, "RWRIST", 2) + [10, 15, 20], blend=1))
    assert s.film.pins and not np.array_equal(s.film.angles, plain)
    pinned = s.film.angles.copy()
    h.push(RemovePin(s, s.film.pins[0]))
    assert s.film.pins is None
    h.undo()
    assert np.array_equal(s.film.angles, pinned) and len(s.film.pins) == 1
    h.undo()
    assert s.film.pins is None and np.array_equal(s.film.angles, plain)


def test_the_shortcut_pins_to_the_next_key_then_releases(skeleton):
    s = Session(standing(skeleton))
    h = History()
    s.go_to(6)
    h.push(toggle_pin(s, "LWRIST"))
    [pin] = s.film.pins
    assert (pin.first, pin.last) == (5, 9)
    assert np.linalg.norm(pin.point - joint_place(s.film, "LWRIST", 6)) < 1e-9
    h.push(toggle_pin(s, "LWRIST"))
    assert s.film.pins is None


def test_frames_inserted_and_deleted_move_the_pins_and_the_film_agrees(skeleton):
    from aohm.editor.commands import DeleteFrames, InsertFrame
    from aohm.interp.pins import misses

    s = Session(standing(skeleton))
    h = History()
    h.push(AddPin(s, "RWRIST", 5, 9, at=joint_place(s.film, "RWRIST", 5) + [5, 10, 10]))
    s.go_to(2)
    h.push(InsertFrame(s, 2))
    [pin] = s.film.pins
    assert (pin.first, pin.last) == (6, 10)
    assert s.film.stale is None and live.disagreement(s.film) is None and not misses(s.film)
    h.push(DeleteFrames(s, 1, 2))
    [pin] = s.film.pins
    assert (pin.first, pin.last) == (4, 8)
    assert s.film.stale is None and live.disagreement(s.film) is None and not misses(s.film)
    h.undo()
    h.undo()
    assert (s.film.pins[0].first, s.film.pins[0].last) == (5, 9)
