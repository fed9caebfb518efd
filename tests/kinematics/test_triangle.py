"""The limb's triangle (knee, elbow), written once: the flexion and the angle at the upper
joint from the three sides, and the distance back from the flexion, checked against the law of
cosines evaluated exactly (rational arithmetic on the same float sides), to 1e-12 rad near the
straight and near the fully folded limb, where arccos of the law of cosines loses half the
digits."""

from __future__ import annotations

import math
from decimal import Decimal, localcontext
from fractions import Fraction

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.kinematics.components import ARRAYS, FLOATS
from aohm.kinematics.triangle import span, triangle

lengths = st.floats(5.0, 60.0)
#: how far from straight (or folded) the distance is, as a fraction of the limb
closeness = st.floats(1e-15, 1e-4)


def _angle(sin2: Fraction, cos2: Fraction) -> float:
    """The angle x in [0, π] with sin²(x/2) = sin2 and cos²(x/2) = cos2 (exact fractions that
    sum to 1), rounded once: by whichever half-angle is the smaller, where asin is well
    conditioned. Sides a hair outside the triangle inequality (the float sum of two sides
    rounded up) are the straight or the folded limb: the fractions are clipped to [0, 1]."""
    sin2 = min(max(sin2, Fraction(0)), Fraction(1))
    cos2 = 1 - sin2
    with localcontext() as ctx:
        ctx.prec = 60
        if sin2 <= cos2:
            return 2.0 * math.asin(float((Decimal(sin2.numerator) / Decimal(sin2.denominator)).sqrt()))
        return math.pi - 2.0 * math.asin(float((Decimal(cos2.numerator) / Decimal(cos2.denominator)).sqrt()))


def _law_of_cosines(lu: float, ll: float, d: float) -> tuple[float, float]:
    """(flexion, β) exactly from the law of cosines on the float sides: d² = lu² + ll² +
    2 lu ll cos θ (θ = 0 straight) gives sin²(θ/2) = ((lu + ll)² − d²) / (4 lu ll); ll² = lu² +
    d² − 2 lu d cos β gives sin²(β/2) = (ll² − (lu − d)²) / (4 lu d)."""
    u, l, w = Fraction(lu), Fraction(ll), Fraction(d)
    s_flex = ((u + l) ** 2 - w * w) / (4 * u * l)
    s_beta = (l * l - (u - w) ** 2) / (4 * u * w)
    return _angle(s_flex, 1 - s_flex), _angle(s_beta, 1 - s_beta)


def _check(lu, ll, d):
    flex, beta = triangle(lu, ll, d, FLOATS)
    want_flex, want_beta = _law_of_cosines(lu, ll, d)
    assert abs(flex - want_flex) <= 1e-12
    assert abs(beta - want_beta) <= 1e-12
    f2, b2 = triangle(lu, ll, np.array([d]), ARRAYS)  # both backends, the same numbers
    assert f2[0] == flex and b2[0] == beta
    return flex


@settings(max_examples=200, deadline=None)
@given(lengths, lengths, closeness)
def test_near_straight_the_triangle_is_the_law_of_cosines_to_1e_12(lu, ll, eps):
    d = (lu + ll) * (1.0 - eps)
    _check(lu, ll, d)


@settings(max_examples=200, deadline=None)
@given(lengths, lengths, closeness)
def test_near_folded_the_triangle_is_the_law_of_cosines_to_1e_12(lu, ll, eps):
    d = abs(lu - ll) + (lu + ll) * eps
    _check(lu, ll, d)


@settings(max_examples=100, deadline=None)
@given(lengths, lengths, st.floats(0.0, 1.0))
def test_anywhere_between_the_triangle_is_the_law_of_cosines(lu, ll, t):
    near, far = abs(lu - ll), lu + ll
    d = near + t * (far - near)
    if d > 1e-9:
        _check(lu, ll, d)


def test_the_check_tells_the_arccos_form_apart():
    """The exact reference is sharp enough to catch the form the triangle replaces: arccos of
    the law of cosines misses a nearly straight knee by forty times 1e-12."""
    lu, ll = 45.0, 43.0
    d = (lu + ll) * (1.0 - 1e-13)
    want, _ = _law_of_cosines(lu, ll, d)
    naive = math.acos(min(1.0, (d * d - lu * lu - ll * ll) / (2 * lu * ll)))
    assert abs(naive - want) > 1e-11  # 3.9e-11 here
    assert abs(triangle(lu, ll, d, FLOATS)[0] - want) <= 1e-12


@settings(max_examples=200, deadline=None)
@given(lengths, lengths, st.floats(0.0, math.pi))
def test_the_span_is_the_law_of_cosines(lu, ll, flex):
    """The distance for a flexion: d² = lu² + ll² + 2 lu ll cos θ, and back through the
    triangle the same flexion (to the digits the distance keeps)."""
    d = span(lu, ll, flex, FLOATS)
    assert math.isclose(d * d, lu * lu + ll * ll + 2 * lu * ll * math.cos(flex), rel_tol=1e-12, abs_tol=1e-9)
    assert abs(lu - ll) - 1e-12 <= d <= lu + ll + 1e-12
    assert span(lu, ll, np.array([flex]), ARRAYS)[0] == d
