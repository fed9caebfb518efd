"""Stage 1 in rotation space: slerp and the C1 rotation spline (beyond the thesis's eq. 5).

Interpolating θ, φ, ψ as numbers (eq. 5, ``--mode linear``) moves a segment through the
(θ, φ) rectangle: from φ = −8° to φ = −161° the thigh swings out sideways on the way, and a
leg can cross the other. Here each joint is interpolated in the space its limits live in:

* a *limited spherical* joint (a polygon or a θ/φ range: the default figure's hips,
  shoulders, ...) as its swing and twist: the segment's direction d = S·z on the sphere and the
  twist ψ about it as a number. In ``slerp`` the direction moves on the great circle between
  its key directions — the arcs a limit polygon is made of, so it stays inside a convex patch —
  and ψ linearly. In ``spline`` d follows a C1 Hermite curve in R³ through the key directions,
  put back on the sphere (between two keys, and wherever the neighbouring keys lie on the same
  great circle, that is the great circle itself), and ψ a scalar spline;
* an *unlimited spherical* joint (the root's orientation, every joint of an imported capture)
  as its whole rotation: slerp of the quaternion, or a C1 Hermite curve through the key
  quaternions (signs aligned along the keys) put back on the unit sphere of R⁴;
* a *flexion* joint (elbow, knee: θ and ψ only, φ fixed) as numbers — already a rotation about
  one axis, so eq. 5 and the scalar spline are exact there.

The splines use Kochanek–Bartels tangents (``aohm.interp.splines``), auto-clamped in the
default mode: no channel overshoots a key, and a joint equal at two keys holds still. Every
result is written on the branch (±θ, whole turns of φ, ψ) nearest the linear stage 1 value, so
the numbers stay continuous and inside plain ranges.
"""

from __future__ import annotations

import numpy as np

from aohm.interp.angles import nearest_swing
from aohm.interp.slerp import quaternion_matrices, quaternions, slerp
from aohm.interp.splines import spline_keys
from aohm.model.limits import nearest_branch
from aohm.model.rotation import direction, polar_angles, swing_twist_angles
from aohm.model.skeleton import Skeleton


def joint_kinds(skeleton: Skeleton) -> tuple[np.ndarray, np.ndarray]:
    """(swing (J,), whole (J,)) bool: spherical joints interpolated as swing + twist (they have
    a limit on their direction) and as whole rotations (no direction limit)."""
    spherical = skeleton.free[:, 1]
    limited = np.array([lim.polygon is not None or lim.theta is not None or lim.phi is not None
                        for lim in skeleton.limits], bool)
    return spherical & limited, spherical & ~limited


def _slerp_directions(d0: np.ndarray, d1: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Points (..., 3) on the great circle from unit d0 to d1 at fractions u (broadcast)."""
    dot = np.clip(np.sum(d0 * d1, axis=-1), -1.0, 1.0)
    omega = np.arccos(dot)
    so = np.sin(omega)
    near = so < 1e-9
    safe = np.where(near, 1.0, so)
    w0 = np.where(near, 1 - u, np.sin((1 - u) * omega) / safe)
    w1 = np.where(near, u, np.sin(u * omega) / safe)
    v = w0[..., None] * d0 + w1[..., None] * d1
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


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
    k = len(key_angles)
    if swing.any():
        a = np.radians(key_angles[:, swing])
        d = direction(a[..., 0], a[..., 1])                               # (K, S, 3)
        if mode == "slerp":
            uu = np.broadcast_to(u[:, None], (len(u), int(swing.sum())))
            v = _slerp_directions(d[gap], d[gap + 1], uu)
        else:
            v = spline_keys(d, gap, u, frames_per_gap, tension, continuity, bias, clamp)
            v /= np.linalg.norm(v, axis=-1, keepdims=True)
        th, ph = (np.degrees(x) for x in polar_angles(v))
        lin = out[:, swing]
        th, ph = nearest_swing(th, ph, lin[..., 0], lin[..., 1])
        out[:, swing, 0], out[:, swing, 1] = th, ph            # ψ: linear or scalar spline
    if whole.any() and k >= 2:
        q = _aligned(quaternions(key_angles[:, whole]))                   # (K, W, 4)
        if mode == "slerp":
            uu = np.broadcast_to(u[:, None], (len(u), int(whole.sum())))
            qi = slerp(q[gap], q[gap + 1], uu)
        else:
            qi = spline_keys(q, gap, u, frames_per_gap, tension, continuity, bias, clamp)
            qi /= np.linalg.norm(qi, axis=-1, keepdims=True)
        th, ph, ps = (np.degrees(x) for x in swing_twist_angles(quaternion_matrices(qi)))
        lin = out[:, whole]
        th, ph = nearest_swing(th, ph, lin[..., 0], lin[..., 1])
        out[:, whole] = np.stack([th, ph, nearest_branch(ps, lin[..., 2])], axis=-1)
    return out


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
