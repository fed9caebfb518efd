"""Units of a capture: scaling a film, and the unit ``auto`` picks."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.io.units import ScaleError, UNITS, guess_unit, resolve_scale, scaled_film
from aohm.kinematics.fk import forward
from aohm.model.film import Film


def points(film):
    p = forward(film.skeleton, film.roots, film.angles)
    return np.concatenate([p.positions, p.effectors], axis=1)


@settings(max_examples=25, deadline=None)
@given(st.floats(0.01, 100.0), st.integers(0, 1000))
def test_a_scaled_film_is_the_same_motion_that_many_times_as_large(skeleton, s, seed):
    rng = np.random.default_rng(seed)
    film = Film(
        skeleton,
        skeleton.rest_root() + rng.uniform(-30, 30, (3, 3)),
        skeleton.rest_state + rng.uniform(-10, 10, (3, len(skeleton), 3)) * skeleton.free,
    )
    big = scaled_film(film, s)
    np.testing.assert_allclose(points(big), s * points(film), rtol=1e-9, atol=1e-9)
    assert big.skeleton.height == pytest.approx(s * skeleton.height)
    np.testing.assert_allclose(big.skeleton.segment_shapes, s * skeleton.segment_shapes)
    assert big.skeleton.limits == skeleton.limits and big.figure == "embedded"
    np.testing.assert_array_equal(big.angles, film.angles)


@pytest.mark.parametrize(
    "height, unit", [(170.0, "cm"), (1.75, "m"), (60.56, "in"), (72.35, "in"), (178.4, "cm"), (0.9, "m"), (120.0, "cm")]
)
def test_auto_picks_the_unit_that_gives_a_human_height(height, unit):
    got, why = guess_unit(height)
    assert got == unit
    assert f"{height * UNITS[unit]:.4g} cm" in why


@pytest.mark.parametrize("bad", [0, -1, float("nan"), float("inf"), float("-inf"), "x", 1e300])
def test_bad_scales_are_refused(skeleton, bad):
    with pytest.raises(ScaleError):
        s, _ = resolve_scale(Film.single(skeleton), bad, None)
        scaled_film(Film.single(skeleton), s)


def test_units_and_scale_resolve_to_cm_per_unit_and_say_so(skeleton):
    film = Film.single(skeleton)
    assert resolve_scale(film, None, None) == (1.0, None)
    assert resolve_scale(film, None, "in")[0] == 2.54
    s, said = resolve_scale(film, None, "auto")
    assert s == 1.0 and "centimetres" in said
    with pytest.raises(ScaleError):
        resolve_scale(film, 2.0, "in")
