"""Motion → Keep support in the window: on by default, the waist dragged down and back bends
the legs over feet that stay where they stood; unchecked, the whole body follows the drag, feet
and all. A hand dragged past the arm's length moves the arm alone either way."""

from __future__ import annotations

import numpy as np
import pytest

FEET = ("LANKLE", "LANKLE.end", "RANKLE", "RANKLE.end")


def _at(session, names):
    from aohm.kinematics.fk import forward_pose, named_positions

    at = named_positions(session.skeleton, forward_pose(session.skeleton, session.pose))
    return {n: np.array(at[n], float) for n in names}


def _drag(w, joint, goal):
    s = w.session
    j = s.skeleton.joint_index(joint)
    start = _at(s, (joint,))[joint]
    w.positioning.drag_started(j)
    for f in (0.3, 0.6, 1.0):
        w.positioning.dragged(j, start + f * (goal - start))
    w.positioning.drag_finished(j, goal)


@pytest.mark.parametrize("keep", [True, False])
def test_dragging_the_waist_keeps_the_feet_on_the_floor_or_moves_the_body_free(open_window, keep):
    w = open_window()
    s = w.session
    assert w.actions["keep_support"].isChecked() and s.keep_support  # the window's default
    if not keep:
        w.actions["keep_support"].trigger()
        assert not s.keep_support
    feet = _at(s, FEET)
    root = s.pose.root.copy()
    _drag(w, "WAIST", root + [0.0, -20.0, -5.0])
    after = _at(s, FEET)
    moved = max(np.linalg.norm(after[n] - feet[n]) for n in FEET)
    if keep:
        assert moved < 0.5 and s.pose.root[1] < root[1] - 8.0  # down, over planted feet
    else:
        assert moved > 15.0  # the feet went with it
    assert w.undo_stack.count() == 1  # one drag, one undo step
    w.actions["undo"].trigger()
    np.testing.assert_array_equal(s.pose.root, root)


def test_dragging_a_hand_past_its_reach_moves_the_arm_alone_with_support_kept(open_window):
    w = open_window()
    s = w.session
    root = s.pose.root.copy()
    feet = _at(s, FEET)
    goal = np.array([-30.0, 60.0, 70.0])  # low and in front: past the arm's length
    _drag(w, "RWRIST", goal)
    assert np.linalg.norm(_at(s, ("RWRIST",))["RWRIST"] - goal) > 10.0
    np.testing.assert_array_equal(s.pose.root, root)
    after = _at(s, FEET)
    assert all(np.linalg.norm(after[n] - feet[n]) < 1e-9 for n in FEET)
