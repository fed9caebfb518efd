"""Kochanek–Bartels splines through the keys, ease in / ease out, the Hermite segment."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.interp import hermite, inbetween
from aohm.interp.ease import eased
from aohm.interp.splines import spline_keys, tangents
from aohm.interp.timing import layout

from .helpers import in_limit_states, key_film


def test_hermite_coefficients_are_those_of_equations_10_to_13():
    a, b, c, d = hermite.coefficients(1.0, 3.0, 2.0, -1.0)
    assert (a, b, c, d) == (2 - 6 + 2 - 1, -3 + 9 - 4 + 1, 2.0, 1.0)
    # x(t) = -3t³ + 3t² + 2t + 1 by hand
    assert hermite.evaluate(1.0, 3.0, 2.0, -1.0, 0.5) == pytest.approx(-3 / 8 + 3 / 4 + 1 + 1)
    assert hermite.evaluate(1.0, 3.0, 2.0, -1.0, 1.0) == pytest.approx(3.0)
    assert hermite.derivative(1.0, 3.0, 2.0, -1.0, 0.0) == pytest.approx(2.0)
    assert hermite.derivative(1.0, 3.0, 2.0, -1.0, 1.0) == pytest.approx(-1.0)


def _catmull_rom(p0, p1, p2, p3, u):
    """The textbook matrix form, independent of the tangent code."""
    return 0.5 * (
        2 * p1 + (-p0 + p2) * u + (2 * p0 - 5 * p1 + 4 * p2 - p3) * u**2 + (-p0 + 3 * p1 - 3 * p2 + p3) * u**3
    )


@settings(max_examples=20, deadline=None)
@given(st.lists(st.floats(-100, 100), min_size=5, max_size=8), st.integers(1, 9))
def test_zero_tension_continuity_bias_is_catmull_rom(values, n):
    p = np.array(values)
    timing = layout(np.full(len(p) - 1, n))
    got = spline_keys(p, timing.gap, timing.u, timing.counts + 1)
    for g in range(1, len(p) - 2):  # interior gaps have both neighbours
        rows = np.flatnonzero(timing.gap == g)
        expect = _catmull_rom(p[g - 1], p[g], p[g + 1], p[g + 2], timing.u[rows])
        np.testing.assert_allclose(got[rows], expect, atol=1e-9)
    np.testing.assert_allclose(got[timing.key_frames], p, atol=1e-12)


def test_tension_one_stops_at_every_key():
    p = np.array([0.0, 10.0, -5.0, 20.0])
    d_out, d_in = tangents(p, np.full(3, 5), 1.0, 0.0, 0.0)
    assert not d_out.any() and not d_in.any()
    timing = layout(np.full(3, 1))
    got = spline_keys(p, timing.gap, timing.u, timing.counts + 1, tension=1.0)
    np.testing.assert_allclose(got[[1, 3, 5]], (p[:-1] + p[1:]) / 2)  # flat tangents: the middle is halfway


def test_uneven_gaps_keep_the_speed_per_frame_continuous_at_keys():
    p = np.array([0.0, 10.0, 30.0, 35.0])
    counts = np.array([3, 11, 5])
    timing = layout(counts)
    frames = counts + 1
    d_out, d_in = tangents(p, frames, 0.0, 0.0, 0.0)
    # speed per frame just after key i (tangent / frames of the gap it starts) equals the
    # speed just before it (tangent / frames of the gap it ends)
    for i in (1, 2):
        assert d_out[i] / frames[i] == pytest.approx(d_in[i] / frames[i - 1])
    got = spline_keys(p, timing.gap, timing.u, frames)
    k = timing.key_frames[1]
    h = 1e-6  # derivative in frames, from both sides
    left = (got[k] - hermite.evaluate(p[0], p[1], d_out[0], d_in[1], 1 - h / frames[0])) / h
    right = (hermite.evaluate(p[1], p[2], d_out[1], d_in[2], h / frames[1]) - got[k]) / h
    assert left == pytest.approx(right, rel=1e-4)


def test_spline_mode_passes_through_every_key(skeleton, rng):
    film = key_film(
        skeleton, in_limit_states(skeleton, rng, 5, spread=40), skeleton.rest_root() + rng.uniform(-20, 20, (5, 3))
    )
    out, _ = inbetween(film, [3, 0, 7, 2], "spline", tension=[0, 0.5, -0.5, 0.2, 0], continuity=0.3, bias=-0.4)
    np.testing.assert_array_equal(out.angles[out.keys], film.angles)
    np.testing.assert_array_equal(out.roots[out.keys], film.roots)


def test_ease_by_hand_and_its_ends():
    u = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
    # ease in 0.5, ease out 0.5: v0 = 2, d = u² for u < ½, 1 - (1-u)² after
    np.testing.assert_allclose(eased(u, 0.5, 0.5), [0, 0.0625 * 2, 0.5, 1 - 0.0625 * 2, 1])
    np.testing.assert_allclose(eased(u, 0.0, 0.0), u)


@settings(max_examples=30, deadline=None)
@given(st.floats(0, 1), st.floats(0, 1))
def test_ease_is_monotone_from_0_to_1_with_continuous_speed(a, b):
    if a + b > 1:
        a, b = a / (a + b), b / (a + b)
    u = np.linspace(0, 1, 2001)
    d = eased(u, a, b)
    assert d[0] == 0 and d[-1] == 1
    assert (np.diff(d) >= -1e-15).all()
    speed = np.diff(d) / np.diff(u)
    # no jump in speed: between samples it changes by at most the constant acceleration
    v0 = 2 / (1 + (1 - b) - a)
    phases = [x for x in (a, b) if x > 0]
    accel = v0 / min(phases) if phases else 0.0
    assert np.abs(np.diff(speed)).max() <= accel * (u[1] - u[0]) * 1.001 + 1e-9


def test_ease_slows_the_start_of_a_gap(skeleton):
    a = np.broadcast_to(skeleton.rest_state, (2, len(skeleton), 3)).copy()
    a[1, skeleton.index["LELBOW"], 0] = 100.0
    film = key_film(skeleton, a)
    out, _ = inbetween(film, 9, ease=(0.5, 0.0), stage2=False)
    elbow = out.angles[:, skeleton.index["LELBOW"], 0]
    steps = np.diff(elbow)
    assert steps[0] < steps[-1] and (steps > 0).all()
    assert elbow[-1] == 100.0


def test_a_wide_swing_after_a_hold_eases_in_and_out_without_rushing_through_the_middle():
    """Keys rest, rest, up (150° away), X: next to the hold the spline's tangent is clamped to
     zero, and the normalised cubic was nearly the chord — 1, 2.8, 5.3, 11, 29, 54, 29, … °/frame
    . On the sphere it eases in and out: speeds rise and fall once, the fastest frame
     at most 1.6× the gap's mean (a cubic ease: 1.5×)."""
    from aohm.interp.spherical import sphere_spline

    down = np.array([0.0, -1.0, 0.0])
    up = np.array([0.0, np.sin(np.radians(60.0)), np.cos(np.radians(60.0))])  # 150° from down
    side = np.array([1.0, 0.0, 0.0])
    keys = np.stack([down, down, up, side])[:, None]  # (K, 1, 3)
    n = 11
    gap = np.repeat(np.arange(3), n)
    u = np.tile(np.arange(n) / n, 3)
    v = sphere_spline(keys, gap, u, np.full(3, n), 0.0, 0.0, 0.0, True)[:, 0]
    v = v[n : 2 * n + 1]  # the gap from the hold's end up, both keys (u = 0 of the next gap)
    speed = np.degrees(np.arccos(np.clip(np.sum(v[1:] * v[:-1], axis=-1), -1, 1)))
    assert 150.0 - 1e-6 <= speed.sum() <= 153.0  # the arc, bent a little towards the next key
    assert speed.max() <= 1.6 * speed.mean()
    peak = int(np.argmax(speed))
    assert np.all(np.diff(speed[: peak + 1]) >= -1e-9) and np.all(np.diff(speed[peak:]) <= 1e-9)
