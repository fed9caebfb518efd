"""Analytic reach of a two-segment limb inside its joint limits (thesis section 3.2.1, after
Korien; docs/design.md section 3 "Reach").

A limb is upper joint U (shoulder, hip: spherical + twist), middle joint M (elbow, knee: a
flexion joint whose pole runs along the upper segment) and end joint E (wrist, ankle). To put E
on a goal G, with everything above U fixed:

1. w = G − U in U's limit frame; |w| must lie in the reach of the two segments;
2. M's flexion θ_M from the triangle (thesis step 2, in half-angle form so the straight and
   the folded limb stay exact), checked against M's θ limits;
3. the upper-segment direction u lies on a small circle about ŵ (the elbow circle,
   CIR(φ) of the thesis) of angular radius β, parameterised by the swivel α;
4. ARC1 — the swivel values for which U's twist ψ_U (which, with the swivel, sets where the
   elbow plane points) lies in U's ψ limits. U's swing-twist matrix S(α) is affine in
   (cos α, sin α), and ψ_U = 2·atan2(S₁₀ − S₀₁, 1 + tr S) (the quaternion's twist), so each
   ψ limit is one equation ``A cos α + B sin α = C`` — the thesis's ARC1, there taken from
   the elbow's φ limits;
5. ARC2 — the swivel values whose u lies in U's limit patch: circle ∩ each edge's arc,
   θ limits (small circles about the pole) and φ limits (meridians), again
   ``A cos α + B sin α = C`` (``aohm.kinematics.sphere``);
6. the circle is cut at every root; each piece is feasible or not as its midpoint is, which
   settles "all inside / all outside" (thesis Fig. 3.8c-d) with no special case. A spurious
   cut only splits a piece, so the feasible set is exact as long as no true root is missed,
   and every constraint's true roots are among its candidates;
7. the swivel is chosen by a policy: closest to the current pose, the middle of the widest
   interval (IKAN's choose_largest_range), an explicit angle, or a pole target. U gets
   (θ, φ, ψ), M its θ; M's twist and E's state are kept.

Everything is vectorised over N goals (``solve`` / ``reach_batch``: spline paths, drags). A
single goal takes the same steps on plain floats (``solve_one``), several times faster than
arrays of one row: the formulas are written once (``swivel_math``) and run on either; a test
keeps the two paths in agreement. Angles are radians inside, degrees in
poses. The swivel α = 0 is where the middle joint goes when the limb bends from rest (the elbow
back, the knee forward), increasing right-handedly about ŵ.

The modules: ``limb`` (the limb and the frame it hangs from), ``components`` (vectors and
matrices as components, floats or arrays), ``swivel_math`` (the formulas, for floats and
arrays alike), ``swivel`` (the elbow circle, ARC1 ∩ ARC2 and the closest
feasible swivel, on arrays), ``swivel_policy`` (closest / largest / angle / pole, read once),
``reasons`` (why a goal is out of reach), ``solution`` (what a solve found), ``reach_one``
(one goal on plain floats) and this one (the solve paths and the public API, which
re-exports the others' public names).
"""

from __future__ import annotations

import numpy as np

from aohm.kinematics import sphere
from aohm.kinematics import swivel_math as sm
from aohm.kinematics.limb import REACH_SLACK, Limb, limb_of, limb_or_error, parent_frames, reach_distance_range
from aohm.kinematics.reach_one import solve_one
from aohm.kinematics.reasons import FLEXION, NO_BOTH, NO_CIRCLE, NO_PATCH, NO_TWIST, OK, TOO_CLOSE, TOO_FAR, reason_text
from aohm.kinematics.solution import CutCircles, LimbSolve, intervals
from aohm.kinematics.swivel import (
    ElbowCircle,
    SwivelCircle,
    at_swivel,
    closest_feasible,
    cut_circles,
    elbow_circles,
    merged_intervals,
)
from aohm.kinematics.swivel_math import ARRAYS, END_MARGIN
from aohm.kinematics.swivel_policy import CLOSEST, LARGEST, POLE, SwivelPolicy
from aohm.model.pose import Pose
from aohm.model.rotation import direction
from aohm.model.skeleton import Skeleton

__all__ = [
    "Limb",
    "limb_of",
    "limb_or_error",
    "parent_frames",
    "reach_distance_range",
    "REACH_SLACK",
    "END_MARGIN",
    "OK",
    "TOO_FAR",
    "TOO_CLOSE",
    "FLEXION",
    "NO_PATCH",
    "NO_TWIST",
    "NO_BOTH",
    "NO_CIRCLE",
    "reason_text",
    "LimbSolve",
    "intervals",
    "merged_intervals",
    "SwivelCircle",
    "SwivelPolicy",
    "solve",
    "reach_batch",
    "swivel_circle",
]


def _swivel_target(limb: Limb, c: ElbowCircle, frames, origin, angles, policy: SwivelPolicy):
    n = len(c.dist)
    if policy.kind == CLOSEST:
        cur = np.radians(angles[:, limb.upper])
        return sm.swivel_of(sm.direction_of(cur[:, 0], cur[:, 1], ARRAYS), c.e1, c.e2, ARRAYS)
    if policy.kind == LARGEST:
        return np.zeros(n)  # replaced per row after the pieces are known
    if policy.kind == POLE:  # the elbow/knee points at it
        local = np.einsum("nba,nb->na", frames, policy.poles(n) - origin)
        return sm.swivel_of((local[:, 0], local[:, 1], local[:, 2]), c.e1, c.e2, ARRAYS)
    return policy.angles(n)


