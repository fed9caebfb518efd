"""The curve editor's and the dope sheet's key edits: a tangent type and keys moved, scaled or
copied in time, each one undo step after which the film's frames agree with its keys."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.editor.commands import History
from aohm.editor.key_edits import RetimeSelectedKeys, SetEase, SetTangent
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.interp import live
from aohm.model.film import Film
from aohm.model.gaps import TANGENTS


def film_with_keys(skeleton, seed):
    """Whole keys at random frames and a few joints' own keys between them (WAIST twist and
    RELBOW flexion inside their limits), evaluated."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(14, 40))
    keys = np.zeros(n, bool)
    keys[rng.choice(n, int(rng.integers(2, 6)), replace=False)] = True
    angles = np.zeros((n, len(skeleton), 3))
    angles[:, 0, 2] = rng.uniform(-30, 30, n)
    elbow = skeleton.index["RELBOW"]
    angles[:, elbow, 0] = rng.uniform(10, 100, n)
    film = Film(skeleton, rng.uniform(-50, 50, (n, 3)), angles, keys, baked=np.zeros(n, bool))
    for f in rng.choice(np.flatnonzero(~keys), min(3, int((~keys).sum())), replace=False):
        film.joint_keys[f, elbow] = True
    return live.evaluate(film)


def snapshot(film):
    return {k: v.copy() for k, v in film._columns().items()}


def same(film, snap):
    return all(np.array_equal(getattr(film, k), v) for k, v in snap.items())


def chosen_keys(film, rng):
    whole = [(f + 1, None) for f in np.flatnonzero(film.keys)]
    own = [(int(f) + 1, int(j)) for f, j in zip(*np.nonzero(film.joint_keys))]
    pool = whole + own
    pick = rng.choice(len(pool), int(rng.integers(1, len(pool) + 1)), replace=False)
    return [pool[i] for i in sorted(pick)]


def value_of(film, frame, joint):
    """What a key carries: a whole key its pose, a joint's key that joint's angles."""
    f = frame - 1
    return (film.roots[f].copy(), film.angles[f].copy()) if joint is None else film.angles[f, joint].copy()


def assert_keys_at(film, before, keys, landed):
    for (f, j), (t, _) in zip(keys, landed):
        if j is None:
            assert film.keys[t - 1]
            r, a = value_of(before, f, None)
            assert np.array_equal(film.roots[t - 1], r) and np.array_equal(film.angles[t - 1], a)
        else:
            assert film.keys[t - 1] or film.joint_keys[t - 1, j]
            assert np.array_equal(film.angles[t - 1, j], value_of(before, f, j))


@settings(max_examples=50, deadline=None)
@given(st.integers(0, 10_000), st.integers(-8, 8), st.booleans())
def test_moving_or_copying_keys_takes_their_values_and_undo_puts_everything_back(skeleton, seed, delta, copy):
    film = film_with_keys(skeleton, seed)
    s = Session(film)
    rng = np.random.default_rng(seed)
    keys = chosen_keys(s.film, rng)
    before = s.film.copy()
    snap = snapshot(s.film)
    try:
        cmd = RetimeSelectedKeys(s, keys, delta, copy=copy)
    except AohmError:
        return  # before frame 1, two whole keys on one frame, or nowhere to go: refused
    h = History()
    h.push(cmd)
    out = s.film
    # a key moved onto another selected key's frame is overwritten by it: compare the last
    landed = cmd.landed()
    keys = [(f + 1, j) for f, j in cmd.keys]  # in the order the command took them
    last = {}
    for k, t in zip(keys, landed):
        last[t] = k
    kept = [(k, t) for t, k in last.items()]
    assert_keys_at(out, before, [k for k, _ in kept], [t for _, t in kept])
    if copy:  # the originals stay, where no copy landed on them
        hit = set(last)
        for f, j in keys:
            if (f, j) not in hit and j is None and not any(t[0] == f for t in hit):
                assert out.keys[f - 1]
    assert live.disagreement(out) is None
    h.undo()
    assert same(s.film, snap)
    h.redo()
    assert live.disagreement(s.film) is None


