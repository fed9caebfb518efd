"""A pose: the body's translation plus (θ, φ, ψ) of every joint, in degrees.

Degrees are what the animator reads and what files store; keeping them as stored makes a
save → load round trip bit-exact. Kinematics converts to radians where it computes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.errors import LimitViolation
from aohm.model.limits import DOF_NAMES, nearest_branch
from aohm.model.rotation import direction, polar_angles
from aohm.model.skeleton import Skeleton


@dataclass
class Pose:
    root: np.ndarray  # (3,) world position of the root joint, cm
    angles: np.ndarray  # (J, 3) θ, φ, ψ per joint, degrees
    #: (J, 3) cm: how far each translating joint is moved from its offset, in its parent's
    #: frame (a capture's position channels below the root); None: no joint moved
    shifts: np.ndarray | None = None

    @classmethod
    def initial(cls, skeleton: Skeleton) -> "Pose":
        """The initial orientation of the figure files (every joint rotation the identity)."""
        return cls(skeleton.rest_root(), skeleton.rest_state.copy())

    def copy(self) -> "Pose":
        return Pose(self.root.copy(), self.angles.copy(), None if self.shifts is None else self.shifts.copy())

    def state(self, skeleton: Skeleton, joint: str) -> np.ndarray:
        return self.angles[skeleton.joint_index(joint)]

    def shift_array(self) -> np.ndarray:
        """(J, 3) shifts, zeros when none are set."""
        return np.zeros_like(self.angles) if self.shifts is None else self.shifts

    def changed_joints(self, other: "Pose") -> np.ndarray:
        """Indices of the joints whose state differs from ``other``'s (the root joint too when
        the body moved, and a sliding joint whose shift moved)."""
        changed = (self.angles != other.angles).any(axis=1)
        if (self.root != other.root).any():
            changed[0] = True
        if self.shifts is not None and other.shifts is not None:
            changed |= (self.shifts != other.shifts).any(axis=1)
        return np.flatnonzero(changed)

    def __eq__(self, other) -> bool:
        return (
            isinstance(other, Pose)
            and np.array_equal(self.root, other.root)
            and np.array_equal(self.angles, other.angles)
            and np.array_equal(self.shift_array(), other.shift_array())
        )


def joint_limit_mask(skeleton: Skeleton, joint: int, states, strict: bool = False) -> np.ndarray:
    """(N,) bool: which states (N, 3) of one joint lie inside its limits
    (``JointLimits.inside``), with the degrees of freedom it lacks at rest. ``strict`` drops the
    polygon's tolerance band (a state moved inside by a correction must pass by the crossing
    count itself)."""
    s = np.asarray(states, float).reshape(-1, 3)
    fixed = ~skeleton.free[joint]
    ok = np.all(~fixed | (np.abs(s - skeleton.rest_state[joint]) < 1e-9), axis=-1)
    rows = np.flatnonzero(ok)
    ok[rows] = skeleton.limits[joint].inside(s[rows], strict=strict)
    return ok


def limit_mask(skeleton: Skeleton, angles, joints=None) -> np.ndarray:
    """(..., J) bool: which joint states of ``angles`` (..., J, 3) lie inside their limits;
    with ``joints`` (M,), only those joints' states: (..., M)."""
    from aohm.model.limit_table import limit_table  # noqa: PLC0415 (it imports this module's neighbours)

    a = np.asarray(angles, float)
    flat = a.reshape(-1, len(skeleton), 3)
    js = np.arange(len(skeleton)) if joints is None else np.asarray(joints, int).reshape(-1)
    ok = limit_table(skeleton).inside(flat[:, js], js) if len(js) else np.ones((len(flat), 0), bool)
    return ok.reshape(a.shape[:-2] + (len(js),))


def wrapped_dofs(skeleton: Skeleton) -> np.ndarray:
    """(J, 3) bool: which degrees of freedom are periodic (no plain [min, max] range)."""
    out = np.ones((len(skeleton), 3), bool)
    for j, lim in enumerate(skeleton.limits):
        for k, rng in enumerate(lim.ranges):
            if rng is not None and not rng.periodic:
                out[j, k] = False
    return out


#: Corrected directions are put this far (radians, ≈ 6e-7°) inside the polygon's boundary.
INWARD = 1e-8
BISECTION_STEPS = 40


