"""Two-segment reach for *free* limbs: both joints full 3-degree-of-freedom joints without limits.

Imported captures (BVH) give every joint three rotation channels and no limits, so their
elbows and knees are not flexion joints and the analytic reach of ``aohm.kinematics.reach``
(which needs the middle joint's bending plane) does not apply. Without limits the problem is
the classic two-bone one: the middle joint's inner angle from the law of cosines, bent in
the plane the limb already lies in, then the upper joint turned by the shortest rotation
that takes the end onto the goal — the pose closest to the current one. The swivel about the
upper-joint→goal axis can then be set by an angle (from that closest solution) or a pole
target (the middle joint turned towards it).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.kinematics.fk import forward_pose
from aohm.kinematics.swivel import SwivelCircle
from aohm.kinematics.swivel_policy import ANGLE, POLE, SwivelPolicy
from aohm.kinematics.two_bone import solve_two_bone
from aohm.model.pose import Pose
from aohm.model.rotation import axis_angle, joint_states
from aohm.model.skeleton import Skeleton


@dataclass(frozen=True)
class FreeLimb:
    upper: int
    middle: int
    end: int


def free_limb_ending_at(skeleton: Skeleton, joint: int) -> FreeLimb | None:
    """The free two-segment limb ending at joint number ``joint`` (an index), or None (limited
    or fewer joints). Beside it, by what they take: ``aohm.kinematics.limb.limb_of`` (the
    analytic limb ending at a joint named) and ``aohm.interp.legs.leg_of_effector`` (the limb
    stage 2 moves for an end-effector number)."""
    p = int(skeleton.parents[joint])
    if p <= 0:
        return None
    gp = int(skeleton.parents[p])
    if gp < 0:
        return None
    for k in (gp, p):
        lim = skeleton.limits[k]
        if not skeleton.free[k].all() or any(r is not None for r in lim.ranges) or lim.polygon is not None:
            return None
    if np.linalg.norm(skeleton.offsets[p]) < 1e-9 or np.linalg.norm(skeleton.offsets[joint]) < 1e-9:
        return None
    return FreeLimb(gp, p, int(joint))


def solve_free_limb(skeleton: Skeleton, pose: Pose, limb: FreeLimb, goal, swivel="closest"):
    """(new pose or None, reason): put the limb's end joint on ``goal`` (world cm)."""
    posed = forward_pose(skeleton, pose)
    p, w = posed.positions, posed.rotations
    iu, im, ie = limb.upper, limb.middle, limb.end
    s_, e_, t_ = p[iu], p[im], p[ie]
    la, lb = np.linalg.norm(e_ - s_), np.linalg.norm(t_ - e_)
    g = np.asarray(goal, float)
    d = np.linalg.norm(g - s_)
    names = skeleton.names
    if d > la + lb + 1e-9:
        return None, (
            f"too far by {d - la - lb:.4g} cm: the goal is {d:.4g} cm from {names[iu]}, "
            f"the {names[iu]}-{names[im]}-{names[ie]} limb reaches {la + lb:.4g} cm"
        )
    if d < abs(la - lb) - 1e-9:
        return None, f"too close by {abs(la - lb) - d:.4g} cm: the limb cannot fold nearer to {names[iu]}"
    # without limits every swivel is feasible: the widest feasible interval is the whole
    # circle, so "largest" has no middle to pick and keeps the closest pose, as "closest" does
    policy = SwivelPolicy.parse(swivel, 1)
    tb = solve_two_bone(s_, e_, t_, w[im][:, 0], la, lb, g)
    if not tb.reached[0]:
        miss = float(np.linalg.norm(tb.achieved[0] - g))
        return None, f"the two-bone solve of {names[iu]}-{names[im]}-{names[ie]} misses the goal by {miss:.4g} cm"
    bend, swing = tb.bend[0], tb.swing[0]
    axis = g - s_
    if policy.kind == ANGLE and np.linalg.norm(axis) > 1e-12:
        swing = axis_angle(axis, np.radians(policy.angle())) @ swing
    elif policy.kind == POLE and np.linalg.norm(axis) > 1e-12:  # the middle joint turned towards it
        n = axis / np.linalg.norm(axis)
        mid = swing @ (e_ - s_)
        want_dir = policy.pole() - s_
        a = mid - (mid @ n) * n
        b = want_dir - (want_dir @ n) * n
        if np.linalg.norm(a) > 1e-9 and np.linalg.norm(b) > 1e-9:
            swing = axis_angle(n, np.arctan2(np.cross(a, b) @ n, a @ b)) @ swing
    parent_w = w[skeleton.parents[iu]] if skeleton.parents[iu] >= 0 else np.eye(3)
    new_wu = swing @ w[iu]
    new_wm = swing @ bend @ w[im]
    out = pose.copy()
    out.angles[iu] = joint_states(skeleton, iu, parent_w.T @ new_wu)
    out.angles[im] = joint_states(skeleton, im, new_wu.T @ new_wm)
    return out, None


def free_swivel_circle(skeleton: Skeleton, pose: Pose, joint: int):
    """The middle joint's circle for an unlimited limb as ``pose`` holds it (an imported
    capture's elbow or knee while its hand or foot is dragged): about the upper joint → end
    axis, through the middle joint, every swivel feasible (no limits), α = 0 where the middle
    joint is now. None when ``joint`` ends no free limb or the limb is straight."""
    limb = free_limb_ending_at(skeleton, joint)
    if limb is None:
        return None
    pos = forward_pose(skeleton, pose).positions
    u, m, e = pos[limb.upper], pos[limb.middle], pos[limb.end]
    d = e - u
    dist = float(np.linalg.norm(d))
    if dist < 1e-9:
        return None
    axis = d / dist
    rel = m - u
    along = float(rel @ axis)
    perp = rel - along * axis
    radius = float(np.linalg.norm(perp))
    if radius < 1e-9 * max(dist, 1.0):
        return None
    e1 = perp / radius
    e2 = np.cross(axis, e1)
    whole = [(-np.pi, np.pi)]
    return SwivelCircle(
        centre=u + along * axis,
        axis=axis,
        radius=radius,
        e1=e1,
        e2=e2,
        feasible=whole,
        blocked=[],
        twist_ok=whole,
        patch_ok=whole,
        reason=None,
        current=0.0,
    )
