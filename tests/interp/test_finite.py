"""No non-finite number is ever computed into a frame: the interpolator
refuses keys beyond the one limit, naming the key, and never hands back an inbetween past it."""

from __future__ import annotations

import numpy as np
import pytest

from aohm.interp import inbetween
from aohm.interp.finite import check_result
from aohm.interp.timing import InterpolationError
from aohm import policy
from aohm.io.figure import default_skeleton
from aohm.model.film import Film


def _keys(roots, angles=None):
    sk = default_skeleton()
    n = len(roots)
    a = np.broadcast_to(sk.rest_state, (n, len(sk), 3)).copy() if angles is None else angles
    return Film(sk, np.array(roots, float), a, np.ones(n, bool))


@pytest.mark.parametrize("x", [1e308, -1e13, np.nan])
def test_a_key_beyond_the_limit_is_refused_by_its_number(x):
    film = _keys([[0, 100, 0], [0, 100, 0], [x, 100, 0]])
    with pytest.raises(InterpolationError, match=r"key-frame 3: root .* beyond"):
        inbetween(film, 4)


def test_a_key_angle_beyond_the_limit_is_refused_by_its_number():
    film = _keys([[0, 100, 0], [0, 100, 0]])
    film.angles[1, 3, 1] = 1e300
    with pytest.raises(InterpolationError, match=r"key-frame 2: angle .* beyond ±36000°"):
        inbetween(film, 4, stage2=False)


def test_keys_at_the_limit_interpolate_to_finite_frames_within_it():
    c = policy.MAX_COORDINATE
    out, _ = inbetween(_keys([[-c, 100, 0], [c, 100, 0], [-c, 100, 0]]), 5, mode="linear", stage2=False)
    assert np.isfinite(out.roots).all() and (np.abs(out.roots) <= c).all()


def test_an_inbetween_past_the_limit_is_named_with_its_keys():
    film = _keys([[0, 100, 0], [0, 100, 0], [0, 100, 0]])
    film.keys[:] = [True, False, True]
    film.roots[1, 0] = 2 * policy.MAX_COORDINATE  # what an overshooting spline would make
    with pytest.raises(InterpolationError, match="between key-frames 1 and 3 overshoot: at frame 2"):
        check_result(film)
