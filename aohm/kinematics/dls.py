"""Damped least squares with joint limits: several weighted goals at once (thesis section 3.2.1,
its reference [2]: Badler et al. 1986, "positioning by multiple constraints").

Each iteration builds the Jacobian of every goal point with respect to every free degree of
freedom of the chains involved by central differences — one batched forward-kinematics call
over 2·n + 1 perturbed poses — and takes a Levenberg–Marquardt step

    Δ = Jᵀ (J Jᵀ + λ² I)⁻¹ e,

with e the weighted position errors. The step is projected back into the joint limits (each
moved joint's state brought to the nearest in-limit state, ``aohm.model.pose.into_limits``) and kept only if it lowers the weighted
error; λ adapts (halved after a good step, tripled after a bad one). Points the animator wants
to *keep* (feet on the floor while a hand moves) are goals at their current positions with a
heavy weight; the body translation and the root's rotation join the unknowns then, so the
figure can lean and shift.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.errors import AohmError
from aohm.kinematics.fk import forward
from aohm.model.limits import wrap_degrees
from aohm.model.pose import Pose, into_limits, limit_mask, wrapped_dofs
from aohm.model.skeleton import Skeleton

#: Weight of a kept point relative to an ordinary goal of weight 1.
KEEP_WEIGHT = 100.0
#: A goal counts as reached within this distance (cm).
REACHED = 1e-6
MAX_SWING = 0.1  # radians per iteration, the largest change of any angle
_STEP = 1e-6  # central-difference step: radians for angles, cm for the translation
#: Restarts from a stuck (unconverged) pose, and how far each turns the moved joints (degrees).
RESTARTS = 3
KICK_DEGREES = 25.0
RESTART_ITERATIONS = 30


@dataclass
class DlsResult:
    pose: Pose
    distances: dict[str, float]  # every goal and kept point: remaining distance, cm
    converged: bool
    iterations: int


def point_index(skeleton: Skeleton, name: str) -> tuple[str, int]:
    """("joint", i) or ("effector", k) for a joint or end-effector name (``RWRIST.end``)."""
    if name in skeleton.index:
        return "joint", skeleton.index[name]
    if name in skeleton.effector_names:
        return "effector", skeleton.effector_names.index(name)
    skeleton.joint_index(name)  # raises UnknownJoint naming the joints
    raise AssertionError


def point_joint(skeleton: Skeleton, name: str) -> int:
    """The joint whose motion carries the point: the joint itself, or an effector's joint."""
    kind, i = point_index(skeleton, name)
    return i if kind == "joint" else int(skeleton.effector_joints[i])


def _positions(skeleton, posed, points):
    cols = []
    for kind, i in points:
        cols.append(posed.positions[:, i] if kind == "joint" else posed.effectors[:, i])
    return np.stack(cols, axis=1)  # (F, T, 3)


def movers_for(skeleton: Skeleton, names, include_root: bool) -> list[int]:
    """Joints above the named points (the chains from the root), root included or not."""
    out: set[int] = set()
    for n in names:
        kind, i = point_index(skeleton, n)
        top = i if kind == "joint" else int(skeleton.effector_joints[i])
        chain = skeleton.chain(skeleton.names[top])
        if kind == "joint":
            chain = chain[:-1]  # a joint's own rotation does not move the joint
        out.update(chain)
    if not include_root:
        out.discard(0)
    return sorted(out)


