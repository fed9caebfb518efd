"""Per-key tangent types in the inbetweener: a stepped key holds its values until the next key,
a linear one's gap is thesis eq. 5, a flat one stops the curve at the key, a free one is the
Kochanek–Bartels tangent unclamped, and a film of "auto" keys is evaluated exactly as before."""

import numpy as np
from hypothesis import given, settings, strategies as st

from aohm.interp import live
from aohm.interp.pipeline import inbetween, interpolate_states
from aohm.interp.timing import layout
from aohm.model.film import Film
from aohm.model.gaps import TANGENTS, Inbetweening

from tests.interp.helpers import in_limit_states

STAGE1 = Inbetweening(stage2=False)


def keyed_film(skeleton, seed, tangents=None):
    """A live film of 3–5 random in-limit keys, 0–7 inbetweens apart, stage 2 off."""
    rng = np.random.default_rng(seed)
    k = int(rng.integers(3, 6))
    counts = rng.integers(0, 8, k - 1)
    states = in_limit_states(skeleton, rng, k, spread=50.0)
    roots = rng.uniform(-40, 40, (k, 3)) + [0, 100, 0]
    at = np.concatenate([[0], np.cumsum(counts + 1)])
    n = int(at[-1]) + 1
    angles = np.repeat(states[:1], n, 0)
    r = np.repeat(roots[:1], n, 0)
    angles[at], r[at] = states, roots
    keys = np.zeros(n, bool)
    keys[at] = True
    film = Film(skeleton, r, angles, keys, baked=np.zeros(n, bool), inbetweening=STAGE1)
    if tangents is not None:
        film.tangent[at] = [TANGENTS.index(t) for t in tangents(rng, k)]
    return live.evaluate(film), at


def random_types(rng, k):
    return [TANGENTS[int(i)] for i in rng.integers(0, len(TANGENTS), k)]


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000))
def test_a_stepped_key_holds_every_value_until_the_next_key(skeleton, seed):
    film, at = keyed_film(skeleton, seed, random_types)
    for a, b in zip(at[:-1], at[1:]):
        if TANGENTS[film.tangent[a]] == "stepped":
            assert np.array_equal(film.angles[a:b], np.repeat(film.angles[a][None], b - a, 0))
            assert np.array_equal(film.roots[a:b], np.repeat(film.roots[a][None], b - a, 0))


def _angle_gap(x, y):
    return np.abs((x - y + 180.0) % 360.0 - 180.0)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000))
def test_a_linear_key_gives_eq_5_in_the_gap_it_starts(skeleton, seed):
    """Stage 1 against eq. 5 worked by hand: the k-th of n inbetweens is
    initial + k (final − initial) / (n + 1), for every θ φ ψ and the root."""
    film, at = keyed_film(skeleton, seed, random_types)
    keys = film.take(at)
    counts = np.diff(at) - 1
    timing = layout(counts, len(skeleton))
    roots, angles = interpolate_states(keys, timing, "spline", timing.u, 0.0, 0.0, 0.0, True, tangent=keys.tangent)
    for g, (a, b) in enumerate(zip(at[:-1], at[1:])):
        if TANGENTS[keys.tangent[g]] != "linear":
            continue
        n = b - a - 1
        k = np.arange(1, n + 1)[:, None]
        want_r = film.roots[a] + k * (film.roots[b] - film.roots[a]) / (n + 1)
        want_a = film.angles[a] + k[:, :, None] * (film.angles[b] - film.angles[a]) / (n + 1)
        assert np.allclose(roots[a + 1 : b], want_r, atol=1e-9)
        assert _angle_gap(angles[a + 1 : b], want_a).max(initial=0.0) < 1e-7


def test_a_linear_key_in_a_live_film_is_eq_5_on_the_body_and_the_waist(skeleton):
    film, at = keyed_film(skeleton, 7, lambda rng, k: ["linear"] * k)
    a, b = at[0], at[1]
    n = b - a - 1
    for i in range(1, n + 1):
        want = film.roots[a] + i * (film.roots[b] - film.roots[a]) / (n + 1)
        assert np.allclose(film.roots[a + i], want, atol=1e-9)
        w = film.angles[a, 0, 2] + i * (film.angles[b, 0, 2] - film.angles[a, 0, 2]) / (n + 1)
        assert abs(film.angles[a + i, 0, 2] - w) < 1e-7


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000))
def test_flat_keys_give_the_cubic_with_zero_tangents(skeleton, seed):
    """Every key flat: the body's path in each gap is x0 + (x1 − x0)(3u² − 2u³), the Hermite
    segment (eqs. 10–13) with x'(0) = x'(1) = 0."""
    film, at = keyed_film(skeleton, seed, lambda rng, k: ["flat"] * k)
    for a, b in zip(at[:-1], at[1:]):
        u = (np.arange(a + 1, b) - a)[:, None] / (b - a)
        want = film.roots[a] + (film.roots[b] - film.roots[a]) * (3 * u**2 - 2 * u**3)
        assert np.allclose(film.roots[a + 1 : b], want, atol=1e-9)


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 10_000))
def test_free_keys_are_the_unclamped_spline_and_auto_keys_are_as_before(skeleton, seed):
    free, at = keyed_film(skeleton, seed, lambda rng, k: ["free"] * k)
    auto, _ = keyed_film(skeleton, seed, lambda rng, k: ["auto"] * k)
    keys = free.take(at)
    counts = np.diff(at) - 1
    unclamped, _ = inbetween(keys, counts, "spline", stage2=False, clamp=False)
    clamped, _ = inbetween(keys, counts, "spline", stage2=False, clamp=True)
    assert np.array_equal(free.roots, unclamped.roots) and np.array_equal(free.angles, unclamped.angles)
    assert np.array_equal(auto.roots, clamped.roots) and np.array_equal(auto.angles, clamped.angles)


def test_a_changed_tangent_settles_and_the_film_agrees_with_its_keys(skeleton):
    film, at = keyed_film(skeleton, 3)
    film.tangent[at[1]] = TANGENTS.index("stepped")
    film.mark(int(at[1]))
    live.settle(film)
    assert live.disagreement(film) is None
    assert np.array_equal(film.roots[at[1] : at[2]], np.repeat(film.roots[at[1]][None], at[2] - at[1], 0))
