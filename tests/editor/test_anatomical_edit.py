"""Rotating a joint in anatomical terms in the editor: one command with undo, the joint's other
anatomical axes held, a value outside the limits stopping at the boundary with the message."""

from __future__ import annotations

import numpy as np
import pytest

from aohm.editor import commands as C
from aohm.editor.anatomical_edit import RotateAnatomical, allowed_intervals, stop_along
from aohm.editor.session import Session
from aohm.errors import AohmError, LimitViolation
from aohm.model.anatomy import anatomical
from aohm.model.film import Film
from aohm.model.pose import Pose, joint_limit_mask


@pytest.fixture
def session(skeleton):
    return Session(Film.single(skeleton))


def test_a_flexion_is_one_undoable_step_that_holds_the_other_axes(session, skeleton):
    h = C.History()
    j = skeleton.index["LHIP"]
    h.push(RotateAnatomical(session, "LHIP", "abduction", 20))
    h.push(RotateAnatomical(session, "LHIP", "flexion", 45))
    assert np.allclose(anatomical(skeleton, j, session.pose.angles[j]), [45, 20, 0], atol=1e-9)
    h.undo()
    assert np.allclose(anatomical(skeleton, j, session.pose.angles[j]), [0, 20, 0], atol=1e-9)
    h.redo()
    assert np.allclose(anatomical(skeleton, j, session.pose.angles[j]), [45, 20, 0], atol=1e-9)


def test_a_value_outside_stops_at_the_boundary_with_the_message(session, skeleton):
    j = skeleton.index["LKNEE"]
    cmd = RotateAnatomical(session, "LKNEE", "flexion", 170, stop_at_limit=True)
    assert cmd.stopped is not None and cmd.stopped.value == pytest.approx(140, abs=1e-6)
    assert cmd.notes == [cmd.stopped.message]
    assert "LKNEE flexion stops at 140° here: allowed 0–140°" in cmd.notes[0] and "(170° is outside)" in cmd.notes[0]
    assert anatomical(skeleton, j, cmd.after.angles[j])[0] == pytest.approx(140, abs=1e-6)
    # without the stop (a script) the value is refused, nothing changed
    with pytest.raises(LimitViolation):
        RotateAnatomical(session, "LKNEE", "flexion", 170)


def test_a_polygon_limit_stops_inside_it(session, skeleton):
    j = skeleton.index["LHIP"]
    state = session.pose.angles[j]
    ((lo, hi),) = allowed_intervals(skeleton, j, state, "flexion")
    assert -40 < lo < -15 and 100 < hi < 125  # about extension 25°, flexion 120° (the polygon's)
    stop = stop_along(skeleton, j, state, "flexion", 150)
    assert stop.value == pytest.approx(hi)
    cmd = RotateAnatomical(session, "LHIP", "flexion", 150, stop_at_limit=True)
    assert joint_limit_mask(skeleton, j, cmd.after.angles[j][None])[0]
    assert "abduction 0°, rotation 0°" in cmd.notes[0]


def test_an_axis_the_joint_lacks_is_an_error(session):
    with pytest.raises(AohmError, match="LKNEE has no abduction: its anatomical axes are flexion, rotation"):
        RotateAnatomical(session, "LKNEE", "abduction", 5)
    with pytest.raises(AohmError, match="not a number"):
        RotateAnatomical(session, "LKNEE", "flexion", float("nan"))


def test_a_slider_gesture_merges_into_one_step(session, skeleton):
    h = C.History()
    g = C.new_gesture("slider")
    for v in (10, 20, 30):
        h.push(RotateAnatomical(session, "RELBOW", "flexion", v, gesture=g, stop_at_limit=True))
    j = skeleton.index["RELBOW"]
    assert len(h.done) == 1 and anatomical(skeleton, j, session.pose.angles[j])[0] == pytest.approx(30)
    h.undo()
    assert np.array_equal(session.pose.angles, Pose.initial(skeleton).angles)