def solve_dls(
    skeleton: Skeleton,
    pose: Pose,
    goals: dict,
    weights: dict | None = None,
    keep=(),
    movers=None,
    move_root: bool | None = None,
    iterations: int = 200,
    tolerance: float = REACHED,
) -> DlsResult:
    """Move the free degrees of freedom of ``movers`` (default: the chains above the goals and
    kept points) so the named points reach ``goals`` {name: xyz}, within the joint limits."""
    weights = dict(weights or {})
    keep = tuple(keep)
    move_root = bool(keep) if move_root is None else move_root
    base = forward(skeleton, pose.root, pose.angles, pose.shifts)
    names = list(goals) + [k for k in keep if k not in goals]
    points = [point_index(skeleton, n) for n in names]
    rows: list[np.ndarray] = []
    w = []
    for n, (kind, i) in zip(names, points):
        if n in goals:
            rows.append(np.asarray(goals[n], float))
            w.append(float(weights.get(n, 1.0)))
        else:
            rows.append(base.positions[i] if kind == "joint" else base.effectors[i])
            w.append(KEEP_WEIGHT)
    targets = np.array(rows)
    if np.any(np.asarray(w) < 0) or not np.all(np.isfinite(w)):
        raise AohmError("goal weights must be finite and not negative")
    sw = np.sqrt(np.repeat(w, 3))

    if movers is None:
        movers = movers_for(skeleton, names, include_root=move_root)
    dofs = [(j, k) for j in movers for k in range(3) if skeleton.free[j, k]]
    nv = len(dofs) + (3 if move_root else 0)
    if nv == 0:
        raise AohmError(f"no joint can move {', '.join(goals)}: there is no chain to solve")
    dj = np.array([d[0] for d in dofs], int)
    dk = np.array([d[1] for d in dofs], int)
    moved = sorted(set(dj.tolist()))
    periodic_phi = wrapped_dofs(skeleton)[:, 1]

    root = pose.root.astype(float).copy()
    angles = pose.angles.astype(float).copy()

    def evaluate(roots, angs):
        shifts = None if pose.shifts is None else np.broadcast_to(pose.shifts, np.shape(angs))
        p = _positions(skeleton, forward(skeleton, roots, angs, shifts), points)  # (F, T, 3)
        return (targets[None] - p).reshape(len(roots), -1)

    def cost(e):
        return float(np.sum((sw * e) ** 2))

    def reached(err):
        return np.max(np.linalg.norm(err.reshape(-1, 3), axis=1)) <= tolerance

    def descend(root, angles, err, best, iterations):
        """Levenberg–Marquardt steps from (root, angles) until reached, stuck or out of
        iterations: (root, angles, err, best, iterations used)."""
        lam = 1.0
        it = 0
        held = np.zeros(nv, bool)
        for it in range(1, iterations + 1):
            if reached(err):
                break
            # central differences over all unknowns in one batched forward pass
            roots = np.repeat(root[None], 2 * nv, axis=0)
            angs = np.repeat(angles[None], 2 * nv, axis=0)
            r = np.arange(len(dofs))
            h = np.degrees(_STEP)
            angs[r, dj, dk] += h
            angs[len(dofs) + r, dj, dk] -= h
            if move_root:
                t = np.arange(3)
                roots[2 * len(dofs) + t, t] += _STEP
                roots[2 * len(dofs) + 3 + t, t] -= _STEP
            e = evaluate(roots, angs)
            nd = len(dofs)
            jac = np.empty((len(err), nv))
            jac[:, :nd] = -(e[:nd] - e[nd : 2 * nd]).T / (2 * _STEP)
            if move_root:
                jac[:, nd:] = -(e[2 * nd : 2 * nd + 3] - e[2 * nd + 3 :]).T / (2 * _STEP)
            jw = jac * sw[:, None]
            ew = err * sw
            improved = False
            # joints that met their limits in the last step stay held (an active set), released
            # every few iterations and whenever holding them stops the progress
            if it % 5 == 0:
                held[:] = False
            frozen = held.copy()
            released = False
            for _ in range(12):
                jf = np.where(frozen, 0.0, jw)
                a = jf @ jf.T + lam * lam * np.eye(len(ew))
                step = jf.T @ np.linalg.solve(a, ew)
                # a trust region: linearisation and limit projection only hold for small swings
                big = np.max(np.abs(step[:nd]), initial=0.0) / MAX_SWING
                if big > 1.0:
                    step = step / big
                new_angles = angles.copy()
                new_angles[dj, dk] += np.degrees(step[:nd])
                new_root = root + (step[nd:] if move_root else 0.0)
                blocked = _project(skeleton, new_angles, angles, moved, periodic_phi)
                new_err = evaluate(new_root[None], new_angles[None])[0]
                c = cost(new_err)
                newly = np.zeros(nv, bool)
                newly[:nd] = np.isin(dj, blocked) & ~frozen[:nd]
                if c < best:
                    angles, root, err, best = new_angles, new_root, new_err, c
                    lam = max(lam * 0.5, 1e-3)
                    held = frozen | newly
                    improved = True
                    break
                # a joint pushed against its limits: hold it too, so the others take up the
                # motion; only when none is blocked does the damping grow
                if newly.any():
                    frozen |= newly
                elif frozen.any() and not released:
                    frozen[:] = False
                    held[:] = False
                    released = True
                else:
                    lam *= 3.0
            if not improved:
                break
        return root, angles, err, best, it

    err = evaluate(root[None], angles[None])[0]
    root, angles, err, best, it = descend(root, angles, err, cost(err), iterations)
    # A limited chain can stop in a local minimum short of a reachable goal (the joint limits
    # fold the error surface). Kick it: restart a few times from the stuck pose with the moved
    # joints turned by some tens of degrees (a fixed seed: the same goal gives the same pose),
    # and keep whatever ends nearest.
    kicks = np.random.default_rng(0)
    stuck = not reached(err) and it < iterations and _within_reach(skeleton, base, names, targets, moved, move_root)
    for _ in range(RESTARTS if stuck else 0):
        a = angles.copy()
        a[dj, dk] += kicks.normal(0.0, KICK_DEGREES, len(dj))
        _project(skeleton, a, angles, moved, periodic_phi)
        e = evaluate(root[None], a[None])[0]
        r2, a2, e2, b2, used = descend(root.copy(), a, e, cost(e), min(iterations, RESTART_ITERATIONS))
        it += used
        if b2 < best:
            root, angles, err, best = r2, a2, e2, b2
        if reached(err):
            break
    dist = np.linalg.norm(err.reshape(-1, 3), axis=1)
    result = Pose(root, angles, None if pose.shifts is None else pose.shifts.copy())
    return DlsResult(result, {n: float(d) for n, d in zip(names, dist)}, bool(np.all(dist <= tolerance)), it)


