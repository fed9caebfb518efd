"""Splines on a unit sphere: segment directions (S²) and rotations as unit quaternions (S³).

A Hermite curve in the surrounding space put back on the sphere (normalised) runs unevenly
when two keys are far apart — between directions 160° apart its midpoint is a vector of length
cos 80° ≈ 0.17, so the normalised curve rushes through the middle of the gap (a visible pop).
Here each gap is a Bézier curve whose control points lie *on* the sphere, a third of the way
along each key's tangent (after Shoemake, "Animating rotation with quaternion curves",
SIGGRAPH '85): b0 = P_i, b1 = exp_{P_i}(D_i / 3), b2 = exp_{P_i+1}(−S_i+1 / 3), b3 = P_i+1.
The cubic in the surrounding space through those points, put back on the sphere, stays close
to the sphere (between directions 160° apart its midpoint has length 0.71, not 0.17), so it
runs nearly evenly — within 2.4° of constant speed on a 160° swing — at the cost of one sum
per frame instead of Shoemake's six slerps. The tangents D, S are the Kochanek–Bartels ones
(``aohm.interp.splines``) built from the log maps to the neighbouring keys. The curve is C1 at
the keys (the chords to b1 and to the previous gap's b2 leave the key along one tangent, equally
long), and between two keys (mirrored neighbours) all four control points lie on the great
circle, so the curve does too. That sum stays near the sphere only while the control points
spread along the arc: a gap wider than 90° whose tangents are clamped short (next to a hold) has
them at its ends, and the sum is nearly the chord — 0.26 from the centre between keys 150° apart,
a shoulder rushing through 54°/frame in the middle of the gap. Gaps wider than 90° are therefore
evaluated by Shoemake's spherical De Casteljau (six slerps a frame), which runs as evenly as the
control points say. No gap of the shared captures is that wide at keys every 30 frames.

Auto-clamped tangents, the default: a key where the curve turns back (the way in and the way out
more than 135° apart: the rotation's extreme, as a channel's extreme is for Blender's auto-clamped
keys) or next to a hold gets a zero tangent, and elsewhere the tangent is scaled so each control
point stays within the arc to its neighbouring key (|D_i| ≤ 3 |log P_i+1|): no overshoot past a
key, and equal keys hold still. (Flattening every key that turns by more than 90° as well costs
up to 20 % of the fidelity on real captures — ``aohm bench motion`` — for no visible gain.)
"""

from __future__ import annotations

import numpy as np

from aohm.interp.splines import kochanek_bartels, shaped

#: The way into a key and the way out more than 135° apart: the curve turns back there.
TURNS_BACK_COS = float(np.cos(np.radians(135.0)))
#: Gaps between keys more than 90° apart are evaluated by spherical De Casteljau (see below).
WIDE_COS = float(np.cos(np.radians(90.0)))