def solve(sk: Skeleton, limb: Limb, roots, angles, goals, swivel="closest") -> LimbSolve:
    """Vectorised reach of ``limb``'s end joint to goals (N, 3) from poses (N,) given as roots
    (N, 3) and angles (N, J, 3) in degrees; one goal takes the single-goal path (``reach_one``,
    the same formulas on floats)."""
    roots = np.asarray(roots, float).reshape(-1, 3)
    goals = np.asarray(goals, float)
    policy = SwivelPolicy.parse(swivel, len(roots))
    if len(roots) == 1 and goals.size == 3:
        return solve_one(sk, limb, roots[0], np.asarray(angles, float).reshape(len(sk), 3), goals.reshape(3), policy)
    angles = np.asarray(angles, float).reshape(len(roots), len(sk), 3)
    goals = np.broadcast_to(goals, roots.shape)
    frames, origin = parent_frames(sk, limb, roots, angles)
    w = np.einsum("nba,nb->na", frames, goals - origin)
    c = elbow_circles(limb, w, angles[:, limb.middle, 0])
    pieces = cut_circles(limb, c, np.radians(angles[:, limb.upper, 2]))
    target = _swivel_target(limb, c, frames, origin, angles, policy)
    if policy.kind == LARGEST:
        for i in range(len(target)):
            ivs = merged_intervals(pieces.starts[i], pieces.stops[i], pieces.feasible[i])
            if ivs:
                target[i] = sphere.interval_middle(sphere.largest_interval(ivs))
    alpha, found = closest_feasible(pieces, target)
    code = np.array(c.code)
    none = (code == OK) & ~found
    if none.any():
        patch_any = (pieces.patch & (pieces.stops > pieces.starts)).any(axis=1)
        twist_any = (pieces.twist & (pieces.stops > pieces.starts)).any(axis=1)
        code[none & ~patch_any] = NO_PATCH
        code[none & patch_any & ~twist_any] = NO_TWIST
        code[none & patch_any & twist_any] = NO_BOTH
    ok = code == OK
    u, _, _, psi = at_swivel(limb, c, alpha[:, None])
    lim = sk.limits[limb.upper]
    cur = angles[:, limb.upper]
    new_u = np.stack(
        sm.upper_state(
            tuple(x[:, 0] for x in u), psi[:, 0], c.straight, cur[:, 1], cur[:, 2], lim.phi, lim.psi, ARRAYS
        ),
        axis=-1,
    )
    out = angles.copy()
    out[:, limb.upper] = np.where(ok[:, None], new_u, cur)
    out[:, limb.middle, 0] = np.where(ok, np.degrees(c.flex), angles[:, limb.middle, 0])
    return LimbSolve(
        limb, np.where(ok, alpha, np.nan), ok, code, out, c.dist, CutCircles(limb, c, pieces, frames, origin)
    )


def reach_batch(skeleton: Skeleton, roots, angles, joint: str, goals, swivel="closest"):
    """Put ``joint`` on goals (F, 3), one per frame: (angles_out (F, J, 3), ok (F,), reasons).

    ``swivel``: "closest" (to each frame's own pose: pass the previous frame's result for a
    smooth path), "largest", one angle in degrees or one per frame (F,) — (F, 1) when F is 3 —,
    or a pole target: one world point (3,) or one per frame (F, 3) (``swivel_policy.SwivelPolicy``). Frames where the goal is out of reach keep their input angles;
    ``reasons`` says why (None where reached)."""
    limb = limb_or_error(skeleton, joint)
    goals = np.asarray(goals, float).reshape(-1, 3)
    roots = np.broadcast_to(np.asarray(roots, float), goals.shape)
    angles = np.broadcast_to(np.asarray(angles, float), (len(goals), len(skeleton), 3))
    sol = solve(skeleton, limb, roots, angles, goals, swivel)
    reasons = [None if k else reason_text(sol, i) for i, k in enumerate(sol.ok)]
    return sol.angles, sol.ok, reasons


def swivel_circle(skeleton: Skeleton, pose: Pose, joint: str, goal) -> SwivelCircle:
    limb = limb_or_error(skeleton, joint)
    sol = solve(skeleton, limb, pose.root, pose.angles, np.asarray(goal, float)[None])
    gc = sol.swivels.circle(0)
    fr = gc.frame
    feas = intervals(sol, 0, "feasible")
    cur = np.radians(pose.angles[limb.upper])
    current = float(sphere.circle_angle(gc.axis, gc.e1, gc.e2, direction(cur[0], cur[1])))
    return SwivelCircle(
        centre=gc.origin + fr @ (limb.upper_length * gc.cb * gc.axis),
        axis=fr @ gc.axis,
        radius=float(limb.upper_length * gc.sb),
        e1=fr @ gc.e1,
        e2=fr @ gc.e2,
        feasible=feas,
        blocked=sphere.complement_intervals(feas),
        twist_ok=intervals(sol, 0, "twist"),
        patch_ok=intervals(sol, 0, "patch"),
        reason=reason_text(sol, 0),
        current=current,
    )
