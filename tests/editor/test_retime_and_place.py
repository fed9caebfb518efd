"""Retiming keys on the timeline and placing WALK's or an import's frames: one undo step, the keys' poses kept, the frames outside the re-timed gaps untouched."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.editor.commands import History, PlaceFilm, RetimeKeys
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.model.film import Film


def film_with_keys(skeleton, key_numbers, n):
    rng = np.random.default_rng(len(key_numbers) * 100 + n)
    roots = rng.uniform(-50, 50, (n, 3))
    angles = np.zeros((n, len(skeleton), 3))
    angles[:, 0, 2] = rng.uniform(-30, 30, n)  # WAIST twist: inside its limits
    keys = np.zeros(n, bool)
    keys[np.asarray(key_numbers) - 1] = True
    return Film(skeleton, roots, angles, keys)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 100))
def test_moving_one_key_keeps_every_key_pose_and_the_frames_outside_its_gaps(skeleton, seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(12, 40))
    key_numbers = sorted(set(rng.choice(np.arange(1, n + 1), int(rng.integers(2, 6)), replace=False).tolist()))
    film = film_with_keys(skeleton, key_numbers, n)
    s = Session(film)
    which = int(rng.integers(0, len(key_numbers)))
    k = key_numbers[which]
    delta = int(rng.integers(-6, 7)) or 1
    try:
        cmd = RetimeKeys(s, [k], delta)
    except AohmError:
        return  # no room to move: refused, nothing changed
    h = History()
    before = s.film.copy()
    h.push(cmd)
    out = s.film
    new_numbers = [x + cmd.delta if x == k else x for x in key_numbers]
    assert out.key_numbers == new_numbers
    for old, new in zip(key_numbers, new_numbers):  # every key's pose where it went
        assert np.array_equal(out.roots[new - 1], before.roots[old - 1])
        assert np.array_equal(out.angles[new - 1], before.angles[old - 1])
    prev = key_numbers[which - 1] if which > 0 else None
    nxt = key_numbers[which + 1] if which + 1 < len(key_numbers) else None
    if prev is not None:  # frames up to the previous key untouched
        assert np.array_equal(out.roots[:prev], before.roots[:prev])
    if nxt is not None:  # from the next key on: the same frames
        assert np.array_equal(out.roots[nxt - 1 :], before.roots[nxt - 1 :])
        assert len(out) == len(before)
    else:
        assert len(out) == len(before) + (cmd.delta if prev is not None or cmd.delta > 0 else max(cmd.delta, -(k - 1)))
    h.undo()
    assert np.array_equal(s.film.roots, before.roots) and np.array_equal(s.film.keys, before.keys)


def test_a_run_of_keys_moves_together_and_cannot_pass_a_neighbour(skeleton):
    film = film_with_keys(skeleton, [1, 10, 14, 30], 30)
    s = Session(film)
    cmd = RetimeKeys(s, [10, 14], 100)  # stops one frame short of key 30
    assert cmd.delta == 15
    History().push(cmd)
    assert s.film.key_numbers == [1, 25, 29, 30] and len(s.film) == 30
    with pytest.raises(AohmError):
        RetimeKeys(Session(film_with_keys(skeleton, [1, 2], 5)), [2], -1)  # no room
    with pytest.raises(AohmError):
        RetimeKeys(s, [1, 29], 1)  # not consecutive keys


def test_place_appends_or_inserts_frames_and_refuses_another_figure(skeleton, arm_skeleton):
    base = film_with_keys(skeleton, [1, 5], 5)
    extra = film_with_keys(skeleton, [1, 3], 3)
    s = Session(base.copy())
    h = History()
    h.push(PlaceFilm(s, extra, "append", "walk", skip_first=True))
    assert len(s.film) == 7 and np.array_equal(s.film.roots[5:], extra.roots[1:]) and s.current == 6
    h.undo()
    s.go_to(3)
    h.push(PlaceFilm(s, extra, "insert", "walk"))
    assert len(s.film) == 8 and np.array_equal(s.film.roots[2:5], extra.roots)
    assert np.array_equal(s.film.roots[5:], base.roots[2:]) and s.current == 3
    h.push(PlaceFilm(s, extra, "new", "walk"))
    assert len(s.film) == 3 and s.path is None
    h.undo()
    assert len(s.film) == 8
    other = Film(arm_skeleton, np.zeros((2, 3)), np.zeros((2, len(arm_skeleton), 3)))
    with pytest.raises(AohmError, match="another figure"):
        PlaceFilm(s, other, "append", "import")
