"""Pins in the window: the shortcut pins the selected foot; a pelvis drag leaves pinned feet."""

from __future__ import annotations

import numpy as np

from aohm.editor.pin_commands import joint_place
from aohm.editor.session import Session
from tests.editor.test_pin_commands import standing


def test_drag_the_pelvis_with_both_feet_pinned_the_feet_stay(open_window, skeleton):
    s = Session(standing(skeleton))
    w = open_window(session=s)
    s.go_to(5)
    for foot in ("LANKLE", "RANKLE"):
        s.select(foot)
        w.actions["pin"].trigger()  # the shortcut's action
    assert [p.joint for p in s.film.pins] == ["LANKLE", "RANKLE"]
    assert w.canvas.scene.pin_marks is not None  # the views mark them
    feet = {f: np.array([joint_place(s.film, f, k) for k in range(1, 10)]) for f in ("LANKLE", "RANKLE")}
    steps = w.undo_stack.index()
    root = s.skeleton.index[s.skeleton.names[0]]
    start = s.film.roots[4].copy()
    w.positioning.drag_started(root)
    for k in range(1, 6):  # the pelvis dragged down and forward
        w.positioning.dragged(root, start + [0.0, -3.0 * k, 1.0 * k])
        for f in feet:
            assert np.linalg.norm(joint_place(s.film, f, 5) - feet[f][4]) < 0.01
    w.positioning.drag_finished(root, start + [0.0, -15.0, 5.0])
    assert np.linalg.norm(s.film.roots[4] - start - [0, -15, 5]) < 1e-6
    assert all((p.first, p.last) == (5, 9) for p in s.film.pins)  # from the key on show to the next
    for f, was in feet.items():  # over the pins' frames
        now = np.array([joint_place(s.film, f, k) for k in range(5, 10)])
        assert np.linalg.norm(now - was[4:], axis=1).max() < 0.01
    assert w.undo_stack.index() == steps + 1  # the drag is one step
    w.undo_stack.undo()
    assert np.array_equal(s.film.roots[4], start)


def test_pinning_with_nothing_selected_says_so(open_window, skeleton):
    s = Session(standing(skeleton))
    w = open_window(session=s)
    s.select(None)
    w.actions["pin"].trigger()
    assert s.film.pins is None


def test_the_inbetweeners_contacts_are_shown_and_one_is_released_and_held_again(open_window, skeleton):
    from aohm.interp import live
    from aohm.interp.pins import automatic_contacts
    from aohm.motion.walk import walk

    film = walk(skeleton, steps=2)
    film.baked[:] = False
    live.evaluate(film)
    s = Session(film)
    w = open_window(session=s)
    a, b, name, end = automatic_contacts(film)[1]
    s.go_to(a + 1)
    assert any(row == 1 and (x, y) == (a, b) for x, y, _, row in w.timeline.strip.bars)  # on the timeline
    assert w.canvas.scene.pin_marks is not None  # and in the views
    s.select(s.skeleton.names[end])
    w.actions["release_contact"].trigger()
    assert s.film.pins[0].release and (s.film.pins[0].first, s.film.pins[0].last) == (a, b)
    assert any(row == 0 and (x, y) == (a, b) for x, y, _, row in w.timeline.strip.bars)
    w.undo_stack.undo()
    assert s.film.pins is None
    assert np.array_equal(s.film.angles, film.angles)
