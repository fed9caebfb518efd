"""The key plan of key reduction (aohm.interp.reduce_plan): the fewest keys under the stand-in
curve, checked against an independent evaluation of that curve (Bézier form, de Casteljau) and,
for short paths, against every smaller set of keys."""

from __future__ import annotations

from itertools import combinations

import numpy as np
from hypothesis import given, settings, strategies as st

from aohm.interp.reduce_plan import StandIn


def bezier_misses(points: np.ndarray, i: int, j: int) -> np.ndarray:
    """(j − i − 1, P): the distance of each point of each frame between i and j from the
    stand-in curve, written as a Bézier curve with control points a third along the Catmull-Rom
    tangents from the frames a gap length before and after (mirrored at the ends)."""
    f, length = len(points), j - i
    p0, p1 = points[i], points[j]
    before = points[i - length] if i - length >= 0 else 2 * p0 - p1
    after = points[j + length] if j + length < f else 2 * p1 - p0
    c = [p0, p0 + (p1 - before) / 6, p1 - (after - p0) / 6, p1]
    out = []
    for s in range(1, length):
        u = s / length
        a = [(1 - u) * c[k] + u * c[k + 1] for k in range(3)]
        b = [(1 - u) * a[k] + u * a[k + 1] for k in range(2)]
        on = (1 - u) * b[0] + u * b[1]
        out.append(np.linalg.norm(on - points[i + s], axis=-1))
    return np.array(out).reshape(max(length - 1, 0), points.shape[1])


def fits(points, keys, allowance) -> bool:
    """Every frame's every point within its allowance of the curve of its gap."""
    at = np.flatnonzero(keys)
    allow = np.broadcast_to(np.asarray(allowance, float), points.shape[:2])
    return all(np.all(bezier_misses(points, i, j) <= allow[i + 1 : j] + 1e-9) for i, j in zip(at[:-1], at[1:]))


def wiggly_paths(seed: int, frames: int, points: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(frames)[:, None, None]
    waves = rng.uniform(0.2, 1.5, (1, points, 3))
    return 10 * np.sin(waves * t + rng.uniform(0, 6, (1, points, 3))) + rng.normal(0, 0.3, (frames, points, 3))


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000), st.integers(3, 11), st.integers(1, 3), st.sampled_from([0.3, 1.0, 3.0]))
def test_the_plan_fits_every_gap_and_no_fewer_keys_would(seed, frames, n_points, tolerance):
    points = wiggly_paths(seed, frames, n_points)
    keys = StandIn(points, tolerance).plan(tolerance)
    assert keys[0] and keys[-1]
    assert fits(points, keys, tolerance)
    interior = range(1, frames - 1)
    for fewer in range(int(keys.sum()) - 2):
        for chosen in combinations(interior, fewer):
            trial = np.zeros(frames, bool)
            trial[[0, frames - 1, *chosen]] = True
            assert not fits(points, trial, tolerance), f"{trial.nonzero()[0]} fits with fewer keys"


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.integers(12, 60), st.integers(1, 4))
def test_a_per_point_allowance_is_kept_and_the_misses_agree_with_the_bezier_form(seed, frames, n_points):
    points = wiggly_paths(seed, frames, n_points)
    rng = np.random.default_rng(seed)
    allowance = rng.uniform(0.2, 2.0, (frames, n_points))
    stand_in = StandIn(points, 2.0)
    keys = stand_in.plan(allowance)
    assert keys[0] and keys[-1] and fits(points, keys, allowance)
    at = np.flatnonzero(keys)
    np.testing.assert_allclose(
        stand_in.misses(at[:-1], at[1:]),
        [bezier_misses(points, i, j).max(axis=0, initial=0.0) for i, j in zip(at[:-1], at[1:])],
        atol=1e-9,
    )


def test_a_straight_even_path_needs_only_its_two_ends():
    points = np.linspace([0.0, 0, 0], [50.0, 20, -10], 40)[:, None, :]
    assert np.flatnonzero(StandIn(points, 0.01).plan(0.01)).tolist() == [0, 39]
