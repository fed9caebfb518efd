"""Stage 1 in rotation space: slerp and the C1 rotation spline (beyond the thesis's eq. 5).

Interpolating θ, φ, ψ as numbers (eq. 5, ``--mode linear``) moves a segment through the
(θ, φ) rectangle: from φ = −8° to φ = −161° the thigh swings out sideways on the way, and a
leg can cross the other. Here each joint is interpolated in the space its limits live in:

* a *limited spherical* joint (a polygon or a θ/φ range: the default figure's hips,
  shoulders, ...) as its swing and twist: the segment's direction d = S·z on the sphere and the
  twist ψ about it as a number. In ``slerp`` the direction moves on the great circle between
  its key directions — the arcs a limit polygon is made of, so it stays inside a convex patch —
  and ψ linearly. In ``spline`` d follows a C1 spherical Bézier spline through the key
  directions (``aohm.interp.spherical``; between two keys, that is the great circle itself,
  at constant speed), and ψ a scalar spline;
* an *unlimited spherical* joint (the root's orientation, every joint of an imported capture),
  as its whole rotation: slerp of the quaternion, or a C1 Hermite curve through the key
  quaternions (signs aligned along the keys) put back on the unit sphere of R⁴;
* a *flexion* joint (elbow, knee: θ and ψ only, φ fixed) as numbers — already a rotation about
  one axis, so eq. 5 and the scalar spline are exact there.

The splines use Kochanek–Bartels tangents (``aohm.interp.splines``), auto-clamped in the
default mode: no channel overshoots a key, and a joint equal at two keys holds still. Where a
limited joint's great circle would leave its limit patch (a non-convex polygon, or key
directions nearly opposite), the swing goes the whole rotation's way or through the rest
direction instead, whichever stays inside (``_repair_swings``). Every
result is written on the branch (±θ, whole turns of φ, ψ) nearest the linear stage 1 value, so
the numbers stay continuous and inside plain ranges.
"""

from __future__ import annotations

import numpy as np

from aohm.interp.angles import nearest_swing
from aohm.interp.slerp import quaternion_matrices, quaternions, slerp
from aohm.interp.spherical import slerp_unit, sphere_spline
from aohm.model.limit_table import limit_table
from aohm.model.limits import nearest_branch
from aohm.model.pose import joint_limit_mask
from aohm.model.rotation import direction, polar_angles, swing_twist_angles
from aohm.model.skeleton import Skeleton


#: A swing that leaves its limit polygon by less than this (degrees) is only corrected.
SHALLOW_DEG = 3.0
#: Key directions this close to opposite (179°) have no great circle that is the short way.
ANTIPODAL_COS = float(np.cos(np.radians(179.0)))


def joint_kinds(skeleton: Skeleton) -> tuple[np.ndarray, np.ndarray]:
    """(swing (J,), whole (J,)) bool: spherical joints interpolated as swing + twist (they have
    a limit on their direction) and as whole rotations (no direction limit)."""
    spherical = skeleton.free[:, 1]
    limited = np.array(
        [lim.polygon is not None or lim.theta is not None or lim.phi is not None for lim in skeleton.limits], bool
    )
    return spherical & limited, spherical & ~limited


def _aligned(q: np.ndarray) -> np.ndarray:
    """Key quaternions (K, ..., 4) with signs flipped so each is on the near side of the last:
    q'_k = c_k q_k with c_k = c_k−1 · sign(q_k · q_k−1), a running product over the keys."""
    if len(q) < 2:
        return q.copy()
    step = np.where(np.sum(q[1:] * q[:-1], axis=-1) < 0, -1.0, 1.0)
    c = np.concatenate([np.ones((1,) + step.shape[1:]), np.cumprod(step, axis=0)])
    return q * c[..., None]


def _whole_path(q, gap, u, mode, frames_per_gap, tension, continuity, bias, clamp) -> np.ndarray:
    """Unit quaternions (F, S, 4) from aligned keys (K, S, 4): slerp, or the spherical spline."""
    if mode == "slerp":
        return slerp(q[gap], q[gap + 1], np.broadcast_to(u[:, None], (len(u), q.shape[1])))
    return sphere_spline(q, gap, u, frames_per_gap, tension, continuity, bias, clamp)


