"""Spherical geometry pieces, each against dense sampling or hand-worked trigonometry."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.kinematics import sphere
from aohm.model.limits import SphericalPolygon
from aohm.model.rotation import direction

angle = st.floats(-np.pi, np.pi, allow_nan=False)
unit = st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)).filter(
    lambda v: 0.2 < np.linalg.norm(v) <= 1).map(lambda v: np.array(v) / np.linalg.norm(v))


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


@settings(max_examples=40, deadline=None)
@given(unit, unit, st.floats(0.05, np.pi - 0.05))
def test_small_circle_meets_great_circle_where_the_dot_product_vanishes(axis, normal, beta):
    e1, e2 = sphere.circle_basis(axis, [0.3, -0.5, 0.8])
    a1, a2 = sphere.circle_meets_great_circle(axis, e1, e2, beta, normal)
    found = [x for x in (a1, a2) if np.isfinite(x)]
    for x in found:
        p = sphere.circle_points(axis, e1, e2, beta, np.array([x]))[0]
        assert abs(np.linalg.norm(p) - 1) < 1e-12
        assert abs(p @ normal) < 1e-9
    f = lambda a: sphere.circle_points(axis, e1, e2, beta, a) @ normal
    if np.min(np.abs(f(np.linspace(-np.pi, np.pi, 4000)))) > 1e-3 or len(found) == 2:
        assert len(set(np.round(found, 9))) == len(sampled_roots(f))


@settings(max_examples=40, deadline=None)
@given(unit, unit, st.floats(0.05, 3.0), st.floats(0.05, 3.0))
def test_small_circle_meets_small_circle_at_the_right_angular_radius(axis, axis2, beta, radius2):
    e1, e2 = sphere.circle_basis(axis, [0.0, 0.0, 1.0])
    a1, a2 = sphere.circle_meets_small_circle(axis, e1, e2, beta, axis2, radius2)
    for x in (a1, a2):
        if np.isfinite(x):
            p = sphere.circle_points(axis, e1, e2, beta, np.array([x]))[0]
            assert np.arccos(np.clip(p @ axis2, -1, 1)) == pytest.approx(radius2, abs=1e-6)
            assert np.arccos(np.clip(p @ axis, -1, 1)) == pytest.approx(beta, abs=1e-6)


def test_circle_meets_arc_keeps_only_points_between_the_ends():
    axis = np.array([0.0, 0.0, 1.0])
    e1, e2 = sphere.circle_basis(axis, [1.0, 0.0, 0.0])
    beta = np.radians(60)
    # a meridian arc from θ = 30° to θ = 90° at φ = 40° crosses the 60° circle once, at α = 40°
    a, b = direction(np.radians(30), np.radians(40)), direction(np.radians(90), np.radians(40))
    got = sphere.circle_meets_arc(axis, e1, e2, beta, a, b)
    assert got == pytest.approx([np.radians(40)])
    # the same great circle's other crossing (φ = 220°) is not on this arc
    a2, b2 = direction(np.radians(10), np.radians(40)), direction(np.radians(50), np.radians(40))
    assert sphere.circle_meets_arc(axis, e1, e2, beta, a2, b2).size == 0


def test_circle_meets_arc_degenerate_cases():
    axis = np.array([0.0, 0.0, 1.0])
    e1, e2 = sphere.circle_basis(axis, [1.0, 0.0, 0.0])
    beta = np.radians(60)
    # an arc end exactly on the circle counts
    a, b = direction(np.radians(60), np.radians(10)), direction(np.radians(80), np.radians(10))
    assert sphere.circle_meets_arc(axis, e1, e2, beta, a, b) == pytest.approx([np.radians(10)])
    # an arc starting at the pole (a vertex at the pole) is defined
    got = sphere.circle_meets_arc(axis, e1, e2, beta, axis, direction(np.radians(90), np.radians(-30)))
    assert got == pytest.approx([np.radians(-30)])
    # zero-length arcs: on the circle one angle, off it none, never NaN
    p = direction(np.radians(60), np.radians(100))
    assert sphere.circle_meets_arc(axis, e1, e2, beta, p, p) == pytest.approx([np.radians(100)])
    q = direction(np.radians(20), np.radians(100))
    assert sphere.circle_meets_arc(axis, e1, e2, beta, q, q).size == 0
    # a tangent arc (the circle of latitude 60° touched by a great circle) gives one angle
    n = direction(np.radians(30), np.radians(0))  # great circle ⟂ n is tangent to θ = 60° at φ = 180°
    t = direction(np.radians(60), np.pi)
    side = np.cross(n, t)
    a3, b3 = t * np.cos(0.3) + side * np.sin(0.3), t * np.cos(0.3) - side * np.sin(0.3)
    got = sphere.circle_meets_arc(axis, e1, e2, beta, a3, b3)
    assert got.size >= 1 and np.all(np.isfinite(got))
    assert np.allclose(sphere.circular_distance(got, np.pi), 0, atol=1e-6)


STAR = tuple((100.0 if k % 2 == 0 else 45.0, -157.5 + 45 * k) for k in range(8))  # non-convex, over ±180°


@pytest.mark.parametrize("vertices", [
    STAR,
    ((81, -5.2), (77, -43.8), (93.3, -90), (109.4, -129.6), (131.7, -148.7), (114.1, 178.6), (93.9, 159),
     (66.3, 90), (77.1, 34.9)),
])
def test_fast_polygon_test_agrees_with_the_model_polygon(vertices):
    poly = SphericalPolygon(vertices)
    rng = np.random.default_rng(3)
    p = rng.normal(size=(20000, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    far = poly.boundary_distance(p) > 1e-7
    fast = sphere.PolygonTest(poly.units).contains(p)
    assert np.array_equal(fast[far], poly.contains_directions(p[far]))
    assert sphere.PolygonTest(poly.units).contains_list(p[:3000].tolist()) == fast[:3000].tolist()
    assert sphere.point_in_polygon(np.array([0, 0, 1.0]), poly.units)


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
    inter = sphere.intersect_intervals(a, b)
    union = sphere.union_intervals(a, b)
    comp = sphere.complement_intervals(a)
    norm = sphere.normalize_intervals(a)
    m = away_from_ends([a, b], GRID)
    ma, mb = member(a, GRID), member(b, GRID)
    assert np.array_equal(member(inter, GRID)[m], (ma & mb)[m])
    assert np.array_equal(member(union, GRID)[m], (ma | mb)[m])
    assert np.array_equal(member(comp, GRID)[m], (~ma)[m])
    assert np.array_equal(member(norm, GRID)[m], ma[m])
    for s, e in inter + union + comp + norm:  # canonical form
        assert -np.pi <= s < np.pi and s <= e <= s + 2 * np.pi


def test_intervals_across_the_wrap():
    ivs = sphere.normalize_intervals([(3.0, 3.5)])  # crosses +π
    assert ivs == [(pytest.approx(3.0), pytest.approx(3.5))]
    assert member(ivs, np.array([-2.9]))[0] and not member(ivs, np.array([2.9]))[0]
    assert sphere.nearest_in_intervals(ivs, -2.5) == pytest.approx(3.5 - 2 * np.pi)
    assert sphere.circular_distance(sphere.nearest_in_intervals(ivs, 3.2), 3.2) == pytest.approx(0)
    both = sphere.union_intervals([(3.0, 3.5)], [(-2.9, -2.0)])
    # [3.0, 3.5] reaches -2.78 past the wrap, overlapping [-2.9, -2.0]: one interval 3.0 .. -2.0 + 2π
    assert both == [(pytest.approx(3.0), pytest.approx(2 * np.pi - 2.0))]
    assert sphere.complement_intervals([(-np.pi, np.pi)]) == []
    assert sphere.complement_intervals([]) == [(-np.pi, np.pi)]
    assert sphere.nearest_in_intervals([], 0.0) is None


def test_largest_interval_and_its_middle_wrap():
    ivs = [(-1.0, -0.5), (3.0, 3.0 + 1.2)]
    assert sphere.largest_interval(ivs) == (3.0, 4.2)
    assert sphere.interval_middle((3.0, 4.2)) == pytest.approx(3.6 - 2 * np.pi)
    assert sphere.largest_interval([]) is None


@pytest.mark.parametrize("vertices", [STAR, ((20, 0), (50, -45), (80, -90), (50, -135), (30, 180), (45, 135), (70, 90),
                                              (40, 45))])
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