def log_map(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The tangent vector at unit p pointing at unit q, as long as the arc between them."""
    c = np.clip(np.sum(p * q, axis=-1, keepdims=True), -1.0, 1.0)
    v = q - c * p
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    angle = np.arccos(c)
    return np.where(n > 1e-15, v * (angle / np.where(n > 1e-15, n, 1.0)), 0.0)


def exp_map(p: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The point reached from unit p along the tangent v, an arc as long as |v|."""
    a = np.linalg.norm(v, axis=-1, keepdims=True)
    safe = np.where(a > 1e-15, a, 1.0)
    out = np.cos(a) * p + np.where(a > 1e-15, np.sin(a) / safe, 1.0) * v
    return out / np.linalg.norm(out, axis=-1, keepdims=True)


def slerp_unit(p: np.ndarray, q: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Points on the great circle from unit p to unit q at fractions u (broadcast on ...),
    without the quaternion sign flip (for directions, p and −p are different)."""
    dot = np.clip(np.sum(p * q, axis=-1), -1.0, 1.0)
    omega = np.arccos(dot)
    so = np.sin(omega)
    near = so < 1e-9
    safe = np.where(near, 1.0, so)
    w0 = np.where(near, 1 - u, np.sin((1 - u) * omega) / safe)
    w1 = np.where(near, u, np.sin(u * omega) / safe)
    v = w0[..., None] * p + w1[..., None] * q
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def sphere_tangents(keys: np.ndarray, frames_per_gap, tension, continuity, bias, clamp):
    """(D, S) (K, ..., n) tangent vectors at unit keys (K, ..., n); ``clamp`` one switch or
    per-key shapes (``aohm.interp.splines.key_shapes``: clamped, free, flat)."""
    p = np.asarray(keys, float)
    ahead = np.concatenate([log_map(p[:-1], p[1:]), np.zeros_like(p[:1])])
    back = np.concatenate([np.zeros_like(p[:1]), -log_map(p[1:], p[:-1])])
    ahead[-1], back[0] = back[-1], ahead[0]  # mirrored neighbours at the ends
    out, inc = kochanek_bartels(back, ahead, frames_per_gap, tension, continuity, bias)

    def clamped():
        la = np.linalg.norm(ahead, axis=-1)
        lb = np.linalg.norm(back, axis=-1)
        lo = np.linalg.norm(out, axis=-1)
        li = np.linalg.norm(inc, axis=-1)
        with np.errstate(divide="ignore", invalid="ignore"):
            f = np.minimum(np.where(lo > 0, 3 * la / lo, np.inf), np.where(li > 0, 3 * lb / li, np.inf))
        cosang = np.sum(back * ahead, axis=-1) / np.maximum(la * lb, 1e-300)
        flat = (cosang <= TURNS_BACK_COS) | (la < 1e-15) | (lb < 1e-15)
        f = np.where(flat, 0.0, np.minimum(f, 1.0))
        return out * f[..., None], inc * f[..., None]

    return shaped(out, inc, clamped, clamp)


def sphere_spline(
    keys: np.ndarray, gap: np.ndarray, u: np.ndarray, frames_per_gap, tension=0.0, continuity=0.0, bias=0.0, clamp=True
) -> np.ndarray:
    """Unit vectors (F, ..., n) on the spline through unit ``keys`` (K, ..., n)."""
    p = np.asarray(keys, float)
    out, inc = sphere_tangents(p, frames_per_gap, tension, continuity, bias, clamp)
    b0, b3 = p[:-1], p[1:]  # per gap, not per frame
    b1 = exp_map(b0, out[:-1] / 3.0)
    b2 = exp_map(b3, -inc[1:] / 3.0)
    t = np.asarray(u, float).reshape((len(gap),) + (1,) * (p.ndim - 1))
    s = 1.0 - t
    v = (s * s * s) * b0[gap] + (3 * s * s * t) * b1[gap] + (3 * s * t * t) * b2[gap] + (t * t * t) * b3[gap]
    v = v / np.linalg.norm(v, axis=-1, keepdims=True)
    # A wide gap whose tangents are short (clamped to zero next to a hold or where the curve
    # turns back) has its control points at its ends: the cubic is then nearly the chord, and
    # the chord between keys 150° apart passes 0.26 from the centre — put back on the sphere it
    # rushes through the middle (1, 2.8, 5.3, 11, 29, 54, 29, … °/frame for a shoulder after a
    # hold: a pop the motion lint flags). Such gaps take Shoemake's spherical De Casteljau instead (six
    # slerps a frame), which runs as evenly as its control points ask.
    wide = np.sum(b0 * b3, axis=-1) < WIDE_COS  # (G, ...)
    if wide.any():
        rows = wide[gap]  # (F, ...)
        tt = np.broadcast_to(t[..., 0], rows.shape)[rows]
        a, b, c, d = (x[gap][rows] for x in (b0, b1, b2, b3))
        ab, bc, cd = slerp_unit(a, b, tt), slerp_unit(b, c, tt), slerp_unit(c, d, tt)
        v[rows] = slerp_unit(slerp_unit(ab, bc, tt), slerp_unit(bc, cd, tt), tt)
    return v


__all__ = ["log_map", "exp_map", "slerp_unit", "sphere_tangents", "sphere_spline"]
