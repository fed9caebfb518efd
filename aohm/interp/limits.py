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

import functools

import numpy as np

from aohm.interp.angles import nearest_branch, wrapped_dofs
from aohm.model.limits import BOUNDARY_TOLERANCE
from aohm.model.rotation import direction, polar_angles
from aohm.model.skeleton import Skeleton

BISECTION_STEPS = 40
#: Corrected directions are put this far (radians, ≈ 6e-7°) inside the polygon's boundary.
INWARD = 1e-8


@functools.lru_cache(maxsize=256)
def _sectors(polygon) -> tuple[np.ndarray, np.ndarray]:
    """Azimuth sectors of a limit polygon and the edges spanning each.

    A minor great-circle arc that misses the pole sweeps its azimuths monotonically, less than
    180°, and meets each meridian half-plane at most once. Cutting the azimuth circle at the
    vertices' azimuths gives sectors [s_k, s_k+1) in each of which the same edges are met.
    Returns the sorted cut azimuths (S,) and the edges' circle normals per sector (S, M, 3),
    zero-padded (a zero normal never counts as a crossing).
    """
    a, b = polygon.edges
    az_a = np.arctan2(a[:, 1], a[:, 0])
    az_b = np.arctan2(b[:, 1], b[:, 0])
    cuts = np.unique(az_a)
    mids = (cuts + np.diff(np.append(cuts, cuts[0] + 2 * np.pi)) / 2)
    span = (az_b - az_a + np.pi) % (2 * np.pi) - np.pi             # signed sweep, |span| < π
    lo = np.where(span >= 0, az_a, az_b)
    covers = ((mids[:, None] - lo[None]) % (2 * np.pi)) < np.abs(span)[None]   # (S, E)
    normals = np.cross(a, b)
    m = max(int(covers.sum(axis=1).max()), 1)
    table = np.zeros((len(cuts), m, 3))
    for k in range(len(cuts)):
        e = np.flatnonzero(covers[k])
        table[k, :len(e)] = normals[e]
    return cuts, table


@functools.lru_cache(maxsize=256)
def _edge_frames(polygon) -> tuple[np.ndarray, ...]:
    a, b = polygon.edges
    n = np.cross(a, b)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    return a, b, n, np.cross(n, a), np.cross(b, n)


def boundary_distance(polygon, dirs: np.ndarray) -> np.ndarray:
    """Angular distance (radians) of unit vectors (N, 3) to the polygon's boundary.

    As ``SphericalPolygon.boundary_distance``, all edges at once: the foot of the perpendicular
    from q on an edge's great circle lies within the arc a→b exactly when q·(n×a) ≥ 0 and
    q·(b×n) ≥ 0 (n the unit normal), then the distance is |asin(q·n)|; else the nearer end.
    """
    a, b, n, na, bn = _edge_frames(polygon)
    qn = dirs @ n.T
    within = (dirs @ na.T >= 0) & (dirs @ bn.T >= 0)
    # angles to the vertices by atan2(|q × a|, q · a): arccos loses half the digits near 0
    to_a = np.arctan2(np.linalg.norm(np.cross(dirs[:, None], a[None]), axis=-1), dirs @ a.T)
    ends = np.minimum(to_a, np.roll(to_a, -1, axis=1))              # edge k ends at vertex k + 1
    d = np.where(within, np.abs(np.arcsin(np.clip(qn, -1.0, 1.0))), ends)
    return d.min(axis=1)


def nearest_boundary_point(polygon, dirs: np.ndarray) -> np.ndarray:
    """Nearest point of the polygon's boundary to each unit vector (N, 3), all edges at once.

    On each edge: the foot of the perpendicular on its great circle when that lies within the
    arc (the test of :func:`boundary_distance`), else the nearer end (``nearest_on_arc``).
    """
    a, b, n, na, bn = _edge_frames(polygon)
    foot = dirs[:, None, :] - (dirs @ n.T)[..., None] * n[None]         # (N, E, 3)
    size = np.linalg.norm(foot, axis=-1, keepdims=True)
    foot = foot / np.where(size > 1e-15, size, 1.0)
    within = (dirs @ na.T >= 0) & (dirs @ bn.T >= 0) & (size[..., 0] > 1e-15)
    end = np.where(((dirs @ a.T) >= (dirs @ b.T))[..., None], a[None], b[None])
    cands = np.where(within[..., None], foot, end)
    pick = np.argmax(np.einsum("nei,ni->ne", cands, dirs), axis=1)
    return cands[np.arange(len(dirs)), pick]


