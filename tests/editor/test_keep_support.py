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


def _points(session, names):
    """World positions of ``names`` in the session's pose, computed afresh (copied)."""
    at = named_positions(session.skeleton, forward_pose(session.skeleton, session.pose))
    return {n: np.array(at[n], float) for n in names}


FEET = ("LANKLE", "LANKLE.end", "RANKLE", "RANKLE.end")


@pytest.mark.parametrize("keep", [True, False])
def test_a_hand_positioned_moves_the_arm_alone_reached_or_not(session, keep):
    """A hand's own reach never moves the feet: that solution is kept, with support or without."""
    session.keep_support = keep
    for goal, reached in (((-40.0, 150.0, 30.0), True), ((-30.0, 60.0, 70.0), False)):
        cmd = C.PositionJoint(session, "RWRIST", goal, best_effort=True)
        cmd.do()
        assert (cmd.result.distance < 1e-6) == reached
        np.testing.assert_array_equal(session.pose.root, Pose.initial(session.skeleton).root)
        cmd.undo()


@pytest.mark.parametrize("keep", [True, False])
def test_the_waist_positioned_lower_bends_the_legs_over_planted_feet_or_sinks_a_free_body(session, keep):
    session.keep_support = keep
    feet = _points(session, FEET)
    goal = Pose.initial(session.skeleton).root + [0.0, -20.0, -5.0]
    cmd = C.PositionJoint(session, "WAIST", goal, best_effort=True)
    cmd.do()
    after = _points(session, FEET)
    moved = max(np.linalg.norm(after[n] - feet[n]) for n in FEET)
    knee = session.pose.angles[session.skeleton.joint_index("LKNEE"), 0]
    if keep:
        assert moved < 0.5  # the feet stay where they stood
        assert knee > 30.0  # the knees bend to let it down
        # as far down as the legs' least-squares solve takes it (it stops short of the goal)
        assert session.pose.root[1] < Pose.initial(session.skeleton).root[1] - 8.0
    else:
        np.testing.assert_allclose(session.pose.root, goal, atol=1e-9)  # the body goes where it is put
        assert moved == pytest.approx(np.hypot(20.0, 5.0), abs=1e-6)  # the whole body moved, feet too
        assert knee == 0.0
    cmd.undo()
    np.testing.assert_array_equal(session.pose.root, Pose.initial(session.skeleton).root)


def test_a_foot_positioned_with_support_kept_moves_and_the_other_holds_the_body(session):
    session.keep_support = True
    right = _points(session, ("RANKLE", "RANKLE.end"))
    cmd = C.PositionJoint(session, "LANKLE", (20.0, 30.0, 30.0), best_effort=True)
    cmd.do()
    after = _points(session, ("LANKLE", "RANKLE", "RANKLE.end"))
    np.testing.assert_allclose(after["LANKLE"], (20.0, 30.0, 30.0), atol=0.5)
    for n in ("RANKLE", "RANKLE.end"):
        assert np.linalg.norm(after[n] - right[n]) < 0.5
