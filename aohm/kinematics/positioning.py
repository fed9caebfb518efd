"""Joint positioning: put a named joint on a 3-D goal (thesis section 3.2.1; docs/design.md
section 3 "Reach"), choosing the method by where the joint hangs:

* the root, or a joint attached to it (the torso): translate the body — the thesis's
  "positioning a joint which is attached to torso ... means a translation";
* a joint one segment below a spherical joint (elbow via shoulder, knee via hip): the goal
  must lie on the sphere the segment sweeps; solve the parent's (θ, φ), keep its twist;
  an off-sphere goal is reported (or projected, on request);
* the end of a two-segment limb (wrist, ankle): the analytic reach (``aohm.kinematics.reach``);
  for a limb of free, unlimited 3-DOF joints (an imported capture), the two-bone solution of
  ``aohm.kinematics.free_limb``;
* anything else, several goals at once, or points to keep in place: damped least squares
  with limits (``aohm.kinematics.dls``, the thesis's reference [2]).

The input pose is never modified; a failed solve returns it unchanged (or, with
``best_effort=True``, the pose that gets as close as the limits allow).
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from aohm.errors import Unreachable
from aohm.kinematics import reach as reach_mod
from aohm.kinematics.dls import REACHED, point_index, point_joint, solve_dls
from aohm.kinematics.fk import forward_pose
from aohm.kinematics.free_limb import free_limb_ending_at, solve_free_limb
from aohm.kinematics.reach_one import solve_one
from aohm.kinematics.reasons import GoalError
from aohm.kinematics.swivel_math import ARRAYS, limb_end
from aohm.kinematics.swivel_policy import SwivelPolicy
from aohm.model.limits import on_range_branch
from aohm.model.pose import Pose, into_limits, limit_mask
from aohm.model.rotation import polar_angles
from aohm.model.skeleton import Skeleton

#: least-squares iterations a drag's live preview allows an imported limb's unreachable goal
#: (the release solves in full)
QUICK_DLS = 12

#: A goal this close to the sphere a segment sweeps counts as on it (cm).
ON_SPHERE = 1e-6

#: Feasible swivel intervals (radians), or None where there are none to give.
Intervals = list[tuple[float, float]] | None


@dataclass
class PositionResult:
    status: str  # "reached" | "unreachable"
    reason: str | None  # why unreachable, in the animator's words
    pose: Pose  # a copy: the new pose, or the input/best effort when unreachable
    changed: dict[str, np.ndarray]  # joint -> new (θ, φ, ψ) degrees, only joints that changed
    achieved: np.ndarray  # (3,) where the joint ended up
    distance: float  # remaining distance to the goal, cm
    #: feasible swivel intervals (radians), or a function giving them: see :attr:`intervals`
    _intervals: Intervals | Callable[[], Intervals] = field(default=None, repr=False, compare=False)
    method: str = ""  # "translate" | "sphere" | "reach" | "dls"
    swivel: float | None = None  # the chosen swivel (radians), for two-segment reach
    distances: dict[str, float] = field(default_factory=dict)  # every goal / kept point (DLS)

    @property
    def intervals(self) -> list[tuple[float, float]] | None:
        """The feasible swivel intervals (radians) of a two-segment reach, computed on first use
        when given as a function: a drag step never reads them, and finding them costs the
        reach solver more than the solve itself."""
        if callable(self._intervals):
            self._intervals = self._intervals()
        return self._intervals

    @intervals.setter
    def intervals(self, value) -> None:
        self._intervals = value

    @property
    def reached(self) -> bool:
        return self.status == "reached"

    def raise_if_unreachable(self) -> None:
        if self.status != "reached":
            raise Unreachable(self.reason or "unreachable", self.distance)


def _goal(goal) -> np.ndarray:
    try:
        g = np.array(goal, float)
    except (TypeError, ValueError):
        raise GoalError(f"a goal is three numbers x y z (cm), not {goal!r}") from None
    if g.shape != (3,):
        raise GoalError(f"a goal is three numbers x y z (cm), got shape {g.shape}")
    if not all(map(math.isfinite, g.tolist())):
        raise GoalError(f"the goal {g.tolist()} is not a finite point")
    return g


def _changed(skeleton: Skeleton, before: Pose, after: Pose) -> dict[str, np.ndarray]:
    diff = np.any(before.angles != after.angles, axis=1)
    return {skeleton.names[j]: after.angles[j].copy() for j in np.flatnonzero(diff)}


def _where(skeleton: Skeleton, pose: Pose, name: str) -> np.ndarray:
    posed = forward_pose(skeleton, pose)
    kind, i = point_index(skeleton, name)
    return (posed.positions[i] if kind == "joint" else posed.effectors[i]).copy()


def _result(skeleton, pose, new, name, goal, status, reason, method, achieved=None, **kw) -> PositionResult:
    achieved = _where(skeleton, new, name) if achieved is None else np.array(achieved, float)
    return PositionResult(
        status,
        reason,
        new,
        _changed(skeleton, pose, new),
        achieved,
        float(np.linalg.norm(achieved - goal)),
        method=method,
        **kw,
    )


def attached_to_torso(skeleton: Skeleton, joint: int) -> bool:
    """The root and the joints hanging directly from it: positioning them moves the body."""
    return joint == 0 or skeleton.parents[joint] == 0


def position_joint(
    skeleton: Skeleton,
    pose: Pose,
    joint: str,
    goal,
    *,
    swivel="closest",
    project: bool = False,
    best_effort: bool = False,
    keep=(),
    quick: bool = False,
) -> PositionResult:
    """Put ``joint`` (a joint or end-effector name) on ``goal`` (world cm); see the module doc.

    ``quick`` (with ``best_effort``, for a drag's live preview): an unreachable goal gets the
    near pose the analytic reach finds (bisection along the line to the goal, a fixed sample of
    limb states) without the least-squares polish, which costs 15–70 ms against about 2; the
    drag solves once more without ``quick`` on release, so the pose kept is the nearest one."""
    g = _goal(goal)
    swivel = SwivelPolicy.parse(swivel)
    kind, j = point_index(skeleton, joint)
    keep = tuple(k for k in keep if k != joint)
    for k in keep:
        point_index(skeleton, k)
    # nothing below writes into ``pose``: results are new Pose objects (copies)
    if keep and kind == "joint":
        # the least change first: if the joint's own method leaves the kept points where they
        # are (a wrist's reach never moves the feet), that is the answer
        first = position_joint(skeleton, pose, joint, g, swivel=swivel, project=project)
        if first.reached and all(
            np.linalg.norm(_where(skeleton, first.pose, k) - _where(skeleton, pose, k)) <= 1e-9 for k in keep
        ):
            return first
    if keep or kind == "effector":
        return _by_dls(skeleton, pose, {joint: g}, None, keep, best_effort)
    if attached_to_torso(skeleton, j):
        new = _posed_as(pose, pose.root + (g - _where(skeleton, pose, joint)), pose.angles.copy())
        return _result(skeleton, pose, new, joint, g, "reached", None, "translate")
    limb = reach_mod.limb_of(skeleton, joint)
    if limb is not None and _slides(skeleton, pose, (*limb.ancestors, limb.upper, limb.middle, limb.end)):
        # the analytic reach takes the limb's offsets as fixed: with a joint of its chain slid
        # (a capture's position channels), least squares on the whole figure's FK instead
        return _by_dls(
            skeleton, pose, {joint: g}, None, (), best_effort, iterations=QUICK_DLS if quick and best_effort else None
        )
    if limb is not None:
        return _by_reach(skeleton, pose, limb, joint, g, swivel, best_effort, quick)
    free = free_limb_ending_at(skeleton, j)
    if free is not None:  # an imported capture's arm or leg: no limits, 3 DOF everywhere
        new, reason = solve_free_limb(skeleton, pose, free, g, swivel)
        if new is not None:
            return _result(skeleton, pose, new, joint, g, "reached", None, "free limb")
        if not best_effort:
            return _result(skeleton, pose, pose.copy(), joint, g, "unreachable", reason, "free limb")
        return _by_dls(skeleton, pose, {joint: g}, None, (), best_effort, iterations=QUICK_DLS if quick else None)
    p = int(skeleton.parents[j])
    if skeleton.free[p, 0] and skeleton.free[p, 1] and not skeleton.flexion[p] and skeleton.axis_child[p] == j:
        return _by_sphere(skeleton, pose, p, joint, g, project, best_effort)
    return _by_dls(
        skeleton, pose, {joint: g}, None, (), best_effort, iterations=QUICK_DLS if quick and best_effort else None
    )


def _posed_as(pose: Pose, root, angles) -> Pose:
    """A new pose with ``root`` and ``angles`` and the shifts of ``pose`` (kinematics turns
    joints and moves the body; it never changes how a capture's joints slide)."""
    return Pose(root, angles, None if pose.shifts is None else pose.shifts.copy())


def _slides(skeleton: Skeleton, pose: Pose, joints) -> bool:
    """Whether any of ``joints`` is moved from its offset in ``pose``."""
    if pose.shifts is None:
        return False
    return bool(np.any(pose.shifts[np.asarray(joints, int)]))


def position_many(skeleton: Skeleton, pose: Pose, goals: dict, weights: dict | None = None, keep=()) -> PositionResult:
    """Several joints on several goals at once, each pulled with its weight (default 1); the
    heavier a goal, the closer it gets when they cannot all be met (thesis reference [2])."""
    if not goals:
        raise GoalError("position_many needs at least one goal")
    gs = {}
    for n, g in goals.items():
        point_index(skeleton, n)
        gs[n] = _goal(g)
    for k in keep:
        point_index(skeleton, k)
    for n in weights or {}:
        if n not in gs:
            raise GoalError(f"a weight for {n}, which has no goal")
    keep = tuple(k for k in keep if k not in gs)
    start = pose.copy()
    if not keep:
        # goals on separate limbs are independent: the analytic reach settles each exactly,
        # and whatever it reaches seeds the least-squares solve for the rest
        limbs = {n: reach_mod.limb_of(skeleton, n) if n in skeleton.index else None for n in gs}
        uppers = [lb.upper for lb in limbs.values() if lb is not None]
        if len(set(uppers)) == len(uppers):
            for n, lb in limbs.items():
                if lb is None:
                    continue
                sol = reach_mod.solve(skeleton, lb, start.root, start.angles, gs[n][None])
                if sol.ok[0]:
                    start = _posed_as(start, start.root, sol.angles[0])
            if all(lb is not None for lb in limbs.values()):
                dist = _distances(skeleton, start, gs, ())
                if max(dist.values()) <= REACHED:
                    first = next(iter(gs))
                    out = _result(skeleton, pose, start, first, gs[first], "reached", None, "reach", distances=dist)
                    out.distance = max(dist.values())
                    return out
    out = _by_dls(skeleton, start, gs, weights, keep, best_effort=False)
    if out.status != "reached":  # unreachable: the input pose, unchanged
        out = _result(
            skeleton,
            pose,
            pose.copy(),
            next(iter(gs)),
            gs[next(iter(gs))],
            "unreachable",
            out.reason,
            "dls",
            distances=_distances(skeleton, pose, gs, keep),
        )
        out.distance = max(out.distances[n] for n in gs)
    else:
        out.changed = _changed(skeleton, pose, out.pose)
    return out


# --- the cases --------------------------------------------------------------------------------
def _by_reach(skeleton, pose, limb, joint, g, swivel, best_effort, quick=False) -> PositionResult:
    sol = solve_one(skeleton, limb, pose.root, pose.angles, g, swivel)
    ivs = lambda: reach_mod.intervals(sol, 0)  # noqa: E731 (computed on first use)
    if sol.ok[0]:
        # only the limb's two joints changed: their new states, the rest of the pose as it was,
        # and the end joint's position from the limb's own forward kinematics (sol.achieved)
        angles = sol.angles[0]
        new = _posed_as(pose, pose.root.copy(), angles)
        changed = {}
        for j in (limb.upper, limb.middle):
            row = angles[j]
            if row.tolist() != pose.angles[j].tolist():
                changed[skeleton.names[j]] = row.copy()
        assert sol.achieved is not None  # a reached goal's solve says where the end joint got
        return PositionResult(
            "reached",
            None,
            new,
            changed,
            np.array(sol.achieved),
            math.dist(sol.achieved, g.tolist()),
            _intervals=ivs,
            method="reach",
            swivel=float(sol.alpha[0]),
        )
    reason = reach_mod.reason_text(sol, 0)
    if not best_effort:
        return _result(skeleton, pose, pose.copy(), joint, g, "unreachable", reason, "reach", _intervals=ivs)
    best: Pose | None = None
    if sol.code[0] in (reach_mod.TOO_FAR, reach_mod.TOO_CLOSE, reach_mod.FLEXION):
        # as near as the limb's length and the middle joint's flexion allow, along the same line
        near, far = reach_mod.reach_distance_range(limb)
        gc = sol.swivels.circle(0)
        d = float(np.clip(sol.dist[0], near * (1 + 1e-9) + 1e-9, far * (1 - 1e-9)))
        g2 = gc.origin + gc.frame @ (gc.axis * d)
        sol2 = reach_mod.solve(skeleton, limb, pose.root, pose.angles, g2[None], swivel)
        if sol2.ok[0]:
            best = _posed_as(pose, pose.root.copy(), sol2.angles[0])
    if best is None:
        # the preview bisects to 1/4096 of the way (0.02 cm on a metre), the release to 2^-24
        best = _towards(skeleton, pose, limb, joint, g, swivel, steps=12 if quick else 24, polish=not quick)
    return _result(skeleton, pose, best, joint, g, "unreachable", reason, "reach", _intervals=ivs)


def _towards(skeleton, pose, limb, joint, g, swivel, steps: int = 24, polish: bool = True) -> Pose:
    """The nearest pose found to an unreachable goal, inside the limits.

    Two starts: the farthest point the analytic reach still makes on the line from where the
    joint is to the goal (bisection — the start is reachable, being the current pose), and the
    nearest of a fixed sample of in-limit limb states; least squares polishes the better one."""
    here = _where(skeleton, pose, joint)
    best, lo, hi = pose.copy(), 0.0, 1.0
    for _ in range(steps):
        t = (lo + hi) / 2
        sol = solve_one(skeleton, limb, pose.root, best.angles, here + t * (g - here), swivel)
        if sol.ok[0]:
            lo, best = t, _posed_as(pose, pose.root.copy(), sol.angles[0])
        else:
            hi = t
    d_best = float(np.linalg.norm(_where(skeleton, best, joint) - g))
    sample = _limb_sample(skeleton, limb)
    if len(sample):
        # the limb's forward kinematics for the whole sample at once:
        # end = U + F·S_U·(l_u z + l_l K·d(θ_M, φ_M)), K = C_U·L_M
        frames, origin = reach_mod.parent_frames(skeleton, limb, pose.root[None], pose.angles[None])
        r = np.radians(sample)
        k_mat = skeleton.rest_correction[limb.upper] @ skeleton.limit_frames[limb.middle]
        v = limb_end(
            tuple(map(tuple, k_mat)),
            (r[:, 0], r[:, 1], r[:, 2]),
            r[:, 3],
            np.radians(pose.angles[limb.middle, 1]),
            limb.upper_length,
            limb.lower_length,
            ARRAYS,
        )
        ends = origin[0] + np.stack(v, axis=-1) @ frames[0].T
        k = int(np.argmin(np.linalg.norm(ends - g, axis=1)))
        d = float(np.linalg.norm(ends[k] - g))
        if d < d_best:
            cand = pose.copy()
            cand.angles[limb.upper] = sample[k, :3]
            cand.angles[limb.middle, 0] = sample[k, 3]
            best, d_best = cand, d
    if not polish:
        return best
    res = solve_dls(skeleton, best, {joint: g}, movers=[limb.upper, limb.middle], move_root=False, iterations=25)
    return res.pose if res.distances[joint] < d_best else best


_SAMPLES: "weakref.WeakKeyDictionary[Skeleton, dict]" = weakref.WeakKeyDictionary()


def _limb_sample(skeleton, limb, n: int = 2000) -> np.ndarray:
    """A fixed, seeded sample of in-limit (θ, φ, ψ) of the upper joint and θ of the middle one."""
    per_skeleton = _SAMPLES.setdefault(skeleton, {})
    got = per_skeleton.get(limb.upper)
    if got is None:
        rng = np.random.default_rng(0)
        lim = skeleton.limits[limb.upper]
        s = np.column_stack([rng.uniform(0, 180, 8 * n), rng.uniform(-180, 180, 8 * n), rng.uniform(-180, 180, 8 * n)])
        s = s[lim.inside(s)][:n]
        lo, hi = limb.flexion_range if limb.flexion_range is not None else (0.0, 180.0)
        got = per_skeleton[limb.upper] = np.column_stack([s, rng.uniform(lo, hi, len(s))])
    return got


def _by_sphere(skeleton, pose, p, joint, g, project, best_effort) -> PositionResult:
    posed = forward_pose(skeleton, pose)
    j = skeleton.index[joint]
    pp = skeleton.parents[p]
    frame = posed.rotations[pp] @ skeleton.limit_frames[p]
    v = frame.T @ (g - posed.positions[p])
    r = float(np.linalg.norm(v))
    length = float(np.linalg.norm(skeleton.offsets[j]))
    pname = skeleton.names[p]
    reason = None
    if r < 1e-9:
        reason = f"the goal is on {pname} itself; {joint} stays {length:.4g} cm from it"
        return _result(skeleton, pose, pose.copy(), joint, g, "unreachable", reason, "sphere")
    off = abs(r - length)
    if off > ON_SPHERE and not project:
        reason = (
            f"off the sphere by {off:.4g} cm: {joint} moves on a sphere of radius {length:.4g} cm "
            f"about {pname} (ask to project the goal onto it)"
        )
    t, ph = polar_angles(v / r)
    state = pose.angles[p].copy()
    state[0], state[1] = np.degrees(t), np.degrees(ph) if t > 1e-12 else state[1]
    lim = skeleton.limits[p]
    if lim.phi is not None and t > 1e-12:  # φ on its range's branch, as the reach writes it
        state[1] = on_range_branch(state[1], lim.phi)
    inside = bool(lim.inside(state))
    if not inside and reason is None:
        reason = f"outside the {pname} limits: {lim.violation(pname, state)}"
    if reason is None:  # on the sphere (or projected onto it, as asked) and inside the limits
        new = pose.copy()
        new.angles[p] = state
        return _result(skeleton, pose, new, joint, g, "reached", None, "sphere")
    if best_effort:
        if not inside:
            state = into_limits(skeleton, p, state, pose.angles[p])[0]
        if lim.inside(state):
            new = pose.copy()
            new.angles[p] = state
            return _result(skeleton, pose, new, joint, g, "unreachable", reason, "sphere")
    return _result(skeleton, pose, pose.copy(), joint, g, "unreachable", reason, "sphere")


def _by_dls(skeleton, pose, goals, weights, keep, best_effort, iterations=None) -> PositionResult:
    res = solve_dls(skeleton, pose, goals, weights, keep, **({} if iterations is None else {"iterations": iterations}))
    first = next(iter(goals))
    g = goals[first]
    ok = res.converged and bool(limit_mask(skeleton, res.pose.angles).all())
    new = res.pose if (ok or best_effort) else pose.copy()
    reason = None
    if not ok:
        worst = max(res.distances, key=lambda name: res.distances[name])
        what = "kept in place" if worst in keep else "its goal"
        reason = f"could not reach within the joint limits: {worst} stays {res.distances[worst]:.4g} cm from {what}"
    out = _result(
        skeleton,
        pose,
        new,
        first,
        g,
        "reached" if ok else "unreachable",
        reason,
        "dls",
        distances=res.distances if (ok or best_effort) else _distances(skeleton, pose, goals, keep),
    )
    if len(goals) > 1:
        out.distance = max(out.distances[n] for n in goals)
    return out


def _distances(skeleton, pose, goals, keep) -> dict[str, float]:
    out = {n: float(np.linalg.norm(_where(skeleton, pose, n) - g)) for n, g in goals.items()}
    out.update(dict.fromkeys(keep, 0.0))
    return out


__all__ = [
    "PositionResult",
    "position_joint",
    "position_many",
    "GoalError",
    "attached_to_torso",
    "REACHED",
    "point_joint",
]
