"""The classic two-bone solve of a limb without limits (both joints free 3-DOF joints).

Used by positioning's free limbs (``aohm.kinematics.free_limb``: an imported capture's arm or
leg, one goal) and by stage 2's free legs (``aohm.interp.legs.two_bone``: every frame at once).
Vectorised over N limbs; a single goal is N = 1.

The middle joint's inner angle comes from the law of cosines; it turns in the plane of the two
segments — for a straight limb, about the middle joint's own left axis (−x: a knee bends the
shank back, an elbow the forearm forward), made perpendicular to the limb — then the upper
joint turns by the shortest rotation that takes the end onto the goal, which keeps the limb's
swivel plane as it was. Out of reach, the limb points at the goal, stretched or folded as far
as it goes. A goal counts as reached only where the end actually lands on it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.kinematics.components import ARRAYS
from aohm.kinematics.dls import REACHED
from aohm.kinematics.triangle import triangle
from aohm.model.rotation import axis_angle


@dataclass
class TwoBone:
    """World rotations to apply: ``bend`` (N, 3, 3) about the middle joint, then ``swing``
    (N, 3, 3) about the upper joint; where the end lands and whether that is the goal."""

    bend: np.ndarray
    swing: np.ndarray
    achieved: np.ndarray  # (N, 3)
    reached: np.ndarray  # (N,) bool: in reach and |achieved − goal| ≤ REACHED
    distance: np.ndarray  # (N,) goal distance from the upper joint


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _perpendicular(d):
    """A unit vector perpendicular to each unit direction d (N, 3)."""
    e = np.where((np.abs(d[:, 0]) < 0.9)[:, None], [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    return _unit(np.cross(d, e))


def shortest_rotations(p, q) -> np.ndarray:
    """The rotations (N, 3, 3) of least angle taking directions p onto q (N, 3): identity where
    they agree, a half turn about a perpendicular where they are opposite."""
    p, q = _unit(p), _unit(q)
    axis = np.cross(p, q)
    s = np.linalg.norm(axis, axis=-1)
    c = np.sum(p * q, axis=-1)
    parallel = s < 1e-15
    safe = np.where(parallel[:, None], _perpendicular(p), axis)
    return axis_angle(safe, np.where(parallel, np.where(c > 0, 0.0, np.pi), np.arctan2(s, c)))


def solve_two_bone(upper, middle, end, middle_x, upper_length, lower_length, goals) -> TwoBone:
    """Put the end joint on ``goals`` (N, 3): world positions (N, 3) of the three joints and the
    middle joint's world x axis (N, 3), segment lengths (scalars or (N,))."""
    upper, middle, end, goals = (np.asarray(x, float).reshape(-1, 3) for x in (upper, middle, end, goals))
    middle_x = np.asarray(middle_x, float).reshape(-1, 3)
    la, lb = upper_length, lower_length
    u, v = upper - middle, end - middle
    to_goal = goals - upper
    d_goal = np.linalg.norm(to_goal, axis=-1)
    lo, hi = np.abs(la - lb), la + lb
    in_reach = (d_goal <= hi + 1e-9) & (d_goal >= lo - 1e-9)
    d = np.clip(d_goal, lo, hi)
    flex, _ = triangle(la, lb, d, ARRAYS)  # the half-angle forms: exact when straight or folded
    want = np.pi - flex  # the angle at the middle joint between the segments
    normal = np.cross(u, v)
    n = np.linalg.norm(normal, axis=-1)
    straight = n < 1e-9 * la * lb
    if straight.any():
        # the straight limb bends about the middle joint's −x, less its part along the limb
        along = _unit(v[straight])
        left = -middle_x[straight]
        left = left - np.sum(left * along, axis=-1, keepdims=True) * along
        size = np.linalg.norm(left, axis=-1)
        left = np.where((size > 1e-6)[:, None], left, _perpendicular(along))
        normal = normal.copy()
        normal[straight] = left
    now = np.arctan2(n, np.sum(u * v, axis=-1))
    bend = axis_angle(normal, want - now)
    bent = middle + np.einsum("nij,nj->ni", bend, v)
    far = d_goal > 1e-12
    swing = np.broadcast_to(np.eye(3), (len(goals), 3, 3)).copy()
    if far.any():
        swing[far] = shortest_rotations(bent[far] - upper[far], to_goal[far])
    achieved = upper + np.einsum("nij,nj->ni", swing, bent - upper)
    reached = in_reach & (np.linalg.norm(achieved - goals, axis=-1) <= REACHED)
    return TwoBone(bend, swing, achieved, reached, d_goal)


__all__ = ["TwoBone", "solve_two_bone", "shortest_rotations"]