def _within_reach(skeleton: Skeleton, base, names, targets, moved, move_root: bool) -> bool:
    """Whether every target could be reached at all: within the summed segment lengths of its
    chain from the highest moved joint above it (where the body cannot move). A goal beyond
    that stops short whatever the start, so restarting would only cost time."""
    if move_root:
        return True
    moved = {int(m) for m in moved}
    for name, target in zip(names, targets):
        kind, i = point_index(skeleton, name)
        joint = i if kind == "joint" else int(skeleton.effector_joints[i])
        chain = skeleton.chain(skeleton.names[joint])
        top = next((k for k, j in enumerate(chain) if j in moved), None)
        if top is None:
            continue
        length = sum(float(np.linalg.norm(skeleton.offsets[j])) for j in chain[top + 1 :])
        if kind == "effector":
            length += float(np.linalg.norm(skeleton.effector_offsets[i]))
        start = base.positions[chain[top]]
        if np.linalg.norm(np.asarray(target) - start) > length + REACHED:
            return False
    return True


def _project(skeleton: Skeleton, angles, previous, joints, periodic_phi) -> np.ndarray:
    """Bring each moved joint's state back into its limits, in place.

    A negative θ is the same direction as (−θ, φ + 180°): written that way first, so a joint
    sitting on its pole can swing out to every side, and a φ without a plain range is wrapped
    into [-180°, 180°) (``periodic_phi`` (J,): which). Then states outside their limits go to
    the nearest in-limit state, pulled back towards the previous (in-limit) state where that
    misses (``aohm.model.pose.into_limits``). Returns the joints that had to be corrected."""
    joints = np.asarray(joints, int)
    if joints.size == 0:
        return joints
    sph = joints[~skeleton.flexion[joints] & skeleton.free[joints, 1]]
    neg = sph[angles[sph, 0] < 0]
    if neg.size:
        angles[neg, 0] = -angles[neg, 0]
        angles[neg, 1] += 180.0
    wrap = sph[periodic_phi[sph]]
    angles[wrap, 1] = wrap_degrees(angles[wrap, 1])
    bad = joints[~limit_mask(skeleton, angles, joints)]
    for j in bad:
        angles[j] = into_limits(skeleton, j, angles[j], previous[j])[0]
    return bad