def nearest_inside(skeleton: Skeleton, j: int, states) -> np.ndarray:
    """Nearest point of joint j's limit patch to each state (N, 3): polygon, then ranges.

    The polygon's nearest boundary point is the nearest point on any of its arcs (put a hair,
    ``INWARD``, towards the pole: strictly inside); θ/φ ranges and the ψ range are then
    clamped, and the freedoms the joint lacks set to rest. ψ is independent of the swing, so for
    a polygon plus a twist range (the default figure's joints) this is the exact nearest state.
    It may still miss the patch (a polygon corner that also meets a range): :func:`into_limits`
    settles that.
    """
    lim = skeleton.limits[j]
    s = np.array(states, float).reshape(-1, 3)
    if lim.polygon is not None:
        d = direction(np.radians(s[:, 0]), np.radians(s[:, 1]))
        out = np.flatnonzero(~lim.polygon.contains_directions(d))
        if len(out):
            best = lim.polygon.nearest_boundary_point(d[out])
            towards = np.array([0.0, 0.0, 1.0]) - best[:, 2:3] * best
            norm = np.linalg.norm(towards, axis=1, keepdims=True)
            best = np.where(norm > 1e-12, best + INWARD * towards / np.where(norm > 1e-12, norm, 1.0), best)
            best /= np.linalg.norm(best, axis=1, keepdims=True)
            t, p = polar_angles(best)
            s[out, 0], s[out, 1] = np.degrees(t), nearest_branch(np.degrees(p), s[out, 1])
    for k, rng in enumerate(lim.ranges):
        if rng is not None:
            s[:, k] = rng.clamp(s[:, k])
    fixed = ~skeleton.free[j]
    s[:, fixed] = skeleton.rest_state[j, fixed]
    return s


def into_limits(skeleton: Skeleton, j: int, states, anchors) -> np.ndarray:
    """States (N, 3) of joint j brought inside its limits, the careful way: each outside state
    goes to :func:`nearest_inside`; where that still misses (strictly), it is pulled back along
    the straight line towards its in-limit anchor (N, 3) — the rest state where the anchor is
    not inside — to the last point inside, by bisection. A state is never left outside."""
    s = np.array(states, float).reshape(-1, 3)
    out = np.flatnonzero(~joint_limit_mask(skeleton, j, s))
    if len(out):
        near = nearest_inside(skeleton, j, s[out])
        still = ~joint_limit_mask(skeleton, j, near, strict=True)
        if still.any():
            a = np.broadcast_to(np.asarray(anchors, float).reshape(-1, 3), s.shape)[out[still]]
            near[still] = _pull_back(skeleton, j, near[still], a)
        s[out] = near
    return s


def _pull_back(skeleton: Skeleton, j: int, states: np.ndarray, anchors: np.ndarray) -> np.ndarray:
    rest = skeleton.rest_state[j]
    anchors = np.array(anchors, float)
    bad_anchor = ~joint_limit_mask(skeleton, j, anchors, strict=True)
    anchors[bad_anchor] = rest
    target = np.where(wrapped_dofs(skeleton)[j], nearest_branch(states, anchors), states)
    lo = np.zeros(len(states))  # fraction of the way from anchor to target known inside
    hi = np.ones(len(states))
    for _ in range(BISECTION_STEPS):
        mid = (lo + hi) / 2
        ok = joint_limit_mask(skeleton, j, anchors + mid[:, None] * (target - anchors), strict=True)
        lo = np.where(ok, mid, lo)
        hi = np.where(ok, hi, mid)
    out = anchors + lo[:, None] * (target - anchors)
    out[:, ~skeleton.free[j]] = rest[~skeleton.free[j]]
    return out


def check_state(skeleton: Skeleton, joint: int, state) -> None:
    """Raise :class:`LimitViolation` if (θ, φ, ψ) is not a state this joint may take."""
    name = skeleton.names[joint]
    s = np.asarray(state, float)
    for k in range(3):
        if not skeleton.free[joint, k] and abs(s[k] - skeleton.rest_state[joint, k]) > 1e-9:
            raise LimitViolation(
                name,
                DOF_NAMES[k],
                float(s[k]),
                f"fixed at {skeleton.rest_state[joint, k]:g}° ({skeleton.motion_label(joint)} joint)",
            )
    v = skeleton.limits[joint].violation(name, s)
    if v is not None:
        raise v


def random_in_limit_states(skeleton: Skeleton, count: int, rng, spread: float = 60.0) -> np.ndarray:
    """(count, J, 3) states drawn uniformly within ±``spread`` degrees of the rest state on each
    free degree of freedom and kept only when inside the joint's limits (rejection sampling,
    many tries per joint at once) — random poses for property tests and benchmarks."""
    j = len(skeleton)
    out = np.broadcast_to(skeleton.rest_state, (count, j, 3)).copy()
    for i in range(j):
        free = skeleton.free[i]
        todo = np.arange(count)
        for _ in range(50):
            if len(todo) == 0:
                break
            tries = 40
            trial = np.broadcast_to(skeleton.rest_state[i], (len(todo) * tries, 3)).copy()
            trial[:, free] = skeleton.rest_state[i, free] + rng.uniform(-spread, spread, (len(trial), int(free.sum())))
            ok = skeleton.limits[i].inside(trial).reshape(len(todo), tries)
            hit = ok.any(axis=1)
            first = np.argmax(ok, axis=1)
            out[todo[hit], i] = trial.reshape(len(todo), tries, 3)[hit, first[hit]]
            todo = todo[~hit]
    return out