def polygon_inside(polygon, dirs: np.ndarray, tol: float = BOUNDARY_TOLERANCE) -> np.ndarray:
    """Inside test of a limit polygon for (N, 3) unit vectors in its limit frame.

    The crossing-parity test of DESIGN.md (the arc from the pole to q against the edges),
    counted per azimuth sector: q is beyond an edge met by its meridian when q and the pole
    lie on opposite sides of the edge's great circle. Sectors are half-open, so a direction
    exactly on a vertex's meridian is counted once — ``SphericalPolygon.contains`` counts no
    crossing there and calls e.g. (θ 30°, φ 0°) inside a wrist polygon with its vertex at
    (20°, 0°); this test does not. Directions within ``BOUNDARY_TOLERANCE`` of the boundary
    count as inside, as there.
    """
    cuts, table = _sectors(polygon)
    az = np.arctan2(dirs[:, 1], dirs[:, 0])
    k = (np.searchsorted(cuts, az, side="right") - 1) % len(cuts)
    n = table[k]                                                    # (N, M, 3)
    side = np.einsum("nmi,ni->nm", n, dirs) * n[:, :, 2]
    inside = (np.count_nonzero(side < 0, axis=1) % 2 == 0) & (dirs[:, 2] > -1 + 1e-12)
    out = np.flatnonzero(~inside)
    if len(out) and tol > 0:
        inside[out] = boundary_distance(polygon, dirs[out]) <= tol
    return inside


def joint_inside(skeleton: Skeleton, j: int, states, strict: bool = False) -> np.ndarray:
    """(N,) bool: states (N, 3) of joint j inside its limits and at rest on missing DOFs.

    ``strict`` drops the polygon's tolerance band: a corrected state must be inside by the
    crossing count itself, so that every inside test (this one, the core's) agrees on it."""
    s = np.asarray(states, float).reshape(-1, 3)
    lim = skeleton.limits[j]
    fixed = ~skeleton.free[j]
    ok = np.all(~fixed | (np.abs(s - skeleton.rest_state[j]) < 1e-9), axis=-1)
    for k, rng in enumerate(lim.ranges):
        if rng is not None:
            inside = rng.contains(s[:, k], 1e-9)
            if k == 1:  # on the pole every meridian meets: φ is undefined there
                inside |= np.abs(np.sin(np.radians(s[:, 0]))) < 1e-12
            ok &= inside
    if lim.polygon is not None:
        rows = np.flatnonzero(ok)
        ok[rows] = polygon_inside(lim.polygon, direction(np.radians(s[rows, 0]), np.radians(s[rows, 1])),
                                  0.0 if strict else BOUNDARY_TOLERANCE)
    return ok


def inside_mask(skeleton: Skeleton, angles) -> np.ndarray:
    """(..., J) bool: which states of ``angles`` (..., J, 3) lie inside their joint limits.

    ``aohm.model.pose.limit_mask``'s question, answered several times faster (inbetweening
    checks every state of every frame: a 1000-frame film in a few ms) and exactly on vertex
    meridians (see :func:`polygon_inside`).
    """
    a = np.asarray(angles, float)
    flat = a.reshape(-1, len(skeleton), 3)
    ok = np.stack([joint_inside(skeleton, j, flat[:, j]) for j in range(len(skeleton))], axis=1)
    return ok.reshape(a.shape[:-1])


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
    outside = ~inside_mask(skeleton, angles)
    if frames is not None:
        outside &= frames[:, None]
    if not outside.any():
        return outside
    for j in np.flatnonzero(outside.any(axis=0)):
        rows = np.flatnonzero(outside[:, j])
        state = nearest_inside(skeleton, j, angles[rows, j])
        still = ~joint_inside(skeleton, j, state, strict=True)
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
        out = np.flatnonzero(~polygon_inside(lim.polygon, d))
        if len(out):
            q = d[out]
            best = nearest_boundary_point(lim.polygon, q)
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
    bad_anchor = ~joint_inside(skeleton, j, anchors, strict=True)
    anchors[bad_anchor] = rest
    target = np.where(wrapped_dofs(skeleton)[j], nearest_branch(states, anchors), states)
    lo = np.zeros(len(states))        # fraction of the way from anchor to target known inside
    hi = np.ones(len(states))
    for _ in range(BISECTION_STEPS):
        mid = (lo + hi) / 2
        ok = joint_inside(skeleton, j, anchors + mid[:, None] * (target - anchors), strict=True)
        lo = np.where(ok, mid, lo)
        hi = np.where(ok, hi, mid)
    out = anchors + lo[:, None] * (target - anchors)
    out[:, ~skeleton.free[j]] = rest[~skeleton.free[j]]
    return out
