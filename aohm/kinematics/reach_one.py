"""Reach of one goal on plain floats (the N = 1 case of ``aohm.kinematics.reach.solve``).

A single solve (a drag step, a menu command) runs the batched path's own formulas
(``aohm.kinematics.swivel_math``, with the ``FLOATS`` backend): on arrays of one row numpy
spends its time in call overhead, on Python floats the same formulas run several times
faster. What differs is only the order of the work — three shortcuts, none of which changes an
answer (a test keeps the two paths in agreement):

* the swivel a policy names (closest, an angle, a pole target) is tested first: when it is
  inside every limit it is the answer, and the circle is cut into pieces only when the
  intervals are asked for or that swivel is blocked;
* the pieces are then tested nearest the target first, each on first need; polygon edges the
  circle cannot meet are not solved for (a cap test);
* the frame the limb hangs from (``limb.hang_frame`` on floats) is remembered from the last
  call with the same root and states above the limb (a drag keeps the body still).
"""

from __future__ import annotations

import math
import weakref

import numpy as np

from aohm.kinematics import sphere
from aohm.kinematics import swivel_math as sm
from aohm.kinematics.components import FLOATS, mat_tvec, mat_vec, rows_of
from aohm.kinematics.limb import Limb, hang_frame, hang_of
from aohm.kinematics.reasons import NO_BOTH, NO_PATCH, NO_TWIST, OK
from aohm.kinematics.solution import GoalCircle, LimbSolve, SwivelSets
from aohm.kinematics.swivel import ElbowCircle, elbow_circle, merged_intervals
from aohm.kinematics.swivel_policy import CLOSEST, LARGEST, POLE, SwivelPolicy
from aohm.model.skeleton import Skeleton

_ONE: "weakref.WeakKeyDictionary[Limb, dict]" = weakref.WeakKeyDictionary()
#: The cap test that skips polygon edges the circle cannot meet is widened by this (radians):
#: an edge kept needlessly only adds a candidate cut, which splits a piece and changes nothing
#: (the batched path keeps every edge), while an edge wrongly skipped would lose a root.
CAP_SLACK = 1e-6


def _tables(sk: Skeleton, limb: Limb) -> dict:
    t = _ONE.get(limb)
    if t is None:
        hang = hang_of(sk, limb)
        t = {
            "hang": hang,
            "K": rows_of(sk.rest_correction[limb.upper] @ sk.limit_frames[limb.middle]),
            "edges": _edge_rows(limb),
            "above": list(hang.joints),
            "frame": None,  # the last (root, states above U, F, O): see _frame_memo
        }
        _ONE[limb] = t
    return t


def _edge_rows(limb: Limb) -> list:
    """Per edge: normal, the two end tests, the cap (centre m) holding the arc, and cos, sin of
    the cap's radius ρ widened by ``CAP_SLACK``."""
    if limb.polygon is None:
        return []
    rows = []
    for n, na, bn, a, b in zip(limb.edge_normals, limb.edge_start, limb.edge_end, limb.polygon.a, limb.polygon.b):
        m = (a + b) / np.linalg.norm(a + b)
        rho = float(np.arccos(np.clip(a @ b, -1.0, 1.0))) / 2
        rho = min(rho + CAP_SLACK, math.pi)
        rows.append(
            (
                tuple(map(float, n)),
                tuple(map(float, na)),
                tuple(map(float, bn)),
                tuple(map(float, m)),
                math.cos(rho),
                math.sin(rho),
            )
        )
    return rows


def _frame_one(sk, limb, tables, root, angles):
    """U's limit frame in world (rows) and U's world position, for one pose (``limb.hang_frame``
    on floats)."""
    rad = math.pi / 180.0
    states = [(a[0] * rad, a[1] * rad, a[2] * rad) for a in (angles[j] for j in tables["above"])]
    return hang_frame(tables["hang"], (float(root[0]), float(root[1]), float(root[2])), states, FLOATS)


