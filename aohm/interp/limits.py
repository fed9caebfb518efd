"""Keeping inbetweens inside the joint limits (DESIGN.md section 3, "Joint limits").

Linear interpolation between two in-limit keys can cut across a non-convex limit polygon,
and splines overshoot. Every interpolated state is tested with ``limit_mask``; one that is
outside is moved to the nearest point of the limit patch (the polygon's nearest boundary
point, then the ranges, as ``JointLimits.clamp`` does). Where that projection does
not land inside (a polygon corner that also meets a range), the state is pulled back along
the straight line towards an in-limit anchor — the nearer key-frame's state, or the rest
state — to the last point inside, found by bisection: a state is never left outside.
"""

from __future__ import annotations

import numpy as np

from aohm.interp.angles import nearest_branch, wrapped_dofs
from aohm.model.rotation import direction, polar_angles
from aohm.model.pose import joint_limit_mask, limit_mask
from aohm.model.skeleton import Skeleton

BISECTION_STEPS = 40
#: Corrected directions are put this far (radians, ≈ 6e-7°) inside the polygon's boundary.
INWARD = 1e-8


def fix_missing_dofs(skeleton: Skeleton, angles: np.ndarray) -> None:
    """Degrees of freedom a joint lacks (φ of a flexion joint, ψ without twist) stay at rest."""
    fixed = ~skeleton.free
    angles[..., fixed] = skeleton.rest_state[fixed]


def bring_inside(skeleton: Skeleton, angles: np.ndarray, anchors: np.ndarray) -> np.ndarray:
    """Correct ``angles`` (F, J, 3) in place; return the (F, J) mask of corrected states.

    ``anchors`` (F, J, 3) are in-limit states to fall back towards (the nearer key-frame).
    """
    fix_missing_dofs(skeleton, angles)
    outside = ~limit_mask(skeleton, angles)
    if not outside.any():
        return outside
    for j in np.flatnonzero(outside.any(axis=0)):
        rows = np.flatnonzero(outside[:, j])
        state = nearest_inside(skeleton, j, angles[rows, j])
        still = ~joint_limit_mask(skeleton, j, state, strict=True)
        if still.any():
            state[still] = _pull_back(skeleton, j, state[still], anchors[rows[still], j])
        angles[rows, j] = state
    return outside


def nearest_inside(skeleton: Skeleton, j: int, states: np.ndarray) -> np.ndarray:
    """Nearest point of joint j's limit patch to each state (N, 3): polygon, then ranges.

    The polygon's nearest boundary point is the nearest point on any of its arcs; θ/φ ranges
    and the ψ range are then clamped. ψ is independent of the swing, so for a polygon plus a
    twist range (the default figure's joints) this is the exact nearest state.
    """
    lim = skeleton.limits[j]
    s = np.array(states, float)
    if lim.polygon is not None:
        d = direction(np.radians(s[:, 0]), np.radians(s[:, 1]))
        out = np.flatnonzero(~lim.polygon.contains_directions(d))
        if len(out):
            q = d[out]
            best = lim.polygon.nearest_boundary_point(q)
            # a hair (INWARD rad) towards the pole: strictly inside, not on the boundary line
            towards = np.array([0.0, 0.0, 1.0]) - best[:, 2:3] * best
            norm = np.linalg.norm(towards, axis=1, keepdims=True)
            best = np.where(norm > 1e-12, best + INWARD * towards / np.where(norm > 1e-12, norm, 1.0), best)
            best /= np.linalg.norm(best, axis=1, keepdims=True)
            t, p = polar_angles(best)
            s[out, 0], s[out, 1] = np.degrees(t), nearest_branch(np.degrees(p), s[out, 1])
    for k, rng in enumerate(lim.ranges):
        if rng is not None:
            s[:, k] = rng.clamp(s[:, k])
    fixed = ~skeleton.free[j]
    s[:, fixed] = skeleton.rest_state[j, fixed]
    return s


def _pull_back(skeleton: Skeleton, j: int, states: np.ndarray, anchors: np.ndarray) -> np.ndarray:
    rest = skeleton.rest_state[j]
    anchors = np.array(anchors, float)
    bad_anchor = ~joint_limit_mask(skeleton, j, anchors, strict=True)
    anchors[bad_anchor] = rest
    target = np.where(wrapped_dofs(skeleton)[j], nearest_branch(states, anchors), states)
    lo = np.zeros(len(states))        # fraction of the way from anchor to target known inside
    hi = np.ones(len(states))
    for _ in range(BISECTION_STEPS):
        mid = (lo + hi) / 2
        ok = joint_limit_mask(skeleton, j, anchors + mid[:, None] * (target - anchors), strict=True)
        lo = np.where(ok, mid, lo)
        hi = np.where(ok, hi, mid)
    out = anchors + lo[:, None] * (target - anchors)
    out[:, ~skeleton.free[j]] = rest[~skeleton.free[j]]
    return out
