"""The figure's two legs, found by structure, not by name (stage 2's both-feet rule).

A leg is a hip–knee–ankle triple (U, M, E) of consecutive joints, hanging down from a hip at
or below the root in the rest pose, whose chain ends in an end-effector (the sole or the toe
end). The two legs are the two lowest such effectors on different hips. This finds LHIP/LKNEE/LANKLE of the
default figure, the same joints under any other names, and UpLeg/Leg/Foot of a mixamo capture
(whose planted point, ToeBase.end, is two segments past the ankle).

Two kinds of leg:

* *analytic* — ``aohm.kinematics.reach.limb_of`` accepts the triple (spherical + twist hip,
  flexion knee bending about the thigh) and the effector is the ankle's own end: the batched
  reach solver places the ankle inside the joint limits (thesis section 3.2.1);
* *free* — three joints with all of θ, φ, ψ free (an imported BVH: no flexion joints, no
  limits): :func:`two_bone` places the ankle by the law of cosines at the knee and one
  shortest rotation at the hip, which keeps the knee's swivel plane as it was.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from aohm.interp.angles import nearest_swing
from aohm.kinematics.reach import limb_of, reach_distance_range
from aohm.kinematics.two_bone import shortest_rotations, solve_two_bone
from aohm.model.limits import nearest_branch
from aohm.model.rotation import joint_rotations, joint_states
from aohm.model.skeleton import Skeleton, body_hub


@dataclass(frozen=True)
class Leg:
    effector: int  # effector index of the planted point
    upper: int  # hip
    middle: int  # knee
    end: int  # ankle
    analytic: bool  # solved by aohm.kinematics.reach (True) or by two_bone (False)
    upper_length: float
    lower_length: float
    chain: tuple[int, ...] = ()  # root .. the effector's joint: all that moves the planted point
    farthest: float | None = None  # farthest hip-to-ankle distance the knee's limits allow

    @property
    def reach(self) -> float:
        """Thigh + shank: the hip-to-ankle distance of the straight leg."""
        return self.upper_length + self.lower_length

    @property
    def max_reach(self) -> float:
        """The farthest the ankle gets from the hip (less than :attr:`reach` when the knee
        cannot straighten fully)."""
        return self.reach if self.farthest is None else self.farthest

    def at(self, joint: int) -> int:
        """Position of ``joint`` in :attr:`chain` (the axis of :func:`leg_pose`'s arrays)."""
        return self.chain.index(joint)


_LEGS: "weakref.WeakKeyDictionary[Skeleton, tuple]" = weakref.WeakKeyDictionary()


def legs(skeleton: Skeleton) -> tuple[Leg, Leg] | None:
    """The figure's two legs (lowest planted point first), or None when it has no such pair."""
    if skeleton not in _LEGS:
        _LEGS[skeleton] = (_find_legs(skeleton),)
    return _LEGS[skeleton][0]


def _free(sk: Skeleton, j: int) -> bool:
    return bool(sk.free[j].all() and not sk.flexion[j])


def _analytic_far(sk: Skeleton, j: int) -> float | None:
    """The farthest reach of the analytic limb ending at joint j, or None when there is none."""
    limb = limb_of(sk, sk.names[j])
    return None if limb is None else reach_distance_range(limb)[1]


def leg_of_effector(sk: Skeleton, e: int) -> Leg | None:
    """The two-segment limb ending at end-effector number ``e``: the analytic limb when the figure has
    one there, else the longest free hip-knee-ankle triple on the way to it (a capture's), or
    None."""
    j = int(sk.effector_joints[e])
    chain = sk.chain(sk.names[j])  # root .. j
    y = sk.rest_positions[:, 1]
    length = lambda a, b: float(np.linalg.norm(sk.rest_positions[b] - sk.rest_positions[a]))
    far = _analytic_far(sk, j) if len(chain) >= 4 else None
    if far is not None:
        u, m = chain[-3], chain[-2]
        return Leg(e, u, m, j, True, length(u, m), length(m, j), tuple(chain), far)
    best = None
    # a free triple anywhere below the root on the way to the effector; the longest is the leg
    # (thigh + shank, not shank + foot)
    for k in range(1, len(chain) - 2):
        u, m, a = chain[k], chain[k + 1], chain[k + 2]
        if not (_free(sk, u) and _free(sk, m) and _free(sk, a)):
            continue
        if sk.axis_child[u] != m or sk.axis_child[m] != a or not (y[a] < y[m] < y[u]):
            continue
        lu, ll = length(u, m), length(m, a)
        if best is None or lu + ll > best.reach:
            best = Leg(e, u, m, a, False, lu, ll, tuple(chain))
    return best


def _find_legs(sk: Skeleton) -> tuple[Leg, Leg] | None:
    root_y = sk.rest_positions[body_hub(sk), 1]
    ends = sk.rest_positions[sk.effector_joints] + sk.effector_offsets  # rest, parent frame = world
    order = np.argsort(ends[:, 1], kind="stable")
    found: list[Leg] = []
    for e in order:
        if ends[e, 1] >= root_y:
            break  # not hanging below the root
        leg = leg_of_effector(sk, int(e))
        # a leg hangs from the hip, at or below the root: arms hanging down are not legs
        if leg is None or sk.rest_positions[leg.upper, 1] > root_y or any(leg.upper == f.upper for f in found):
            continue
        found.append(leg)
        if len(found) == 2:
            return found[0], found[1]
    return None


# --- kinematics of one leg ---------------------------------------------------------------------


@dataclass
class LegPose:
    """World positions (N, C, 3) and rotations (N, C, 3, 3) of a leg's chain, and its effector."""

    positions: np.ndarray
    rotations: np.ndarray
    effector: np.ndarray


def leg_pose(sk: Skeleton, leg: Leg, roots, angles, shifts=None) -> LegPose:
    """Forward kinematics of the joints from the root to the planted point only: a leg of a
    55-joint capture is 5 of them, so stage 2 does not pay for the hands and the face.

    ``shifts`` (N, J, 3) or (J, 3) cm, optional: per-joint translations added to each joint's
    offset in its parent's frame, P_j = P_parent + W_parent · (offset_j + shift_j);
    None is no shift."""
    c = np.asarray(leg.chain)
    local = joint_rotations(sk, angles, c)  # R = L S S0ᵀ Lᵀ, (N, C, 3, 3)
    off = sk.offsets[c]
    if shifts is not None:
        off = off + np.asarray(shifts, float)[..., c, :]  # (C, 3) or (N, C, 3)
    n = len(local)
    w = np.empty((n, len(c), 3, 3))
    p = np.empty((n, len(c), 3))
    w[:, 0], p[:, 0] = local[:, 0], roots
    for k in range(1, len(c)):
        w[:, k] = w[:, k - 1] @ local[:, k]
        p[:, k] = p[:, k - 1] + (
            w[:, k - 1] @ off[k] if off.ndim == 2 else np.einsum("nab,nb->na", w[:, k - 1], off[:, k])
        )
    eff = p[:, -1] + w[:, -1] @ sk.effector_offsets[leg.effector]
    return LegPose(p, w, eff)


# --- the free two-bone solve ------------------------------------------------------------------


def _states(sk: Skeleton, j: int, local: np.ndarray, old: np.ndarray) -> np.ndarray:
    """Joint states (N, 3) degrees of local rotations R = L S S0ᵀ Lᵀ, on the branch of ``old``."""
    th, ph, ps = np.moveaxis(joint_states(sk, j, local), -1, 0)
    th, ph = nearest_swing(th, ph, old[:, 0], old[:, 1])
    return np.stack([th, ph, nearest_branch(ps, old[:, 2])], axis=-1)


def two_bone(sk: Skeleton, leg: Leg, roots, angles, goals, shifts=None):
    """Put the ankle of a free leg on ``goals`` (N, 3): (angles (N, J, 3), reached (N,) bool).

    ``aohm.kinematics.two_bone``: the knee's inner angle from the law of cosines, turned in the
    plane of thigh and shank (for a straight leg, about the knee's left axis), then the hip
    turned by the shortest rotation that takes the ankle onto the goal. Out of reach, the leg
    points at the goal, stretched or folded as far as it goes; ``reached`` is where the ankle
    lands on its goal. ``shifts``: as :func:`leg_pose`."""
    angles = np.array(angles, float)
    posed = leg_pose(sk, leg, roots, angles, shifts)
    iu, im, ie = leg.at(leg.upper), leg.at(leg.middle), leg.at(leg.end)
    p, w = posed.positions, posed.rotations
    lu, ll = leg.upper_length, leg.lower_length
    if shifts is not None:  # shifted knee or ankle: the segments as long as they are now
        lu = np.linalg.norm(p[:, im] - p[:, iu], axis=-1)
        ll = np.linalg.norm(p[:, ie] - p[:, im], axis=-1)
    tb = solve_two_bone(p[:, iu], p[:, im], p[:, ie], w[:, im, :, 0], lu, ll, goals)
    q1, q2 = tb.bend, tb.swing
    wp = w[:, iu - 1]  # the hip's parent (the chain's previous joint)
    local_u = np.swapaxes(wp, -1, -2) @ q2 @ w[:, iu]
    local_m = np.swapaxes(w[:, iu], -1, -2) @ q1 @ w[:, im]
    angles[:, leg.upper] = _states(sk, leg.upper, local_u, angles[:, leg.upper])
    angles[:, leg.middle] = _states(sk, leg.middle, local_m, angles[:, leg.middle])
    return angles, tb.reached


def turn_foot(sk: Skeleton, leg: Leg, roots, angles, planted, shifts=None):
    """Turn a free leg's ankle (shortest rotation) so its effector points at ``planted`` (N, 3);
    ``shifts``: as :func:`leg_pose`."""
    angles = np.array(angles, float)
    posed = leg_pose(sk, leg, roots, angles, shifts)
    im, ie = leg.at(leg.middle), leg.at(leg.end)
    a = posed.positions[:, ie]
    q = shortest_rotations(posed.effector - a, planted - a)
    local = np.swapaxes(posed.rotations[:, im], -1, -2) @ q @ posed.rotations[:, ie]
    angles[:, leg.end] = _states(sk, leg.end, local, angles[:, leg.end])
    return angles


__all__ = ["Leg", "LegPose", "leg_pose", "legs", "two_bone", "turn_foot"]