def _states_of(qi: np.ndarray, like: np.ndarray) -> np.ndarray:
    """(θ, φ, ψ) degrees (..., 3) of unit quaternions (..., 4), on the branch of ``like``."""
    th, ph, ps = (np.degrees(x) for x in swing_twist_angles(quaternion_matrices(qi)))
    th, ph = nearest_swing(th, ph, like[..., 0], like[..., 1])
    return np.stack([th, ph, nearest_branch(ps, like[..., 2])], axis=-1)


def rotation_stage1(
    skeleton: Skeleton,
    key_angles: np.ndarray,
    linear: np.ndarray,
    gap: np.ndarray,
    u: np.ndarray,
    mode: str,
    frames_per_gap: np.ndarray,
    tension,
    continuity,
    bias,
    clamp: bool,
    inside: np.ndarray | None = None,
    joints: np.ndarray | None = None,
) -> np.ndarray:
    """States (F, J, 3) in degrees for ``mode`` "slerp" or "spline"; ``inside`` (F, J), when
    given, is set True for the limited swings found inside their limits on the way.

    key_angles (K, J, 3): the keys as given; linear (F, J, 3): eq. 5 on the unwrapped keys,
    whose branches the results take. Flexion joints: ``linear`` for slerp, the scalar spline
    for spline (the caller passes that as ``linear`` then, see ``interpolate_states``).
    ``joints`` (indices), when given: ``key_angles``, ``linear`` and ``inside`` hold only those
    joints' columns.
    """
    out = np.array(linear, float)
    swing, whole = joint_kinds(skeleton)
    at = np.arange(len(skeleton)) if joints is None else np.asarray(joints, int)
    swing, whole = swing[at], whole[at]
    if len(key_angles) < 2:
        return out
    spline = (mode, frames_per_gap, tension, continuity, bias, clamp)
    if whole.any():
        q = _aligned(quaternions(key_angles[:, whole]))  # (K, W, 4)
        out[:, whole] = _states_of(_whole_path(q, gap, u, *spline), out[:, whole])
    if swing.any():
        # limited joints: the direction on the sphere, the twist as a number
        a = np.radians(key_angles[:, swing])
        d = direction(a[..., 0], a[..., 1])  # (K, S, 3)
        if mode == "slerp":
            v = slerp_unit(d[gap], d[gap + 1], np.broadcast_to(u[:, None], (len(u), d.shape[1])))
        else:
            v = sphere_spline(d, gap, u, frames_per_gap, tension, continuity, bias, clamp)
        th, ph = (np.degrees(x) for x in polar_angles(v))
        lin = out[:, swing]
        th, ph = nearest_swing(th, ph, lin[..., 0], lin[..., 1])
        sw = np.stack([th, ph, lin[..., 2]], axis=-1)  # ψ: linear or spline
        ok = _repair_swings(skeleton, at[swing], key_angles[:, swing], d, gap, u, sw, spline)
        out[:, swing] = sw
        if inside is not None:
            inside[:, swing] = ok
    return out


