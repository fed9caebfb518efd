"""Posing keeps support: with the session's ``keep_support`` (the window's Motion →
Keep support, on there by default) a rotation brings the body down onto what held it up;
without it (a free body, and every script) the root stays where it was."""

from __future__ import annotations

import numpy as np
import pytest

from aohm.editor import commands as C
from aohm.editor.session import Session
from aohm.kinematics.fk import forward_pose, named_positions
from aohm.model.film import Film
from aohm.model.pose import Pose


@pytest.fixture
def session(skeleton):
    p = Pose.initial(skeleton)
    return Session(Film(skeleton, p.root[None], p.angles[None]))


def _at(session):
    return named_positions(session.skeleton, forward_pose(session.skeleton, session.pose))


@pytest.mark.parametrize("keep", [True, False])
def test_bending_the_standing_knees_keeps_the_feet_on_the_floor_or_the_body_free(session, keep):
    session.keep_support = keep
    before = _at(session)
    # both knees bent: free, the feet swing up off the floor; kept, the body comes down
    for joint in ("LKNEE", "RKNEE"):
        C.RotateJoint(session, joint, "θ", 60.0).do()
    after = _at(session)
    low = min(after["LANKLE.end"][1], after["RANKLE.end"][1], after["LANKLE"][1], after["RANKLE"][1])
    if keep:
        assert low == pytest.approx(0.0, abs=1e-9)
        assert session.pose.root[1] < before["WAIST"][1] - 1.0
    else:
        assert low > 1.0
        np.testing.assert_array_equal(session.pose.root, Pose.initial(session.skeleton).root)


def test_an_arm_moved_with_support_kept_moves_nothing_else(session):
    session.keep_support = True
    C.RotateJoint(session, "RELBOW", "θ", 90.0).do()
    np.testing.assert_array_equal(session.pose.root, Pose.initial(session.skeleton).root)
