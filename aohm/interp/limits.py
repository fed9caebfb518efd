"""Keeping inbetweens inside the joint limits (docs/design.md section 3, "Joint limits").

Linear interpolation between two in-limit keys can cut across a non-convex limit polygon,
and splines overshoot. Every interpolated state is tested with ``limit_mask``; one that is
outside is moved to the nearest point of the limit patch (the polygon's nearest boundary
point, then the ranges). Where that projection does not land inside (a polygon corner that
also meets a range), the state is pulled back along the straight line towards an in-limit
anchor — the nearer key-frame's state, or the rest state — to the last point inside, found by
bisection: a state is never left outside. The correction itself is the model's
(``aohm.model.pose.into_limits``), shared with the least-squares solver.
"""

from __future__ import annotations

import numpy as np

from aohm.model.limit_table import limit_table
from aohm.model.pose import into_limits, limit_mask
from aohm.model.skeleton import Skeleton


def fix_missing_dofs(skeleton: Skeleton, angles: np.ndarray) -> None:
    """Degrees of freedom a joint lacks (φ of a flexion joint, ψ without twist) stay at rest."""
    fixed = ~skeleton.free
    angles[..., fixed] = skeleton.rest_state[fixed]


def bring_inside(
    skeleton: Skeleton, angles: np.ndarray, anchors: np.ndarray, known: np.ndarray | None = None
) -> np.ndarray:
    """Correct ``angles`` (F, J, 3) in place; return the (F, J) mask of corrected states.

    ``anchors`` (F, J, 3) are in-limit states to fall back towards (the nearer key-frame);
    ``known`` (F, J), where True, marks states already tested inside (they are not again).
    """
    fix_missing_dofs(skeleton, angles)
    if known is None:
        outside = ~limit_mask(skeleton, angles)
    else:
        # the states not known inside, every joint's at once (one pass, not a test per joint)
        outside = np.zeros(angles.shape[:2], bool)
        rows, joints = np.nonzero(~known)
        if len(rows):
            outside[rows, joints] = ~limit_table(skeleton).inside_pairs(angles[rows, joints], joints)
    if not outside.any():
        return outside
    for j in np.flatnonzero(outside.any(axis=0)).tolist():
        rows = np.flatnonzero(outside[:, j])
        angles[rows, j] = into_limits(skeleton, j, angles[rows, j], anchors[rows, j])
    return outside
