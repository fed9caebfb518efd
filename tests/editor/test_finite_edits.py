"""Every number that reaches a pose is finite: the editor refuses a
translation or a goal that would overflow, with the value, and what it saves reopens."""

from __future__ import annotations

import numpy as np
import pytest

from aohm.editor import commands as C
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm import policy
from aohm.io.film import load_film
from aohm.model.film import Film


@pytest.fixture
def session(skeleton):
    return Session(Film.single(skeleton))


def test_translating_by_1e308_twice_is_refused_and_the_saved_film_reopens(session, tmp_path):
    h = C.History()
    with pytest.raises(AohmError, match=r"beyond ±1e\+12"):
        h.push(C.TranslateBody(session, by=(1e308, 0, 0)))
    h.push(C.TranslateBody(session, by=(policy.MAX_COORDINATE, 0, 0)))
    before = session.pose.root.copy()
    with pytest.raises(AohmError, match="root"):
        h.push(C.TranslateBody(session, by=(policy.MAX_COORDINATE, 0, 0)))
    assert np.array_equal(session.pose.root, before)  # refused: nothing changed
    out = tmp_path / "far.film"
    session.save(out)
    assert np.array_equal(load_film(out).roots[0], before)


@pytest.mark.parametrize("goal", [(1e308, 0, 0), (0, -1e300, 0), (np.inf, 0, 0)])
def test_a_goal_beyond_the_limit_is_refused(session, goal):
    with pytest.raises(AohmError, match="goal of RWRIST"):
        C.PositionJoint(session, "RWRIST", goal)


@pytest.mark.parametrize("value", [1e308, -1e308, policy.MAX_ANGLE * 1.5, np.nan])
def test_an_angle_beyond_the_limit_is_refused(session, value):
    """Found by the stateful test: φ = 1e308 on the waist was stored, and interpolating from it
    gave NaN."""
    with pytest.raises(AohmError, match="WAIST"):
        C.RotateJoint(session, "WAIST", "φ", value)


def test_a_fixed_freedom_within_tolerance_stores_its_fixed_value(session):
    """Found by the stateful test: NECK φ = 1e-9 passed the refusal's tolerance but not the
    limit test; the fixed value is what is stored."""
    sk = session.skeleton
    j = sk.joint_index("NECK")
    assert not sk.free[j, 1]
    C.History().push(C.RotateJoint(session, "NECK", "φ", sk.rest_state[j, 1] + 1e-9))
    assert session.pose.angles[j, 1] == sk.rest_state[j, 1]
