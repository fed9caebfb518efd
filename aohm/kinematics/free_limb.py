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
from aohm.model.pose import Pose
from aohm.model.rotation import axis_angle, swing_twist_angles
from aohm.model.skeleton import Skeleton


@dataclass(frozen=True)
class FreeLimb:
    upper: int
    middle: int
    end: int


def free_limb_of(skeleton: Skeleton, joint: int) -> FreeLimb | None:
    """The free two-segment limb ending at ``joint``, or None (limited or fewer joints)."""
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


def _shortest(a, b) -> np.ndarray:
    """The rotation of least angle taking direction a onto direction b."""
    a = a / np.linalg.norm(a)
    b = b / np.linalg.norm(b)
    axis = np.cross(a, b)
    s, c = np.linalg.norm(axis), float(a @ b)
    if s < 1e-15:
        if c > 0:
            return np.eye(3)
        perp = np.cross(a, [1.0, 0, 0]) if abs(a[0]) < 0.9 else np.cross(a, [0, 1.0, 0])
        return axis_angle(perp, np.pi)
    return axis_angle(axis, np.arctan2(s, c))


def _state(skeleton: Skeleton, j: int, local: np.ndarray) -> np.ndarray:
    """(θ, φ, ψ) degrees of a local joint rotation: R = L·S·C, so S = Lᵀ·R·Cᵀ."""
    s = skeleton.limit_frames[j].T @ local @ skeleton.rest_correction[j].T
    return np.degrees(np.array(swing_twist_angles(s), float))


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
        return None, (f"too far by {d - la - lb:.4g} cm: the goal is {d:.4g} cm from {names[iu]}, "
                      f"the {names[iu]}-{names[im]}-{names[ie]} limb reaches {la + lb:.4g} cm")
    if d < abs(la - lb) - 1e-9:
        return None, f"too close by {abs(la - lb) - d:.4g} cm: the limb cannot fold nearer to {names[iu]}"
    d = min(max(d, abs(la - lb)), la + lb)
    u, v = s_ - e_, t_ - e_
    want = np.arccos(np.clip((la * la + lb * lb - d * d) / (2 * la * lb), -1.0, 1.0))
    normal = np.cross(u, v)
    if np.linalg.norm(normal) < 1e-9 * la * lb:  # a straight limb bends about its own x axis
        normal = w[im][:, 0]
    now = np.arctan2(np.linalg.norm(np.cross(u, v)), u @ v)
    bend = axis_angle(normal, want - now)
    end_bent = e_ + bend @ v
    if np.linalg.norm(g - s_) < 1e-12:
        swing = np.eye(3)
    else:
        swing = _shortest(end_bent - s_, g - s_)
    axis = g - s_
    if isinstance(swivel, (int, float)) and not isinstance(swivel, bool):
        swing = axis_angle(axis, np.radians(swivel)) @ swing
    elif isinstance(swivel, np.ndarray) and np.linalg.norm(axis) > 1e-12:  # a pole target
        n = axis / np.linalg.norm(axis)
        mid = swing @ (e_ - s_)
        want_dir = swivel - s_
        a = mid - (mid @ n) * n
        b = want_dir - (want_dir @ n) * n
        if np.linalg.norm(a) > 1e-9 and np.linalg.norm(b) > 1e-9:
            swing = axis_angle(n, np.arctan2(np.cross(a, b) @ n, a @ b)) @ swing
    parent_w = w[skeleton.parents[iu]] if skeleton.parents[iu] >= 0 else np.eye(3)
    new_wu = swing @ w[iu]
    new_wm = swing @ bend @ w[im]
    out = pose.copy()
    out.angles[iu] = _state(skeleton, iu, parent_w.T @ new_wu)
    out.angles[im] = _state(skeleton, im, new_wu.T @ new_wm)
    return out, None
