"""Keeping inbetweens inside the joint limits (DESIGN.md section 3, "Joint limits").

Linear interpolation between two in-limit keys can cut across a non-convex limit polygon,
and splines overshoot. Every interpolated state is tested with ``limit_mask``; one that is
outside is moved to the nearest point of the limit patch (``JointLimits.clamp``: the
polygon's nearest boundary point, then the ranges). Where that alternating projection does
not land inside (a polygon corner that also meets a range), the state is pulled back along
the straight line towards an in-limit anchor — the nearer key-frame's state, or the rest
state — to the last point inside, found by bisection: a state is never left outside.
"""

from __future__ import annotations

import numpy as np

from aohm.interp.angles import nearest_branch, wrapped_dofs
from aohm.model.pose import limit_mask
from aohm.model.skeleton import Skeleton

BISECTION_STEPS = 40


def fix_missing_dofs(skeleton: Skeleton, angles: np.ndarray) -> None:
    """Degrees of freedom a joint lacks (φ of a flexion joint, ψ without twist) stay at rest."""
    fixed = ~skeleton.free
    angles[..., fixed] = skeleton.rest_state[fixed]


def bring_inside(skeleton: Skeleton, angles: np.ndarray, anchors: np.ndarray,
                 frames: np.ndarray | None = None) -> np.ndarray:
    """Correct ``angles`` (F, J, 3) in place; return the (F, J) mask of corrected states.

    ``anchors`` (F, J, 3) are in-limit states to fall back towards (the nearer key-frame);
    ``frames`` (F,) bool limits the check to some frames (the inbetweens; keys are kept).
    """
    fix_missing_dofs(skeleton, angles)
    outside = ~limit_mask(skeleton, angles)
    if frames is not None:
        outside &= frames[:, None]
    if not outside.any():
        return outside
    for j in np.flatnonzero(outside.any(axis=0)):
        rows = np.flatnonzero(outside[:, j])
        lim = skeleton.limits[j]
        free = skeleton.free[j]
        state = lim.clamp(angles[rows, j])
        state[:, ~free] = skeleton.rest_state[j, ~free]
        still = ~lim.inside(state)
        if still.any():
            state[still] = _pull_back(skeleton, j, state[still], anchors[rows[still], j])
        angles[rows, j] = state
    return outside


def _pull_back(skeleton: Skeleton, j: int, states: np.ndarray, anchors: np.ndarray) -> np.ndarray:
    lim = skeleton.limits[j]
    rest = skeleton.rest_state[j]
    anchors = np.array(anchors, float)
    bad_anchor = ~lim.inside(anchors)
    anchors[bad_anchor] = rest
    target = np.where(wrapped_dofs(skeleton)[j], nearest_branch(states, anchors), states)
    lo = np.zeros(len(states))        # fraction of the way from anchor to target known inside
    hi = np.ones(len(states))
    for _ in range(BISECTION_STEPS):
        mid = (lo + hi) / 2
        ok = lim.inside(anchors + mid[:, None] * (target - anchors))
        lo = np.where(ok, mid, lo)
        hi = np.where(ok, hi, mid)
    out = anchors + lo[:, None] * (target - anchors)
    out[:, ~skeleton.free[j]] = rest[~skeleton.free[j]]
    return out
