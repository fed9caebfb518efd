"""Joint states from segment rotations: the inverse of R_joint = L · S(θ, φ, ψ) · S0ᵀ · Lᵀ.

Commands and the WALK are designed as "the thigh swings forward 70°", "the upper arm hangs
20° back" — rotations of segments in the world. This turns such a rotation into the joint's
(θ, φ, ψ): S = Lᵀ · R · L · S0, then the swing-twist angles of S (DESIGN.md section 3).
Vectorised over any leading axes (keys of a walk, say).
"""

from __future__ import annotations

import numpy as np

from aohm.model.rotation import axis_angle, swing_twist, swing_twist_angles
from aohm.model.skeleton import Skeleton


def rot_x(deg) -> np.ndarray:
    """Rotation about the world X axis (the figure's left); positive tips +Y towards +Z."""
    return axis_angle(np.array([1.0, 0.0, 0.0]), np.radians(deg))


def rot_y(deg) -> np.ndarray:
    """Rotation about the vertical; positive turns +Z (forward) towards +X (the figure's left)."""
    return axis_angle(np.array([0.0, 1.0, 0.0]), np.radians(deg))


def state_for_rotation(skeleton: Skeleton, joint: int, local) -> np.ndarray:
    """(θ, φ, ψ) in degrees (..., 3) whose joint rotation is ``local`` (..., 3, 3).

    A flexion joint's fixed φ is kept: a swing found on the opposite side is written as a
    negative θ (S(θ, φ + 180°, ψ) = S(-θ, φ, ψ)).
    """
    lf = skeleton.limit_frames[joint]
    r0 = skeleton.rest_state[joint]
    s0 = swing_twist(np.radians(r0[0]), np.radians(r0[1]), 0.0)
    s = np.swapaxes(lf, -1, -2) @ np.asarray(local, float) @ lf @ s0
    t, p, q = (np.degrees(a) for a in swing_twist_angles(s))
    out = np.stack([t, p, q], axis=-1)
    if skeleton.flexion[joint]:
        fixed = r0[1]
        flip = np.abs(((out[..., 1] - fixed) + 180.0) % 360.0 - 180.0) > 90.0
        out[..., 0] = np.where(flip, -out[..., 0], out[..., 0])
        out[..., 1] = fixed
    return out


def local_rotation(skeleton: Skeleton, joint: int, state) -> np.ndarray:
    """R_joint for (θ, φ, ψ) degrees (..., 3) of one joint."""
    a = np.radians(np.asarray(state, float))
    s = swing_twist(a[..., 0], a[..., 1], a[..., 2])
    return skeleton.limit_frames[joint] @ s @ skeleton.rest_correction[joint]
