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
from aohm.model.limits import nearest_branch
from aohm.model.pose import joint_limit_mask
from aohm.model.rotation import direction, polar_angles, swing_twist_angles
from aohm.model.skeleton import Skeleton


#: Key directions this close to opposite (179°) have no great circle that is the short way.
ANTIPODAL_COS = float(np.cos(np.radians(179.0)))


def joint_kinds(skeleton: Skeleton) -> tuple[np.ndarray, np.ndarray]:
    """(swing (J,), whole (J,)) bool: spherical joints interpolated as swing + twist (they have
    a limit on their direction) and as whole rotations (no direction limit)."""
    spherical = skeleton.free[:, 1]
    limited = np.array([lim.polygon is not None or lim.theta is not None or lim.phi is not None
                        for lim in skeleton.limits], bool)
    return spherical & limited, spherical & ~limited


def _aligned(q: np.ndarray) -> np.ndarray:
    """Key quaternions (K, S, 4) with signs flipped so each is on the near side of the last."""
    q = q.copy()
    for k in range(1, len(q)):     # per key, not per frame: K is small
        flip = np.sum(q[k] * q[k - 1], axis=-1) < 0
        q[k, flip] = -q[k, flip]
    return q


def rotation_stage1(skeleton: Skeleton, key_angles: np.ndarray, linear: np.ndarray,
                    gap: np.ndarray, u: np.ndarray, mode: str, frames_per_gap: np.ndarray,
                    tension, continuity, bias, clamp: bool) -> np.ndarray:
    """States (F, J, 3) in degrees for ``mode`` "slerp" or "spline".

    key_angles (K, J, 3): the keys as given; linear (F, J, 3): eq. 5 on the unwrapped keys,
    whose branches the results take. Flexion joints: ``linear`` for slerp, the scalar spline
    for spline (the caller passes that as ``linear`` then, see ``interpolate_states``).
    """
    out = np.array(linear, float)
    swing, whole = joint_kinds(skeleton)
    if len(key_angles) < 2:
        return out
    spherical = swing | whole
    if not spherical.any():
        return out
    # whole rotations: slerp of the quaternion, or the spherical spline through the key
    # quaternions (signs aligned along the keys)
    q = _aligned(quaternions(key_angles[:, spherical]))                   # (K, S, 4)
    if mode == "slerp":
        uu = np.broadcast_to(u[:, None], (len(u), int(spherical.sum())))
        qi = slerp(q[gap], q[gap + 1], uu)
    else:
        qi = sphere_spline(q, gap, u, frames_per_gap, tension, continuity, bias, clamp)
    th, ph, ps = (np.degrees(x) for x in swing_twist_angles(quaternion_matrices(qi)))
    lin = out[:, spherical]
    th, ph = nearest_swing(th, ph, lin[..., 0], lin[..., 1])
    rot = np.stack([th, ph, nearest_branch(ps, lin[..., 2])], axis=-1)   # (F, S, 3)
    if swing.any():
        # limited joints: the direction on the sphere, the twist as a number — except in a gap
        # whose key directions are (nearly) opposite, where no great circle is the short way
        # and the whole rotation's geodesic says which way round the segment goes
        a = np.radians(key_angles[:, swing])
        d = direction(a[..., 0], a[..., 1])                               # (K, S, 3)
        if mode == "slerp":
            uu = np.broadcast_to(u[:, None], (len(u), int(swing.sum())))
            v = slerp_unit(d[gap], d[gap + 1], uu)
        else:
            v = sphere_spline(d, gap, u, frames_per_gap, tension, continuity, bias, clamp)
        th, ph = (np.degrees(x) for x in polar_angles(v))
        lin = out[:, swing]
        th, ph = nearest_swing(th, ph, lin[..., 0], lin[..., 1])
        sw = np.stack([th, ph, lin[..., 2]], axis=-1)                    # ψ: linear or spline
        pick = np.flatnonzero(swing[spherical])
        _repair_swings(skeleton, np.flatnonzero(swing), d, gap, u, sw, rot[:, pick])
        rot[:, pick] = sw
    out[:, spherical] = rot
    return out


def _repair_swings(skeleton, joints, d, gap, u, sw, whole) -> None:
    """Where a limited joint's great-circle swing leaves its limits (or has no short way: key
    directions opposite), try two other ways from key to key and keep the one with the fewest
    frames outside, in place in ``sw`` (F, S, 3): the whole rotation's geodesic (``whole``), and
    the spherical spline through a direction inside the patch — the rest direction, then the
    pole — at the time that splits the arc length. Rare: a handful of (gap, joint) pairs."""
    cos = np.sum(d[:-1] * d[1:], axis=-1)                              # (G, S)
    for s, j in enumerate(joints):
        ok = joint_limit_mask(skeleton, j, sw[:, s])
        todo = set(np.unique(gap[~ok]).tolist()) | set(np.flatnonzero(cos[:, s] < ANTIPODAL_COS).tolist())
        for g in sorted(todo):
            rows = np.flatnonzero(gap == g)
            rows = rows[(u[rows] > 0) & (u[rows] < 1)]
            if not len(rows):
                continue
            plain = sw[rows, s]
            options = [] if cos[g, s] < ANTIPODAL_COS else [plain]
            options.append(whole[rows, s])
            for m in _inner_directions(skeleton, j):
                options.append(_via(d[g, s], m, d[g + 1, s], u[rows], plain))
            bad = [np.count_nonzero(~joint_limit_mask(skeleton, j, o)) for o in options]
            sw[rows, s] = options[int(np.argmin(bad))]


def _inner_directions(skeleton, j):
    """Directions inside joint j's limit patch to route a swing through: rest, then the pole."""
    rest = np.radians(skeleton.rest_state[j])
    return [direction(rest[0], rest[1]), np.array([0.0, 0.0, 1.0])]


def _via(d0, m, d1, u, like) -> np.ndarray:
    """States (R, 3) swinging from d0 through m to d1 on a C1 spherical spline (clamped), m
    reached at the fraction of the whole arc length; θ, φ on the branch of ``like``, its ψ kept."""
    a0 = np.arccos(np.clip(d0 @ m, -1, 1))
    a1 = np.arccos(np.clip(m @ d1, -1, 1))
    split = a0 / (a0 + a1) if a0 + a1 > 1e-12 else 0.5
    second = u >= split
    sub = np.where(second, (u - split) / max(1 - split, 1e-12), u / max(split, 1e-12))
    g = second.astype(np.int64)
    v = sphere_spline(np.stack([d0, m, d1]), g, np.clip(sub, 0, 1), np.array([1.0, 1.0]))
    th, ph = (np.degrees(x) for x in polar_angles(v))
    th, ph = nearest_swing(th, ph, like[:, 0], like[:, 1])
    return np.stack([th, ph, like[:, 2]], axis=-1)


def hold_equal_keys(key_angles: np.ndarray, key_roots: np.ndarray, gap: np.ndarray,
                    angles: np.ndarray, roots: np.ndarray) -> None:
    """A joint (or the root position) equal at both keys of a gap does not move in it: its key
    value is written into every frame of the gap, exactly (in place)."""
    same = np.all(key_angles[:-1] == key_angles[1:], axis=-1)            # (G, J)
    rows, joints = np.nonzero(same[gap])
    angles[rows, joints] = key_angles[gap[rows], joints]
    still = np.all(key_roots[:-1] == key_roots[1:], axis=-1)            # (G,)
    r = still[gap]
    roots[r] = key_roots[gap[r]]


__all__ = ["joint_kinds", "rotation_stage1", "hold_equal_keys"]