def _frame_memo(sk, limb, tables, root, angles):
    """``_frame_one``, remembering the last answer: while the animator drags a wrist or an
    ankle, the body above the limb keeps still, so the frame repeats from call to call. The
    answer is reused only for exactly equal root and states (a pure function of them)."""
    r = tuple(np.asarray(root, float).tolist())
    above = [angles[j] for j in tables["above"]]
    last = tables["frame"]
    if last is not None and last[0] == r and last[1] == above:
        return last[2], last[3]
    F, O = _frame_one(sk, limb, tables, r, angles)
    tables["frame"] = (r, above, F, O)
    return F, O


class _Cut:
    """The pieces of one goal's circle between consecutive candidate roots, each tested at its
    midpoint only when first needed: the closest policy usually settles on the first or second
    piece it looks at. ``feasible``, ``twist`` and ``full_patch()`` give every piece's tests."""

    def __init__(self, starts, stops, ok, u_at, twist_at, ranges_at, polygon):
        self.starts, self.stops = starts, stops
        self.mids = [(s + e) / 2 for s, e in zip(starts, stops)]
        self._ok = ok  # the circle exists (reason code OK)
        self._u_at, self._twist_at, self._ranges_at, self._polygon = u_at, twist_at, ranges_at, polygon
        n = len(starts)
        self._pt = [None] * n  # u at each midpoint
        self._tw = [None] * n  # ARC1
        self._rg: list[bool | None] = [None] * n  # U's θ, φ ranges (part of ARC2)
        self._pg: list[bool | None] = [None] * n  # U's limit polygon (the rest of ARC2)
        self._feasible = None

    def _point(self, i):
        p = self._pt[i]
        if p is None:
            p = self._pt[i] = self._u_at(self.mids[i])
        return p

    def _twist(self, i) -> bool:
        t = self._tw[i]
        if t is None:
            t = self._tw[i] = self._twist_at(self.mids[i])
        return t

    def _ranges(self, i) -> bool:
        r = self._rg[i]
        if r is None:
            r = self._rg[i] = self._ranges_at is None or bool(self._ranges_at(self._point(i)))
        return r

    def _inside(self, i) -> bool:
        q = self._pg[i]
        if q is None:
            q = self._pg[i] = self._polygon is None or self._polygon.contains_list((self._point(i),))[0]
        return q

    def piece_feasible(self, i) -> bool:
        """ARC1 ∩ ARC2 on piece i, the costly polygon test last."""
        if not self._ok or self.stops[i] <= self.starts[i]:
            return False
        if self._ranges_at is not None and not self._ranges(i):
            return False
        return self._twist(i) and self._inside(i)

    @property
    def feasible(self) -> list:
        if self._feasible is None:
            self._feasible = [self.piece_feasible(i) for i in range(len(self.starts))]
        return self._feasible

    @property
    def twist(self) -> list:
        return [self._twist(i) for i in range(len(self.starts))]

    def full_patch(self) -> list:
        """ARC2 on every piece."""
        return [self._ranges(i) and self._inside(i) for i in range(len(self.starts))]

    def closest(self, target):
        """The swivel of the feasible set nearest ``target``, as ``swivel.closest_feasible``:
        ``target`` itself in a piece holding it, else the nearer end of the nearest piece, a
        hair inside (None when no piece is feasible). Pieces are tested nearest first."""
        starts, stops = self.starts, self.stops
        keys = []
        for i, (s, e) in enumerate(zip(starts, stops)):
            if s <= target <= e:
                keys.append((False, 0.0, i, 0.0, 0.0))
            else:
                ds, de = sm.circular_distance(target, s, FLOATS), sm.circular_distance(target, e, FLOATS)
                keys.append((True, ds if ds < de else de, i, ds, de))
        keys.sort()
        for away, _, i, ds, de in keys:
            if not self.piece_feasible(i):
                continue
            if not away:
                return target
            return sm.nearer_end(starts[i], stops[i], ds, de, FLOATS)
        return None


