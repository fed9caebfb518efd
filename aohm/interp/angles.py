"""Angles going the short way round (docs/design.md section 3, "Interpolation").

A degree of freedom with a plain [min, max] range is interpolated as a number: the straight
line between two in-range values stays in range, and the short way could leave it (ψ from
-100° to 100° the short way passes 180°). Every other angle — φ azimuths, periodic wedges,
unlimited root angles — is unwrapped along the key-frames so that each step between keys is
at most 180° (350° → 10° goes through 0°) and interpolated; each inbetween is written on the
branch of its gap's first key (352°, 354°, ..., 360°, ..., 368° between 350° and 10°), so the
numbers run on without a jump from the key the animator set.
"""

from __future__ import annotations

import numpy as np

from aohm.model.limits import nearest_branch, wrap_degrees


def unwrap_keys(key_angles: np.ndarray, wrapped: np.ndarray) -> np.ndarray:
    """Key states (K, J, 3) made continuous: each step between keys at most 180° where wrapped."""
    a = np.asarray(key_angles, float)
    if len(a) < 2:
        return a.copy()
    steps = np.diff(a, axis=0)
    steps = np.where(wrapped, wrap_degrees(steps), steps)
    return np.concatenate([a[:1], a[:1] + np.cumsum(steps, axis=0)], axis=0)


def rewrap(values: np.ndarray, unwrapped_keys: np.ndarray, keys: np.ndarray, gap: np.ndarray) -> np.ndarray:
    """Interpolated states (F, J, 3) moved by whole turns onto the branch of each gap's first key.

    ``unwrapped_keys`` are the keys as :func:`unwrap_keys` made them, ``keys`` as given."""
    return values + (keys - unwrapped_keys)[gap]


def nearest_swing(theta, phi, ref_theta, ref_phi):
    """A swing direction (θ ≥ 0, as solvers give it) written like a reference state, in degrees.

    (θ, φ) and (−θ, φ + 180°) are the same direction with the same twist (S(−θ, φ + π, ψ) =
    S(θ, φ, ψ): conjugating Ry by Rz(π) reverses it). Keys may hold θ < 0, so the sign of θ
    follows the reference's and φ is put on the reference's branch; on the pole φ is undefined
    and the reference's is kept.
    """
    flip = np.asarray(ref_theta) < 0
    theta = np.where(flip, -np.asarray(theta), theta)
    phi = nearest_branch(np.where(flip, np.asarray(phi) + 180.0, phi), ref_phi)
    return theta, np.where(np.abs(theta) < 1e-9, ref_phi, phi)
