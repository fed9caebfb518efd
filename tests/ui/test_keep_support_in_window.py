"""Motion → Keep support in the window: on by default, a hand dragged past the arm's length
bends the body over feet that stay where they stood; unchecked, the arm alone follows the drag
and stops at its length."""

from __future__ import annotations

import numpy as np
import pytest

FEET = ("LANKLE", "LANKLE.end", "RANKLE", "RANKLE.end")
GOAL = np.array([-30.0, 60.0, 70.0])       # low and in front: the arm alone cannot get there


def _at(session, names):
    from aohm.kinematics.fk import forward_pose, named_positions
    at = named_positions(session.skeleton, forward_pose(session.skeleton, session.pose))
    return {n: np.array(at[n], float) for n in names}


def _drag_wrist(w, goal):
    s = w.session
    j = s.skeleton.joint_index("RWRIST")
    start = _at(s, ("RWRIST",))["RWRIST"]
    w.positioning.drag_started(j)
    for f in (0.3, 0.6, 1.0):
        w.positioning.dragged(j, start + f * (goal - start))
    w.positioning.drag_finished(j, goal)


@pytest.mark.parametrize("keep", [True, False])
def test_dragging_a_hand_keeps_the_feet_on_the_floor_or_moves_the_arm_alone(open_window, keep):
    w = open_window()
    s = w.session
    assert w.actions["keep_support"].isChecked() and s.keep_support      # the window's default
    if not keep:
        w.actions["keep_support"].trigger()
        assert not s.keep_support
    feet = _at(s, FEET)
    root = s.pose.root.copy()
    _drag_wrist(w, GOAL)
    after = _at(s, FEET + ("RWRIST",))
    for n in FEET:
        assert np.linalg.norm(after[n] - feet[n]) < 0.5, n
    gap = np.linalg.norm(after["RWRIST"] - GOAL)
    if keep:
        assert gap < 0.5                       # the body bent over to put the hand there
        assert not np.array_equal(s.pose.root, root)
    else:
        assert gap > 10.0                      # the arm's length
        np.testing.assert_array_equal(s.pose.root, root)
    assert w.undo_stack.count() == 1           # one drag, one undo step
    w.actions["undo"].trigger()
    np.testing.assert_array_equal(s.pose.root, root)