def _cut(limb, tb, c: ElbowCircle, full_twist) -> tuple[list, list]:
    """The circle's pieces (starts, stops): cut at every candidate root of the edges' arcs, the
    θ and φ ranges and the ψ limits (``swivel_math``'s equations, as ``swivel._breaks``)."""
    breaks = [-math.pi]
    if c.code == OK:
        u, ax, cb, sb = c.u, c.axis, c.cb, c.sb
        cos, sin = math.cos, math.sin
        for n, na, bn, m, cr, sr in tb["edges"]:
            # the arc lies in a cap of radius ρ about m: the circle (radius β about ŵ) can only
            # meet it if β − ρ ≤ gap ≤ β + ρ, gap the angle between m and ŵ — compared as cosines
            # (a cheap test that skips most edges; cos β cos ρ ∓ sin β sin ρ = cos(β ± ρ))
            dot = ax[0] * m[0] + ax[1] * m[1] + ax[2] * m[2]
            if sb * cr + cb * sr > 0.0 and dot < cb * cr - sb * sr:  # β + ρ < π and gap > β + ρ
                continue
            if cb * sr < sb * cr and dot > cb * cr + sb * sr:  # β − ρ > 0 and gap < β − ρ
                continue
            for al in sm.cos_sin_roots(*sm.edge_equation(u, n), FLOATS):
                if al == al and sm.on_edge(sm.point_at(u, cos(al), sin(al)), na, bn):
                    breaks.append(al)
        equations = []
        if limb.theta_range is not None:
            equations += [sm.theta_equation(u, t) for t in limb.theta_range]
        if limb.phi_range is not None:
            equations += [sm.phi_equation(u, math.radians(p)) for p in (limb.phi_range.lo, limb.phi_range.hi)]
        if not full_twist:
            equations += [sm.twist_equation(c.twist, t) for t in limb.psi_range]
        for eq in equations:
            breaks += [al for al in sm.cos_sin_roots(*eq, FLOATS) if al == al]
    breaks.sort()
    return breaks, breaks[1:] + [math.pi]


class _OneCircle(SwivelSets):
    """A single solve's circle; its pieces are cut on first use."""

    def __init__(self, circle: ElbowCircle, frame, origin, pieces):
        self._c, self._frame, self._origin, self._pieces = circle, frame, origin, pieces

    def circle(self, i: int = 0) -> GoalCircle:
        c = self._c
        return GoalCircle(
            np.array(self._frame), np.array(self._origin), np.array(c.axis), np.array(c.e1), np.array(c.e2), c.cb, c.sb
        )

    def flags(self, i: int, which: str):
        cut = self._pieces()
        f = cut.full_patch() if which == "patch" else (cut.feasible if which == "feasible" else cut.twist)
        return cut.starts, cut.stops, f


