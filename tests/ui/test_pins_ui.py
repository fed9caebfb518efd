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
        w.actions["pin"].trigger()                               # the shortcut's action
    assert [p.joint for p in s.film.pins] == ["LANKLE", "RANKLE"]
    assert w.canvas.scene.pin_marks is not None                  # the views mark them
    feet = {f: np.array([joint_place(s.film, f, k) for k in range(1, 10)]) for f in ("LANKLE", "RANKLE")}
    steps = w.undo_stack.index()
    root = s.skeleton.index[s.skeleton.names[0]]
    start = s.film.roots[4].copy()
    w.positioning.drag_started(root)
    for k in range(1, 6):                                        # the pelvis dragged down and forward
        w.positioning.dragged(root, start + [0.0, -3.0 * k, 1.0 * k])
        for f in feet:
            assert np.linalg.norm(joint_place(s.film, f, 5) - feet[f][4]) < 0.01
    w.positioning.drag_finished(root, start + [0.0, -15.0, 5.0])
    assert np.linalg.norm(s.film.roots[4] - start - [0, -15, 5]) < 1e-6
    assert all((p.first, p.last) == (5, 9) for p in s.film.pins)   # from the key on show to the next
    for f, was in feet.items():                                  # over the pins' frames
        now = np.array([joint_place(s.film, f, k) for k in range(5, 10)])
        assert np.linalg.norm(now - was[4:], axis=1).max() < 0.01
    assert w.undo_stack.index() == steps + 1                     # the drag is one step
    w.undo_stack.undo()
    assert np.array_equal(s.film.roots[4], start)


def test_pinning_with_nothing_selected_says_so(open_window, skeleton):
    s = Session(standing(skeleton))
    w = open_window(session=s)
    s.select(None)
    w.actions["pin"].trigger()
    assert s.film.pins is None