def _repair_swings(skeleton, joints, key_states, d, gap, u, sw, spline) -> np.ndarray:
    """Where a limited joint's great-circle swing leaves its limits (or has no short way: key
    directions opposite), try other ways from key to key and keep, per gap, the one with the
    fewest frames outside, in place in ``sw`` (F, S, 3): the whole rotation's path, and a swing
    through a direction inside the patch — the rest direction, then the pole — reached at the
    time that splits the arc length. Vectorised over the gaps of each joint that need it.
    Returns (F, S): which of the resulting states are inside their joint's limits."""
    g_count = len(d) - 1
    cos = np.sum(d[:-1] * d[1:], axis=-1)  # (G, S)
    inner = (u > 0) & (u < 1)
    inside = np.zeros(sw.shape[:2], bool)
    at = np.flatnonzero(inner)  # the keys themselves are as the animator set them
    first = np.zeros((len(u), len(joints)), bool)  # every joint's swings tested at once
    first[at] = limit_table(skeleton).inside(sw[at], joints)
    for s, j in enumerate(joints):
        ok = first[:, s].copy()
        inside[:, s] = ok
        out = np.flatnonzero(~ok & inner)
        todo = np.zeros(g_count, bool)
        lim = skeleton.limits[j]
        if lim.polygon is not None and len(out):
            # a path that only grazes the patch (under SHALLOW_DEG outside) is left to the
            # correction after stage 1, a small and continuous move; a deep one is rerouted
            t, p = np.radians(sw[out, s, 0]), np.radians(sw[out, s, 1])
            deep = lim.polygon.boundary_distance(direction(t, p)) > np.radians(SHALLOW_DEG)
            for k, rng in enumerate((lim.theta, lim.phi)):  # (ψ is linear between keys)
                if rng is not None:
                    deep |= ~rng.contains(sw[out, s, k])
            todo[gap[out[deep]]] = True
        else:
            todo[gap[out]] = True
        antipodal = cos[:, s] < ANTIPODAL_COS
        todo |= antipodal
        if not todo.any():
            continue
        rows = np.flatnonzero(todo[gap] & inner)
        g = gap[rows]
        plain = sw[rows, s]
        q = _aligned(quaternions(key_states[:, s][:, None]))  # (K, 1, 4)
        options = [plain, _states_of(_whole_path(q, g, u[rows], *spline)[:, 0], plain)]
        options += [_via(d[g, s], m, d[g + 1, s], u[rows], plain) for m in _inner_directions(skeleton, j)]
        stacked = np.stack(options)  # (O, R, 3)
        outside = ~joint_limit_mask(skeleton, j, stacked[1:].reshape(-1, 3)).reshape(len(options) - 1, -1)
        outside = np.concatenate([~ok[rows][None], outside])
        bad = np.stack([np.bincount(g[o], minlength=g_count) for o in outside]).astype(float)
        bad[0, antipodal] = np.inf  # no great circle there
        best = np.argmin(bad, axis=0)[g]  # (R,) option per row
        sw[rows, s] = stacked[best, np.arange(len(rows))]
        inside[rows, s] = ~outside[best, np.arange(len(rows))]
    return inside


def _inner_directions(skeleton, j):
    """Directions inside joint j's limit patch to route a swing through: rest, then the pole."""
    rest = np.radians(skeleton.rest_state[j])
    return [direction(rest[0], rest[1]), np.array([0.0, 0.0, 1.0])]


def _via(d0, m, d1, u, like) -> np.ndarray:
    """States (R, 3) swinging on great circles from d0 (R, 3) to m (3,) and on to d1 (R, 3),
    at constant speed (m reached at the fraction of the whole arc); θ, φ on the branch of
    ``like``, its ψ kept."""
    a0 = np.arccos(np.clip(d0 @ m, -1, 1))
    a1 = np.arccos(np.clip(d1 @ m, -1, 1))
    split = np.where(a0 + a1 > 1e-12, a0 / np.maximum(a0 + a1, 1e-12), 0.5)
    first = u < split
    t0 = np.clip(u / np.maximum(split, 1e-12), 0, 1)
    t1 = np.clip((u - split) / np.maximum(1 - split, 1e-12), 0, 1)
    mm = np.broadcast_to(m, d0.shape)
    v = np.where(first[:, None], slerp_unit(d0, mm, t0), slerp_unit(mm, d1, t1))
    th, ph = (np.degrees(x) for x in polar_angles(v))
    th, ph = nearest_swing(th, ph, like[:, 0], like[:, 1])
    return np.stack([th, ph, like[:, 2]], axis=-1)


def hold_equal_keys(
    key_angles: np.ndarray, key_roots: np.ndarray, gap: np.ndarray, angles: np.ndarray, roots: np.ndarray
) -> None:
    """A joint (or the root position) equal at both keys of a gap does not move in it: its key
    value is written into every frame of the gap, exactly (in place)."""
    hold_equal(key_angles, gap, angles)
    hold_equal(key_roots[:, None], gap, roots[:, None])


def hold_equal(key_values: np.ndarray, gap: np.ndarray, values: np.ndarray) -> None:
    """Per item (K, N, 3) → (F, N, 3): an item (a joint's state, a shift, the root) equal at
    both keys of a gap is its key value in every frame of the gap, exactly (in place)."""
    same = np.all(key_values[:-1] == key_values[1:], axis=-1)  # (G, N)
    rows, items = np.nonzero(same[gap])
    values[rows, items] = key_values[gap[rows], items]


__all__ = ["joint_kinds", "rotation_stage1", "hold_equal_keys", "hold_equal"]
