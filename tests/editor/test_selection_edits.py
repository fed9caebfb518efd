"""Several joints at once, Qt-free: the session's selection, turning the selection together
(TurnJoints) and mirroring it (MirrorJoints), each one undo step."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.editor import commands as C
from aohm.editor.dof_limits import stop_at_limit
from aohm.editor.selection_edits import MirrorJoints, TurnJoints
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.interp import live
from aohm.io.film import load_film
from aohm.model.mirror import mirror_pose


def test_select_many_and_toggle_keep_the_order_and_the_active_joint(skeleton):
    s = Session(skeleton=skeleton)
    said = []
    s.events.selection.connect(said.append)
    lk, rk, ne = (skeleton.joint_index(n) for n in ("LKNEE", "RKNEE", "NECK"))
    s.select_many([lk, rk])
    assert s.selection == [lk, rk] and s.selected == rk
    s.toggle_selected(ne)
    assert s.selection == [lk, rk, ne] and s.selected == ne
    s.toggle_selected(ne)
    assert s.selection == [lk, rk] and s.selected == rk
    s.select(lk)
    assert s.selection == [lk] and s.selected == lk
    s.select(None)
    assert s.selection == [] and s.selected is None
    assert said == [rk, ne, rk, lk, None]


@settings(max_examples=30, deadline=None)
@given(turn=st.floats(-300, 300), dof=st.sampled_from([0, 2]))
def test_turning_the_selection_gives_each_joint_what_rotate_joint_gives_it_alone(skeleton, turn, dof):
    """Independent check: each joint's turned value is RotateJoint's (the sliders' command)
    with the limit stop, applied to that joint alone."""
    names = ("LKNEE", "RKNEE", "LELBOW", "NECK")
    s = Session(skeleton=skeleton)
    s.keep_support = False
    js = [skeleton.joint_index(n) for n in names]
    start = s.pose.copy()
    cmd = TurnJoints(s, {j: start.angles[j, dof] + turn for j in js}, dof)
    for j in js:
        alone = C.RotateJoint(Session(skeleton=skeleton), j, dof, start.angles[j, dof] + turn, stop_at_limit=True)
        assert cmd.after.angles[j] == pytest.approx(alone.after.angles[j], abs=1e-9)
    others = [j for j in range(len(skeleton)) if j not in js]
    assert np.array_equal(cmd.after.angles[others], start.angles[others])
    stops = [stop_at_limit(skeleton, j, start.angles[j], dof, start.angles[j, dof] + turn) for j in js]
    assert cmd.notes == [x.message for x in stops if x is not None]


def test_a_turn_is_one_undo_step_and_leaves_a_film_that_agrees_with_its_keys(data_dir):
    film = load_film(data_dir.parent / "films" / "walk.film")
    s = Session(film)
    sk = s.skeleton
    s.go_to(5)  # a key between inbetweens
    original = s.film.copy()
    h = C.History()
    lk, rk = sk.joint_index("LKNEE"), sk.joint_index("RKNEE")
    start = s.pose.copy()
    g = C.new_gesture("handle")
    s.begin_gesture()
    for deg in (10.0, 20.0, 35.0):
        h.push(
            TurnJoints(
                s, {lk: start.angles[lk, 0] + deg, rk: start.angles[rk, 0] + deg}, "theta", gesture=g, turned=deg
            )
        )
    s.settle()
    assert len(h.done) == 1
    assert s.pose.angles[lk, 0] == pytest.approx(start.angles[lk, 0] + 35.0)
    assert s.pose.angles[rk, 0] == pytest.approx(start.angles[rk, 0] + 35.0)
    assert live.disagreement(s.film) is None
    assert not np.array_equal(s.film.angles[6], original.angles[6])  # an inbetween followed
    h.undo()
    assert np.array_equal(s.film.angles, original.angles) and np.array_equal(s.film.roots, original.roots)


def test_a_selection_without_the_degree_of_freedom_is_refused(skeleton):
    s = Session(skeleton=skeleton)
    knees = [skeleton.joint_index(n) for n in ("LKNEE", "RKNEE")]
    with pytest.raises(AohmError, match="φ"):
        TurnJoints(s, dict.fromkeys(knees, 10.0), "phi")


def test_mirroring_the_selection_changes_only_the_selected_joints(skeleton):
    s = Session(skeleton=skeleton)
    re_, le = skeleton.joint_index("RELBOW"), skeleton.joint_index("LELBOW")
    s.pose.angles[re_, 0] = 80.0
    before = s.pose.copy()
    cmd = MirrorJoints(s, [le])
    expect = mirror_pose(skeleton, before, "both")
    assert cmd.after.angles[le] == pytest.approx(expect.angles[le])
    assert cmd.after.angles[le, 0] == pytest.approx(80.0)
    rest = [j for j in range(len(skeleton)) if j != le]
    assert np.array_equal(cmd.after.angles[rest], before.angles[rest])
    with pytest.raises(AohmError):
        MirrorJoints(s, [])
