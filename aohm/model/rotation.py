"""The swing-then-twist joint rotation of DESIGN.md section 3.

    S(θ, φ, ψ) = Rz(φ) · Ry(θ) · Rz(-φ) · Rz(ψ) = Rz(φ) · Ry(θ) · Rz(ψ - φ)

θ is the polar angle of the distal segment from the limit frame's pole (its z axis), φ its
azimuth from the frame's x axis, ψ the twist about the segment's own axis. Unlike the
thesis's Ry(θ)·Rz(φ) product this has no "induced twist": ψ = 0 always means the segment
reached its direction by the shortest swing from the pole. Every function takes arrays
(radians) of any shape and returns stacked 3×3 matrices.
"""

from __future__ import annotations

import numpy as np



def wrap_radians(a):
    """Angles into [-π, π) (``aohm.model.limits.wrap_degrees`` in radians)."""
    return (np.asarray(a, float) + np.pi) % (2 * np.pi) - np.pi

def zyz_matrix(a, b, c) -> np.ndarray:
    """Rz(a) · Ry(b) · Rz(c) for arrays of angles (radians); shape (..., 3, 3)."""
    a, b, c = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float), np.asarray(c, float))
    ca, sa = np.cos(a), np.sin(a)
    cb, sb = np.cos(b), np.sin(b)
    cc, sc = np.cos(c), np.sin(c)
    m = np.empty(a.shape + (3, 3))
    m[..., 0, 0] = ca * cb * cc - sa * sc
    m[..., 0, 1] = -ca * cb * sc - sa * cc
    m[..., 0, 2] = ca * sb
    m[..., 1, 0] = sa * cb * cc + ca * sc
    m[..., 1, 1] = -sa * cb * sc + ca * cc
    m[..., 1, 2] = sa * sb
    m[..., 2, 0] = -sb * cc
    m[..., 2, 1] = sb * sc
    m[..., 2, 2] = cb
    return m


def swing_twist(theta, phi, psi) -> np.ndarray:
    """S(θ, φ, ψ) in the limit frame (radians); maps the pole z to direction(θ, φ)."""
    theta, phi, psi = np.broadcast_arrays(np.asarray(theta, float), np.asarray(phi, float), np.asarray(psi, float))
    return zyz_matrix(phi, theta, psi - phi)


def direction(theta, phi) -> np.ndarray:
    """Unit vector at polar angle θ from +z and azimuth φ from +x (radians); shape (..., 3)."""
    theta, phi = np.broadcast_arrays(np.asarray(theta, float), np.asarray(phi, float))
    st = np.sin(theta)
    return np.stack([st * np.cos(phi), st * np.sin(phi), np.cos(theta)], axis=-1)


def polar_angles(v) -> tuple[np.ndarray, np.ndarray]:
    """(θ, φ) in radians of direction vectors (..., 3); φ = 0 on the pole, where it is undefined."""
    v = np.asarray(v, float)
    rho = np.hypot(v[..., 0], v[..., 1])
    theta = np.arctan2(rho, v[..., 2])
    phi = np.where(rho > 1e-300, np.arctan2(v[..., 1], v[..., 0]), 0.0)
    return theta, phi


def swing_twist_from_images(pole, x) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(θ, φ, ψ) radians of S = Rz(φ)·Ry(θ)·Rz(ψ−φ) given S·z (``pole``) and S·x (``x``).

    θ and φ come from the image of the pole. The twist is read from the residual
    (Rz(φ)·Ry(θ))ᵀ·S = Rz(ψ−φ) applied to x, which is exact for every θ, the pole and its
    antipode included (there φ is only rounding noise: it is taken as 0 and ψ carries the rest).
    """
    pole = np.asarray(pole, float)
    x = np.asarray(x, float)
    theta, phi = polar_angles(pole)
    phi = np.where(np.hypot(pole[..., 0], pole[..., 1]) < 1e-12, 0.0, phi)
    ct, st, cp, sp = np.cos(theta), np.sin(theta), np.cos(phi), np.sin(phi)
    t00 = cp * ct * x[..., 0] + sp * ct * x[..., 1] - st * x[..., 2]
    t10 = -sp * x[..., 0] + cp * x[..., 1]
    psi = np.arctan2(t10, t00) + phi
    psi = wrap_radians(psi)
    return theta, phi, psi


def swing_twist_angles(m) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Inverse of :func:`swing_twist`: (θ, φ, ψ) radians of rotation matrices (..., 3, 3)."""
    m = np.asarray(m, float)
    return swing_twist_from_images(m[..., :, 2], m[..., :, 0])


def frame_from_pole(pole, zero) -> np.ndarray:
    """Rotation whose columns are the limit frame's x (towards ``zero``), y, z (= ``pole``)."""
    z = np.asarray(pole, float)
    z = z / np.linalg.norm(z)
    x = np.asarray(zero, float) - np.dot(zero, z) * z
    n = np.linalg.norm(x)
    if n < 1e-9:
        raise ValueError("the zero-azimuth direction is parallel to the pole")
    x = x / n
    y = np.cross(z, x)
    return np.stack([x, y, z], axis=1)


def axis_angle(axis, angle) -> np.ndarray:
    """Rotation about a unit axis by ``angle`` radians (Rodrigues); shapes broadcast."""
    axis = np.asarray(axis, float)
    axis = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    angle = np.asarray(angle, float)[..., None, None]
    x, y, z = axis[..., 0], axis[..., 1], axis[..., 2]
    k = np.zeros(axis.shape[:-1] + (3, 3))
    k[..., 0, 1], k[..., 0, 2] = -z, y
    k[..., 1, 0], k[..., 1, 2] = z, -x
    k[..., 2, 0], k[..., 2, 1] = -y, x
    eye = np.eye(3)
    return eye + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)