def solve_one(sk: Skeleton, limb: Limb, root, angles, goal, swivel) -> LimbSolve:
    """``solve`` for one goal on floats; returns the same LimbSolve (with one-row arrays).

    The policies that name a swivel (closest, an angle, a pole target) test that swivel first:
    when it is inside every limit, the piece of the circle holding it is feasible, so it is the
    answer ``closest_feasible`` would give, and the cut of the circle into pieces (the roots of
    every limit equation, the tests of each piece) is left until the intervals are asked for."""
    tb = _tables(sk, limb)
    given = np.asarray(angles, float)
    angles = given.tolist()
    F, O = _frame_memo(sk, limb, tb, root, angles)
    w = mat_tvec(F, (float(goal[0]) - O[0], float(goal[1]) - O[1], float(goal[2]) - O[2]))
    c = elbow_circle(limb, w, angles[limb.middle][0], FLOATS)
    code = c.code
    cos, sin = math.cos, math.sin
    cur_u = angles[limb.upper]
    plo, phi_ = limb.psi_range
    full_twist = phi_ - plo >= 2 * math.pi - 1e-15
    cur_psi_ok = sm.psi_inside(math.radians(cur_u[2]), limb.psi_range, FLOATS)
    straight, twist, psi_range = c.straight, c.twist, limb.psi_range
    ranges = limb.theta_range is not None or limb.phi_range is not None

    def u_at(al):
        return sm.point_at(c.u, cos(al), sin(al))

    def twist_at(al) -> bool:  # ARC1 at one swivel (or piece midpoint)
        if straight or full_twist:  # the swivel only spins the straight limb: the current twist
            return cur_psi_ok
        return sm.psi_inside(sm.twist_at(twist, cos(al), sin(al), FLOATS), psi_range, FLOATS)

    def ranges_at(p) -> bool:  # U's θ and φ range limits at one direction
        theta, phi = sm.swing_of(p, FLOATS)
        return sm.ranges_inside(limb.theta_range, limb.phi_range, theta, phi, FLOATS)

    cut = None

    def pieces():
        """The circle cut at every root of every limit equation, its pieces tested lazily."""
        nonlocal cut
        if cut is None:
            cut = _Cut(
                *_cut(limb, tb, c, full_twist), code == OK, u_at, twist_at, ranges_at if ranges else None, limb.polygon
            )
        return cut

    # the swivel the policy asks for
    policy = SwivelPolicy.parse(swivel, 1)
    kind = policy.kind
    largest = kind == LARGEST
    if kind == CLOSEST:
        r = math.radians
        target = sm.swivel_of(sm.direction_of(r(cur_u[0]), r(cur_u[1]), FLOATS), c.e1, c.e2, FLOATS)
    elif largest:
        target = 0.0
        if code == OK:
            p = pieces()
            ivs = merged_intervals(p.starts, p.stops, p.feasible)
            target = sphere.interval_middle(sphere.largest_interval(ivs)) if ivs else 0.0
    elif kind == POLE:
        sw = policy.pole()
        loc = mat_tvec(F, (sw[0] - O[0], sw[1] - O[1], sw[2] - O[2]))
        target = sm.swivel_of(loc, c.e1, c.e2, FLOATS)
    else:
        target = math.radians(policy.angle())
    target = FLOATS.wrap(target)
    alpha = math.nan
    found = False
    if code == OK and not largest:
        p_target = p = u_at(target)
        if (
            twist_at(target)
            and (not ranges or ranges_at(p))
            and (limb.polygon is None or limb.polygon.contains_list((p,))[0])
        ):
            alpha, found = target, True
    if code == OK and not found:
        cp = pieces()
        best = cp.closest(target)
        if best is not None:
            alpha = best
        else:
            patch = cp.full_patch()
            pos = [e > s for s, e in zip(cp.starts, cp.stops)]
            patch_any = any(p and q for p, q in zip(patch, pos))
            twist_any = any(p and q for p, q in zip(cp.twist, pos))
            code = NO_PATCH if not patch_any else (NO_TWIST if not twist_any else NO_BOTH)
    out = given.copy()[None]
    ok = code == OK
    achieved = None
    if ok:
        p = p_target if found else u_at(alpha)
        lim = sk.limits[limb.upper]
        psi = sm.twist_at(twist, cos(alpha), sin(alpha), FLOATS)
        su = sm.upper_state(p, psi, straight, cur_u[1], cur_u[2], lim.phi, lim.psi, FLOATS)
        out[0, limb.upper] = su
        out[0, limb.middle, 0] = math.degrees(c.flex)
        # where the end joint lands with the angles as stored (forward kinematics on floats)
        # FK of the limb: end = U + F·S_U·(l_u z + l_l K·d(θ_M, φ_M)) (swivel_math.limb_end)
        rad = math.pi / 180.0
        v = sm.limb_end(
            tb["K"],
            (su[0] * rad, su[1] * rad, su[2] * rad),
            math.degrees(c.flex) * rad,
            angles[limb.middle][1] * rad,
            limb.upper_length,
            limb.lower_length,
            FLOATS,
        )
        v = mat_vec(F, v)
        achieved = (O[0] + v[0], O[1] + v[1], O[2] + v[2])
    return LimbSolve(
        limb,
        np.array([alpha if ok else math.nan]),
        np.array([ok]),
        np.array([code]),
        out,
        (c.dist,),
        _OneCircle(c, F, O, pieces),
        achieved,
    )
