"""The swivel policy read once: words, angles, pole targets, per goal or one for all."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from aohm.kinematics.reasons import GoalError
from aohm.kinematics.swivel_policy import ANGLE, CLOSEST, LARGEST, POLE, SwivelPolicy


def test_the_words():
    assert SwivelPolicy.parse("closest").kind == CLOSEST
    assert SwivelPolicy.parse("largest").kind == LARGEST
    with pytest.raises(GoalError):
        SwivelPolicy.parse("nearest")


@given(st.floats(-720, 720), st.integers(1, 6))
def test_one_angle_for_every_goal(deg, n):
    p = SwivelPolicy.parse(deg, n)
    assert p.kind == ANGLE and p.angle() == deg
    np.testing.assert_allclose(p.angles(n), np.full(n, np.radians(deg)))


def test_angles_per_goal_and_the_three_goal_case():
    p = SwivelPolicy.parse([10.0, 20.0, 30.0, 40.0], 4)
    assert p.kind == ANGLE and np.allclose(np.degrees(p.angles(4)), [10, 20, 30, 40])
    # (3,) is always a pole target: three goals' own angles are (3, 1)
    assert SwivelPolicy.parse([10.0, 20.0, 30.0], 3).kind == POLE
    p = SwivelPolicy.parse([[10.0], [20.0], [30.0]], 3)
    assert p.kind == ANGLE and np.allclose(np.degrees(p.angles(3)), [10, 20, 30])


def test_pole_targets():
    p = SwivelPolicy.parse([1.0, 2.0, 3.0])
    assert p.kind == POLE and np.array_equal(p.pole(), [1, 2, 3])
    assert np.array_equal(p.poles(2), [[1, 2, 3], [1, 2, 3]])
    rows = np.arange(12.0).reshape(4, 3)
    assert np.array_equal(SwivelPolicy.parse(rows, 4).poles(4), rows)


@pytest.mark.parametrize(
    "bad", [[1.0, 2.0], np.zeros((3, 2)), np.zeros((2, 3, 3)), float("nan"), [0.0, float("inf"), 1.0], "12x", object()]
)
def test_anything_else_is_refused(bad):
    with pytest.raises(GoalError):
        SwivelPolicy.parse(bad, 4)


def test_a_policy_passes_through_and_is_checked_against_the_goals():
    p = SwivelPolicy.parse([10.0, 20.0, 30.0, 40.0], 4)
    assert SwivelPolicy.parse(p, 4) is p
    with pytest.raises(GoalError):
        SwivelPolicy.parse(p, 2)
