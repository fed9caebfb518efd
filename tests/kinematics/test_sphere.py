"""Spherical geometry pieces, each against dense sampling or hand-worked trigonometry."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.kinematics import sphere
from aohm.model.limits import SphericalPolygon
from aohm.model.rotation import direction


def sampled_roots(f, n=20000):
    """Sign changes of f on a dense grid of [-π, π): their count and locations."""
    a = np.linspace(-np.pi, np.pi, n, endpoint=False) + 1.234e-5  # off the round angles
    v = f(a)
    s = v >= 0
    idx = np.flatnonzero(s != np.roll(s, -1))
    return a[idx]


@settings(max_examples=60, deadline=None)
@given(st.floats(-3, 3), st.floats(-3, 3), st.floats(-4, 4))
def test_solve_cos_sin_roots_satisfy_the_equation_and_match_sampling(A, B, C):
    a1, a2 = sphere.solve_cos_sin(A, B, C)
    r = np.hypot(A, B)
    if r < 1e-3 or abs(abs(C) - r) < 1e-3:  # leave tangents to their own test
        return
    found = [x for x in (a1, a2) if np.isfinite(x)]
    for x in found:
        assert abs(A * np.cos(x) + B * np.sin(x) - C) < 1e-9
    expected = sampled_roots(lambda a: A * np.cos(a) + B * np.sin(a) - C)
    assert len(set(np.round(found, 9))) == len(expected)


def test_solve_cos_sin_tangent_and_degenerate_cases_are_defined():
    a1, a2 = sphere.solve_cos_sin(0.0, 2.0, 2.0)  # 2 sin α = 2: tangent at α = π/2
    assert a1 == pytest.approx(np.pi / 2) and a2 == pytest.approx(np.pi / 2)
    a1, a2 = sphere.solve_cos_sin(0.0, 2.0, 2.0 + 1e-13)  # rounding over the tangent still touches
    assert np.isfinite(a1)
    a1, a2 = sphere.solve_cos_sin(0.0, 0.0, 0.0)  # no circle to meet: NaN, not a warning or error
    assert np.isnan(a1) and np.isnan(a2)
    a1, a2 = sphere.solve_cos_sin(1.0, 0.0, 3.0)
    assert np.isnan(a1) and np.isnan(a2)


STAR = tuple((100.0 if k % 2 == 0 else 45.0, -157.5 + 45 * k) for k in range(8))  # non-convex, over ±180°


@pytest.mark.parametrize(
    "vertices",
    [
        STAR,
        (
            (81, -5.2),
            (77, -43.8),
            (93.3, -90),
            (109.4, -129.6),
            (131.7, -148.7),
            (114.1, 178.6),
            (93.9, 159),
            (66.3, 90),
            (77.1, 34.9),
        ),
    ],
)
def test_fast_polygon_test_agrees_with_the_model_polygon(vertices):
    poly = SphericalPolygon(vertices)
    rng = np.random.default_rng(3)
    p = rng.normal(size=(20000, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    far = poly.boundary_distance(p) > 1e-7
    fast = sphere.PolygonTest(poly.units).contains(p)
    assert np.array_equal(fast[far], poly.contains_directions(p[far]))
    assert sphere.PolygonTest(poly.units).contains_list(p[:3000].tolist()) == fast[:3000].tolist()
    assert sphere.PolygonTest(poly.units).contains(np.array([[0, 0, 1.0]]))[0]


def interval_sets():
    iv = st.tuples(st.floats(-np.pi, np.pi - 1e-3), st.floats(0.01, 3.0)).map(lambda t: (t[0], t[0] + t[1]))
    return st.lists(iv, min_size=0, max_size=4)


GRID = np.linspace(-np.pi, np.pi, 7201)[:-1] + 1e-5


def member(ivs, x):
    return sphere.interval_contains(ivs, x)


def away_from_ends(ivs_list, x, tol=1e-4):
    ok = np.ones(x.shape, bool)
    for ivs in ivs_list:
        for s, e in ivs:
            ok &= (sphere.circular_distance(x, s) > tol) & (sphere.circular_distance(x, e) > tol)
    return ok


@settings(max_examples=60, deadline=None)
@given(interval_sets(), interval_sets())
def test_interval_set_operations_match_membership_on_a_grid(a, b):
    comp = sphere.complement_intervals(a)
    norm = sphere.normalize_intervals(a)
    m = away_from_ends([a, b], GRID)
    ma = member(a, GRID)
    assert np.array_equal(member(comp, GRID)[m], (~ma)[m])
    assert np.array_equal(member(norm, GRID)[m], ma[m])
    for s, e in comp + norm:  # canonical form
        assert -np.pi <= s < np.pi and s <= e <= s + 2 * np.pi


def test_intervals_across_the_wrap():
    ivs = sphere.normalize_intervals([(3.0, 3.5)])  # crosses +π
    assert ivs == [(pytest.approx(3.0), pytest.approx(3.5))]
    assert member(ivs, np.array([-2.9]))[0] and not member(ivs, np.array([2.9]))[0]
    both = sphere.normalize_intervals([(3.0, 3.5), (-2.9, -2.0)])
    # [3.0, 3.5] reaches -2.78 past the wrap, overlapping [-2.9, -2.0]: one interval 3.0 .. -2.0 + 2π
    assert both == [(pytest.approx(3.0), pytest.approx(2 * np.pi - 2.0))]
    assert sphere.complement_intervals([(-np.pi, np.pi)]) == []
    assert sphere.complement_intervals([]) == [(-np.pi, np.pi)]


def test_largest_interval_and_its_middle_wrap():
    ivs = [(-1.0, -0.5), (3.0, 3.0 + 1.2)]
    assert sphere.largest_interval(ivs) == (3.0, 4.2)
    assert sphere.interval_middle((3.0, 4.2)) == pytest.approx(3.6 - 2 * np.pi)
    assert sphere.largest_interval([]) is None


@pytest.mark.parametrize(
    "vertices", [STAR, ((20, 0), (50, -45), (80, -90), (50, -135), (30, 180), (45, 135), (70, 90), (40, 45))]
)
def test_polygon_test_on_the_vertices_meridians_is_the_models(vertices):
    """Points on a meridian through a vertex, inside and beyond it: the arrays and the floats
    paths give the model's answer (its half-open sectors count the crossing at the vertex once)."""
    poly = SphericalPolygon(vertices)
    theta = np.radians(np.linspace(1.0, 170.0, 60))
    pts = np.concatenate([direction(theta, np.radians(phi)) for _, phi in vertices])
    far = poly.boundary_distance(pts) > 1e-7
    model = poly.contains_directions(pts, tol=0.0)
    test = sphere.PolygonTest(poly.units)
    assert np.array_equal(test.contains(pts), model)
    assert test.contains_list(pts.tolist()) == model.tolist()
    assert np.array_equal(model[far], poly.contains_directions(pts[far]))  # away from the band, as the model
