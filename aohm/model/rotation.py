"""The swing-then-twist joint rotation of docs/design.md section 3.

    S(θ, φ, ψ) = Rz(φ) · Ry(θ) · Rz(-φ) · Rz(ψ) = Rz(φ) · Ry(θ) · Rz(ψ - φ)

θ is the polar angle of the distal segment from the limit frame's pole (its z axis), φ its
azimuth from the frame's x axis, ψ the twist about the segment's own axis. Unlike the
thesis's Ry(θ)·Rz(φ) product this has no "induced twist": ψ = 0 always means the segment
reached its direction by the shortest swing from the pole. Every function takes arrays
(radians) of any shape and returns stacked 3×3 matrices.

A joint's rotation in its parent's body frame is R_j = L_j · S(θ, φ, ψ) · C_j, L_j the joint's
limit frame and C_j = S(θ0, φ0, 0)ᵀ · L_jᵀ the rest correction (R_j = I at the rest state):
:func:`joint_rotations` (every joint, degrees), :func:`joint_rotation` (one joint) and its
inverse :func:`joint_states`. They live here, at the bottom of the layers, so that io,
kinematics, interp and motion all call the one copy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # only for the annotations: skeleton imports this module
    from aohm.model.skeleton import Skeleton


def wrap_degrees(a):
    """Angles into [-180, 180): the one place the wrap is written (the short way round)."""
    return (np.asarray(a, float) + 180.0) % 360.0 - 180.0


def wrap_radians(a):
    """Angles into [-π, π) (:func:`wrap_degrees` in radians)."""
    return (np.asarray(a, float) + np.pi) % (2 * np.pi) - np.pi


def zyz_entries(ca, sa, cb, sb, cc, sc):
    """The nine entries of Rz(a) · Ry(b) · Rz(c), row by row, from the cosines and sines of the
    three angles: plain arithmetic, so the same formula serves arrays (:func:`zyz_matrix`) and
    the plain floats of a single reach solve."""
    cacb, sacb = ca * cb, sa * cb
    return (
        cacb * cc - sa * sc,
        -cacb * sc - sa * cc,
        ca * sb,
        sacb * cc + ca * sc,
        -sacb * sc + ca * cc,
        sa * sb,
        -sb * cc,
        sb * sc,
        cb,
    )


#: Rotations per block of :func:`zyz_matrix`: the nine entries of a block stay in cache.
ZYZ_BLOCK = 4096


def zyz_matrix(a, b, c) -> np.ndarray:
    """Rz(a) · Ry(b) · Rz(c) for arrays of angles (radians); shape (..., 3, 3)."""
    a, b, c = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float), np.asarray(c, float))
    m = np.empty(a.shape + (3, 3))
    flat = m.reshape(-1, 9)
    a, b, c = a.reshape(-1), b.reshape(-1), c.reshape(-1)
    for s in range(0, len(flat), ZYZ_BLOCK):
        e = s + ZYZ_BLOCK
        ab, bb, cb = a[s:e], b[s:e], c[s:e]
        entries = zyz_entries(np.cos(ab), np.sin(ab), np.cos(bb), np.sin(bb), np.cos(cb), np.sin(cb))
        for k in range(9):
            flat[s:e, k] = entries[k]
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
    px, py, pz = pole[..., 0], pole[..., 1], pole[..., 2]
    rho = np.hypot(px, py)
    theta = np.arctan2(rho, pz)
    off = rho >= 1e-12  # off the pole's axis: φ is defined
    phi = np.where(off, np.arctan2(py, px), 0.0)
    # cos and sin of θ and φ straight from the pole's image (no trigonometry of the angles)
    length = np.hypot(rho, pz)
    ct, st = pz / length, rho / length
    safe = np.where(off, rho, 1.0)
    cp, sp = np.where(off, px / safe, 1.0), np.where(off, py / safe, 0.0)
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


def swing_twist_degrees(m) -> np.ndarray:
    """(θ, φ, ψ) in degrees of rotation matrices S (..., 3, 3), stacked on the last axis."""
    return np.degrees(np.stack(swing_twist_angles(m), axis=-1))


def joint_rotations(skeleton: Skeleton, angles, joints=None) -> np.ndarray:
    """R_j = L_j · S(θ, φ, ψ) · C_j for angles (..., J, 3) in degrees → (..., J, 3, 3).

    ``joints`` (indices, optional): only those joints' rotations, (..., len(joints), 3, 3),
    from the same full (..., J, 3) angles — a chain of a few joints costs only its own."""
    a = np.asarray(angles, float)
    lf, rc = skeleton.limit_frames, skeleton.rest_correction
    if joints is not None:
        a, lf, rc = a[..., joints, :], lf[joints], rc[joints]
    a = np.radians(a)
    s = swing_twist(a[..., 0], a[..., 1], a[..., 2])
    # L · S · C with L, C fixed per joint: two batched products
    return np.matmul(np.matmul(lf, s), rc)


def joint_rotation(skeleton: Skeleton, joint: int, states) -> np.ndarray:
    """R_joint for one joint's states (θ, φ, ψ) degrees (..., 3) → (..., 3, 3)."""
    a = np.radians(np.asarray(states, float))
    s = swing_twist(a[..., 0], a[..., 1], a[..., 2])
    return skeleton.limit_frames[joint] @ s @ skeleton.rest_correction[joint]


def joint_states(skeleton: Skeleton, joint: int, local) -> np.ndarray:
    """The inverse of :func:`joint_rotation`: (θ, φ, ψ) degrees (..., 3) of local rotations
    R (..., 3, 3) of one joint, S = Lᵀ · R · Cᵀ read as swing-twist angles (θ ≥ 0, φ, ψ in
    [-180°, 180°)).

    A flexion joint's fixed φ is kept: a swing found on the opposite side is written as a
    negative θ (S(θ, φ + 180°, ψ) = S(-θ, φ, ψ))."""
    lf = skeleton.limit_frames[joint]
    s = np.swapaxes(lf, -1, -2) @ np.asarray(local, float) @ np.swapaxes(skeleton.rest_correction[joint], -1, -2)
    out = swing_twist_degrees(s)
    if skeleton.flexion[joint]:
        fixed = skeleton.rest_state[joint, 1]
        flip = np.abs(wrap_degrees(out[..., 1] - fixed)) > 90.0
        out[..., 0] = np.where(flip, -out[..., 0], out[..., 0])
        out[..., 1] = fixed
    return out
