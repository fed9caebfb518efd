"""Joint states from segment rotations: the inverse of R_joint = L · S(θ, φ, ψ) · S0ᵀ · Lᵀ.

Commands and the WALK are designed as "the thigh swings forward 70°", "the upper arm hangs
20° back" — rotations of segments in the world. This turns such a rotation into the joint's
(θ, φ, ψ): S = Lᵀ · R · L · S0, then the swing-twist angles of S (docs/design.md section 3;
``aohm.model.rotation.joint_states``). Vectorised over any leading axes (keys of a walk, say).
"""

from __future__ import annotations

import numpy as np

from aohm.model.rotation import axis_angle, joint_rotation, joint_states


def rot_x(deg) -> np.ndarray:
    """Rotation about the world X axis (the figure's left); positive tips +Y towards +Z."""
    return axis_angle(np.array([1.0, 0.0, 0.0]), np.radians(deg))


def rot_y(deg) -> np.ndarray:
    """Rotation about the vertical; positive turns +Z (forward) towards +X (the figure's left)."""
    return axis_angle(np.array([0.0, 1.0, 0.0]), np.radians(deg))


#: The joint's (θ, φ, ψ) for a local rotation, and back (``aohm.model.rotation``, the one copy
#: of R = L · S · C and its inverse); the walk and the commands know them by these names.
state_for_rotation = joint_states
local_rotation = joint_rotation