def test_scaling_whole_keys_about_the_first_doubles_their_spacing(skeleton):
    angles = np.zeros((11, len(skeleton), 3))
    angles[:, 0, 2] = np.linspace(-20, 20, 11)
    keys = np.zeros(11, bool)
    keys[[0, 5, 10]] = True
    film = live.evaluate(Film(skeleton, np.zeros((11, 3)), angles, keys, baked=np.zeros(11, bool)))
    s = Session(film)
    h = History()
    h.push(RetimeSelectedKeys(s, [(1, None), (6, None), (11, None)], pivot=1, factor=2.0))
    assert s.film.key_numbers == [1, 11, 21] and len(s.film) == 21
    assert s.film.angles[20, 0, 2] == 20.0 and s.film.angles[10, 0, 2] == 0.0
    assert live.disagreement(s.film) is None
    h.undo()
    assert s.film.key_numbers == [1, 6, 11] and len(s.film) == 11


def test_two_whole_keys_on_one_frame_are_refused(skeleton):
    film = film_with_keys(skeleton, 1)
    s = Session(film)
    whole = [(f, None) for f in s.film.key_numbers[:2]]
    with pytest.raises(AohmError, match="one frame"):
        RetimeSelectedKeys(s, whole, pivot=whole[0][0], factor=0.01)
    with pytest.raises(AohmError, match="before frame 1"):
        RetimeSelectedKeys(s, whole, -len(s.film))


def test_a_tangent_is_one_undo_step_and_the_film_settles(skeleton):
    film = film_with_keys(skeleton, 2)
    s = Session(film)
    k = s.film.key_numbers[0]
    snap = snapshot(s.film)
    h = History()
    h.push(SetTangent(s, [k], "stepped"))
    assert TANGENTS[s.film.tangent[k - 1]] == "stepped"
    assert live.disagreement(s.film) is None
    nxt = s.film.key_numbers[1]  # the body holds (only the elbow has keys of its own)
    assert np.array_equal(s.film.roots[k - 1 : nxt - 1], np.repeat(s.film.roots[k - 1][None], nxt - k, 0))
    h.undo()
    assert same(s.film, snap)
    with pytest.raises(AohmError, match="unknown tangent"):
        SetTangent(s, [k], "bendy")
    plain = next(f for f in range(1, len(s.film) + 1) if not s.film.keys[f - 1] and not s.film.joint_keys[f - 1].any())
    with pytest.raises(AohmError, match="not a key-frame"):
        SetTangent(s, [plain], "flat")


def test_ease_of_a_gap_is_one_undo_step(skeleton):
    film = film_with_keys(skeleton, 4)
    s = Session(film)
    k = s.film.key_numbers[0]
    h = History()
    h.push(SetEase(s, k, 0.3, 0.2))
    assert s.film.ease[k - 1].tolist() == [0.3, 0.2] and live.disagreement(s.film) is None
    h.undo()
    assert s.film.ease[k - 1].tolist() == [0.0, 0.0]
    with pytest.raises(AohmError, match="fractions"):
        SetEase(s, k, 0.8, 0.5)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000), st.floats(0.3, 3.0))
def test_scaling_whole_keys_puts_each_at_the_pivot_plus_its_scaled_distance(skeleton, seed, factor):
    """Frame → pivot + round((frame − pivot) · factor), each key's pose with it; undo puts every
    column back."""
    film = film_with_keys(skeleton, seed)
    film.joint_keys[:] = False
    film = live.evaluate(film)
    s = Session(film)
    rng = np.random.default_rng(seed)
    whole = s.film.key_numbers
    pivot = int(rng.choice(whole))
    snap = snapshot(s.film)
    before = s.film.copy()
    try:
        cmd = RetimeSelectedKeys(s, [(f, None) for f in whole], pivot=pivot, factor=factor)
    except AohmError:
        return  # two keys on one frame, or one before frame 1: refused
    h = History()
    h.push(cmd)
    want = [pivot + int(np.rint((f - pivot) * factor)) for f in whole]
    assert s.film.key_numbers == sorted(want)
    for f, t in zip(whole, want):
        assert np.array_equal(s.film.angles[t - 1], before.angles[f - 1])
        assert np.array_equal(s.film.roots[t - 1], before.roots[f - 1])
    assert live.disagreement(s.film) is None
    h.undo()
    assert same(s.film, snap)
