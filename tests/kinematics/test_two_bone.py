"""The shared two-bone solve (free limbs, stage 2's free legs)."""

import numpy as np
from hypothesis import given, settings, strategies as st

from aohm.kinematics.two_bone import shortest_rotations, solve_two_bone


def _unit(v):
    return v / np.linalg.norm(v)


@settings(max_examples=60, deadline=None)
@given(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1), st.floats(0.05, 0.99), st.booleans())
def test_a_straight_limb_reaches_whatever_its_middle_x_axis(x, y, z, frac, parallel):
    """Straight, the limb bends about the middle joint's −x made perpendicular to it: an x axis
    along the limb (which bends nothing) still bends it, and the goal is reached."""
    la, lb = 30.0, 25.0
    upper = np.array([0.0, 100.0, 0.0])
    down = np.array([0.0, -1.0, 0.0])
    middle, end = upper + la * down, upper + (la + lb) * down
    d = _unit(np.array([x, y, z]) + [0.0, 0.0, 1e-3])
    goal = upper + frac * (la + lb) * d + np.array([0.0, 0.0, 0.0])
    if np.linalg.norm(goal - upper) < abs(la - lb) + 1e-6:
        return
    middle_x = down if parallel else np.array([1.0, 0.0, 0.0])
    tb = solve_two_bone(upper, middle, end, middle_x, la, lb, goal)
    assert tb.reached[0]
    assert np.linalg.norm(tb.achieved[0] - goal) < 1e-6
    # the segment lengths are kept
    new_mid = upper + tb.swing[0] @ (middle - upper)
    assert abs(np.linalg.norm(new_mid - upper) - la) < 1e-9
    assert abs(np.linalg.norm(tb.achieved[0] - new_mid) - lb) < 1e-9


def test_a_straight_limb_bends_about_minus_x():
    la = lb = 10.0
    upper, middle, end = np.zeros(3), np.array([0.0, -10.0, 0.0]), np.array([0.0, -20.0, 0.0])
    tb = solve_two_bone(upper, middle, end, [1.0, 0.0, 0.0], la, lb, [0.0, -15.0, 0.0])
    # −x turns −y towards −z: the end swings back (−z) before the upper joint points it at the goal
    bent = middle + tb.bend[0] @ (end - middle)
    assert bent[2] < -1.0
    assert tb.reached[0]


def test_out_of_reach_is_not_reached_and_points_at_the_goal():
    upper, middle, end = np.zeros(3), np.array([0.0, -10.0, 0.0]), np.array([0.0, -20.0, 0.0])
    tb = solve_two_bone(upper, middle, end, [1.0, 0.0, 0.0], 10.0, 10.0, [30.0, 0.0, 0.0])
    assert not tb.reached[0]
    assert np.allclose(tb.achieved[0], [20.0, 0.0, 0.0], atol=1e-9)


def test_shortest_rotations_turn_opposite_directions_half_way_round():
    p = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    q = np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    r = shortest_rotations(p, q)
    assert np.allclose(np.einsum("nij,nj->ni", r, p), q, atol=1e-12)
    assert np.allclose(r[1], np.eye(3))
