"""Flight in the window: Film → Gap in the air marks the gap at the current frame (its
inbetweens then follow gravity), FLY and FLY keeping keys make the film's flights ballistic;
each is one undo step, and a frame outside the keys' gaps is said, not an error."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aohm.interp import live
from aohm.interp.balance import film_com

JUMP = Path(__file__).resolve().parents[2] / "films" / "jump.film"


def _fall(film, a, b):
    y = film_com(film)[a : b + 1, 1]
    return np.diff(y, 2).mean() * film.fps**2


def test_a_gap_in_the_air_is_marked_evaluated_and_undone(open_window):
    w = open_window(film=JUMP)
    s = w.session
    s.go_to(20)  # inside the first gap in the air (keys 17-23)
    before = s.film.copy()
    w.actions["flight"].trigger()
    assert not s.film.flight[16] and s.film.flight[22]
    assert live.disagreement(s.film) is None  # its frames evaluated again, on the spline now
    assert not np.allclose(s.film.roots[17:22], before.roots[17:22])
    assert "on the ground" in w.message_bar.last_message[0]
    w.actions["undo"].trigger()  # one undo step puts the mark and the frames back
    np.testing.assert_array_equal(s.film.flight, before.flight)
    np.testing.assert_array_equal(s.film.roots, before.roots)
    w.actions["redo"].trigger()
    w.actions["flight"].trigger()  # and toggled again, it is in the air again
    assert s.film.flight[16]
    np.testing.assert_allclose(s.film.roots, before.roots, atol=1e-9)
    s.go_to(45)  # the last key: no gap starts there
    w.actions["flight"].trigger()
    text, level = w.message_bar.last_message
    assert level == "warning" and "not in a gap" in text


def test_fly_keeping_keys_retimes_a_raised_flight_in_one_undo_step(open_window):
    w = open_window(film=JUMP)
    s = w.session
    from aohm.editor import commands as C

    s.go_to(23)  # the key in the air, 20 cm higher
    w.push(lambda: C.TranslateBody(s, by=(0.0, 20.0, 0.0)), quiet=True)
    w.undo_stack.clear()
    assert abs(_fall(s.film, 16, 28) + 981.0) > 98.0  # off gravity: the key disagrees
    frames = len(s.film)
    w.actions["fly_keep"].trigger()
    assert "is now" in w.message_bar.last_message[0]
    assert len(s.film) > frames  # a higher jump is longer in the air
    kf = np.flatnonzero(s.film.keys)
    a, b = int(kf[2]), int(kf[4])
    assert abs(_fall(s.film, a, b) + 981.0) <= 98.0
    assert w.undo_stack.count() == 1
    w.actions["undo"].trigger()
    assert len(s.film) == frames
    w.actions["fly"].trigger()  # the other way: the key moves down
    assert "was moved 20 cm" in w.message_bar.last_message[0]
    assert len(s.film) == frames
