"""Slerp of each spherical joint's swing-twist rotation (beyond the thesis).

Interpolating θ, φ, ψ as numbers sweeps φ wildly when a key sits near the pole (φ is
undefined there) and twists the segment on the way; interpolating the rotation
S(θ, φ, ψ) = Rz(φ) Ry(θ) Rz(ψ − φ) along the shortest arc on the unit quaternions has neither
artefact. As a ZYZ product S has the quaternion

    w = cos(θ/2) cos(ψ/2),   x = −sin(θ/2) sin(φ − ψ/2),
    y = sin(θ/2) cos(φ − ψ/2),   z = cos(θ/2) sin(ψ/2).

A pure swing (ψ = 0) has z = 0, and so has every slerp between two swings: joints without
twist stay without twist. Flexion joints (φ fixed) bend in one plane, where θ and ψ are
already artefact-free, so they keep the linear stage 1 values.
"""

from __future__ import annotations

import numpy as np

from aohm.interp.spherical import slerp_unit


def quaternions(angles_deg: np.ndarray) -> np.ndarray:
    """(..., 4) unit quaternions (w, x, y, z) of S(θ, φ, ψ) for states (..., 3) in degrees."""
    a = np.radians(np.asarray(angles_deg, float))
    th, ph, ps = a[..., 0], a[..., 1], a[..., 2]
    ct, st = np.cos(th / 2), np.sin(th / 2)
    return np.stack(
        [ct * np.cos(ps / 2), -st * np.sin(ph - ps / 2), st * np.cos(ph - ps / 2), ct * np.sin(ps / 2)], axis=-1
    )


def quaternion_matrices(q: np.ndarray) -> np.ndarray:
    w, x, y, z = np.moveaxis(q, -1, 0)
    m = np.empty(q.shape[:-1] + (3, 3))
    m[..., 0, 0] = 1 - 2 * (y * y + z * z)
    m[..., 0, 1] = 2 * (x * y - w * z)
    m[..., 0, 2] = 2 * (x * z + w * y)
    m[..., 1, 0] = 2 * (x * y + w * z)
    m[..., 1, 1] = 1 - 2 * (x * x + z * z)
    m[..., 1, 2] = 2 * (y * z - w * x)
    m[..., 2, 0] = 2 * (x * z - w * y)
    m[..., 2, 1] = 2 * (y * z + w * x)
    m[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return m


def slerp(q0: np.ndarray, q1: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Shortest-arc slerp between unit quaternions (..., 4) at fractions u (broadcast on ...):
    q1 taken on q0's side (q and −q are one rotation), then the great circle between them."""
    dot = np.sum(q0 * q1, axis=-1)
    return slerp_unit(q0, np.where((dot < 0)[..., None], -q1, q1), u)
