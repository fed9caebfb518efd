"""A pose: the body's translation plus (θ, φ, ψ) of every joint, in degrees.

Degrees are what the animator reads and what files store; keeping them as stored makes a
save → load round trip bit-exact. Kinematics converts to radians where it computes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.errors import LimitViolation
from aohm.model.limits import BOUNDARY_TOLERANCE, DOF_NAMES
from aohm.model.skeleton import Skeleton


@dataclass
class Pose:
    root: np.ndarray    # (3,) world position of the root joint, cm
    angles: np.ndarray  # (J, 3) θ, φ, ψ per joint, degrees

    @classmethod
    def initial(cls, skeleton: Skeleton) -> "Pose":
        """The initial orientation of the figure files (every joint rotation the identity)."""
        return cls(skeleton.rest_root(), skeleton.rest_state.copy())

    def copy(self) -> "Pose":
        return Pose(self.root.copy(), self.angles.copy())

    def state(self, skeleton: Skeleton, joint: str) -> np.ndarray:
        return self.angles[skeleton.joint_index(joint)]

    def __eq__(self, other) -> bool:
        return isinstance(other, Pose) and np.array_equal(self.root, other.root) and np.array_equal(
            self.angles, other.angles)


def joint_limit_mask(skeleton: Skeleton, joint: int, states, strict: bool = False) -> np.ndarray:
    """(N,) bool: which states (N, 3) of one joint lie inside its limits, with the degrees of
    freedom it lacks at rest. ``strict`` drops the polygon's tolerance band (a state moved inside
    by a correction must pass by the crossing count itself)."""
    s = np.asarray(states, float).reshape(-1, 3)
    lim = skeleton.limits[joint]
    fixed = ~skeleton.free[joint]
    ok = np.all(~fixed | (np.abs(s - skeleton.rest_state[joint]) < 1e-9), axis=-1)
    for k, rng in enumerate(lim.ranges):
        if rng is not None:
            inside = rng.contains(s[:, k], 1e-9)
            if k == 1:  # on the pole every meridian meets: φ is undefined there
                inside |= np.abs(np.sin(np.radians(s[:, 0]))) < 1e-12
            ok &= inside
    if lim.polygon is not None:
        rows = np.flatnonzero(ok)
        ok[rows] = lim.polygon.contains(s[rows, 0], s[rows, 1], 0.0 if strict else BOUNDARY_TOLERANCE)
    return ok


def limit_mask(skeleton: Skeleton, angles) -> np.ndarray:
    """(..., J) bool: which joint states of ``angles`` (..., J, 3) lie inside their limits."""
    a = np.asarray(angles, float)
    flat = a.reshape(-1, len(skeleton), 3)
    ok = np.stack([joint_limit_mask(skeleton, j, flat[:, j]) for j in range(len(skeleton))], axis=1)
    return ok.reshape(a.shape[:-1])


def check_state(skeleton: Skeleton, joint: int, state) -> None:
    """Raise :class:`LimitViolation` if (θ, φ, ψ) is not a state this joint may take."""
    name = skeleton.names[joint]
    s = np.asarray(state, float)
    for k in range(3):
        if not skeleton.free[joint, k] and abs(s[k] - skeleton.rest_state[joint, k]) > 1e-9:
            raise LimitViolation(name, DOF_NAMES[k], float(s[k]),
                                 f"fixed at {skeleton.rest_state[joint, k]:g}° ({skeleton.motion_label(joint)} joint)")
    v = skeleton.limits[joint].violation(name, s)
    if v is not None:
        raise v
