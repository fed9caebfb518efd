"""The swivel circle of a limb and its feasible intervals (thesis section 3.2.1, after Korien;
docs/design.md section 3 "Reach"), vectorised over N goals.

Steps 1-7 of the method in ``aohm.kinematics.reach``: the goal's distance and the middle
joint's flexion (the triangle, in half-angle form), the elbow circle (CIR(φ) of the thesis)
as an affine function of (cos α, sin α), every limit boundary on it as one equation
``A cos α + B sin α = C`` (ARC1 from U's twist limits, ARC2 from its limit patch), the
circle cut at every root into pieces that are feasible or not as their midpoints are, and the
feasible swivel nearest a target. The formulas are ``swivel_math``'s, on arrays here; the
single-goal path (``reach_one``) runs the same ones on floats, and :func:`elbow_circle`
serves both.

The swivel α = 0 is where the middle joint goes when the limb bends from rest (the elbow
back, the knee forward), increasing right-handedly about ŵ. Angles are radians here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from aohm.kinematics import swivel_math as sm
from aohm.kinematics.components import ARRAYS
from aohm.kinematics.limb import Limb
from aohm.kinematics.reasons import FLEXION, OK
from aohm.kinematics.triangle import triangle
from aohm.model.rotation import wrap_radians

#: A float for one goal, an (N,) array for N goals (the two backends of ``swivel_math``).
PerGoal = Any


# --- steps 1-3: the elbow circle ---------------------------------------------------------------
@dataclass
class ElbowCircle:
    """The elbow circle (CIR(φ) of the thesis) of one goal or of N, in U's limit frame, as
    ``swivel_math`` components: floats for one goal, (N,) arrays for N.

    ``w``, ``axis`` (ŵ), ``e1``, ``e2``: vectors (three components); ``dist`` |w|; ``cb``,
    ``sb``: cos β, sin β; ``flex``: M's θ (radians, signed as chosen); ``code``: reason codes;
    ``straight``: the elbow on the axis; ``u``, ``twist``: the affine parts of U's direction
    and twist in (1, cos α, sin α) (``swivel_math.circle_parts``)."""

    w: tuple
    dist: PerGoal
    axis: tuple
    e1: tuple
    e2: tuple
    cb: PerGoal
    sb: PerGoal
    flex: PerGoal
    code: PerGoal
    straight: PerGoal
    u: tuple
    twist: tuple

    def vector(self, name: str, i: int = 0) -> np.ndarray:
        """Goal i's ``axis``, ``e1``, ``e2`` or ``w`` as an array (3,)."""
        return np.array([float(np.reshape(x, -1)[i]) for x in getattr(self, name)])

    def number(self, name: str, i: int = 0) -> float:
        """Goal i's ``dist``, ``cb``, ``sb`` or ``flex``."""
        return float(np.reshape(getattr(self, name), -1)[i])


def elbow_circle(limb: Limb, w, current_flex, xp=ARRAYS) -> ElbowCircle:
    """The circle of goals ``w`` (three components: (N,) arrays, or floats with ``FLOATS``) in
    U's limit frame, from M's current θ (degrees or radians: only its sign is read)."""
    lu, ll = limb.upper_length, limb.lower_length
    d = xp.sqrt(sm.dot(w, w))
    code = sm.reach_code(lu, ll, d, xp)
    flex, beta = triangle(lu, ll, d, xp)
    flex, allowed = sm.flexion(flex, current_flex, limb.flexion_limits, xp)
    code = xp.where((code == OK) & xp.not_(allowed), FLEXION, code)
    dd = xp.where(d > 1e-12, d, 1.0)
    axis = (w[0] / dd, w[1] / dd, w[2] / dd)
    cb, sb = xp.cos(beta), xp.sin(beta)
    e1, e2 = sm.circle_frame(axis, limb.reference, limb.fallback, xp)
    u, twist, straight = sm.circle_parts(w, axis, e1, e2, cb, sb, flex, lu, ll, limb.bend, xp)
    return ElbowCircle(w, d, axis, e1, e2, cb, sb, flex, code, straight, u, twist)


def elbow_circles(limb: Limb, w, current_flex) -> ElbowCircle:
    """:func:`elbow_circle` of goals w (N, 3) in U's limit frame, current M θ (N,)."""
    w = np.asarray(w, float)
    return elbow_circle(limb, (w[:, 0], w[:, 1], w[:, 2]), np.asarray(current_flex, float), ARRAYS)


def _columns(parts):
    """Every (N,) component as (N, 1), to evaluate on (N, K) swivels."""
    if isinstance(parts, tuple):
        return tuple(_columns(p) for p in parts)
    return parts[:, None]


def at_swivel(limb: Limb, c: ElbowCircle, alpha):
    """U's direction u (three (N, M) components) and (θ, φ, ψ) in radians at swivels alpha
    (N, M) of N goals."""
    ca, sa = np.cos(alpha), np.sin(alpha)
    u = sm.point_at(_columns(c.u), ca, sa)
    theta, phi = sm.swing_of(u, ARRAYS)
    return u, theta, phi, sm.twist_at(_columns(c.twist), ca, sa, ARRAYS)


# --- steps 4-6: the circle cut at every limit boundary -------------------------------------------
def _breaks(limb: Limb, c: ElbowCircle):
    """Every candidate cut of the elbow circles, sorted, (N, K): −π first, π as padding.

    Each boundary is one equation c₀ + c₁ cos α + c₂ sin α = 0 (``swivel_math``), all of them
    solved in one call."""
    n = len(c.dist)
    u = _columns(c.u)
    coefs = []
    ne = len(limb.edge_normals)
    if ne:  # great circles
        coefs.append(sm.edge_equation(u, tuple(limb.edge_normals.T)))
    if limb.theta_range is not None:  # small circles about the pole
        coefs += [sm.theta_equation(u, t) for t in limb.theta_range]
    if limb.phi_range is not None:  # meridians
        coefs += [sm.phi_equation(u, math.radians(p)) for p in (limb.phi_range.lo, limb.phi_range.hi)]
    lo, hi = limb.psi_range
    if hi - lo < 2 * np.pi - 1e-15:  # ARC1: ψ_U = each ψ limit
        coefs += [sm.twist_equation(_columns(c.twist), t) for t in (lo, hi)]
    k = [np.concatenate([e[r] for e in coefs], axis=1) for r in range(3)]  # (N, K) each
    a1, a2 = sm.cos_sin_roots(k[0], k[1], k[2], ARRAYS)
    if ne:
        # a great circle's roots off its edge's arc cut nothing: drop them (ends kept, inclusive)
        start, end = tuple(limb.edge_start.T), tuple(limb.edge_end.T)
        for a in (a1, a2):
            al = a[:, :ne]
            ok = np.isfinite(al)
            on = sm.on_edge(sm.point_at(u, np.cos(al), np.sin(al)), start, end)
            al[ok & ~on] = np.nan
    b = np.concatenate([np.full((n, 1), -np.pi), a1, a2], axis=1)
    b = np.where(np.isfinite(b), b, np.pi)
    b.sort(axis=1)
    used = int(np.max(np.count_nonzero(b < np.pi, axis=1)))
    return b[:, : max(used, 1)]


@dataclass
class Pieces:
    """The pieces of N goals' circles between consecutive cuts, tested at their midpoints."""

    starts: np.ndarray  # (N, K)
    stops: np.ndarray
    patch: np.ndarray  # (N, K) bool: ARC2 on this piece (where ``unsure`` is False)
    twist: np.ndarray  # ARC1
    feasible: np.ndarray  # both, on a piece of positive length
    unsure: np.ndarray | None = None  # pieces whose polygon test was skipped (not needed)
    u: np.ndarray | None = None  # (N, K, 3) the pieces' midpoint directions

    def patch_row(self, limb: Limb, i: int) -> np.ndarray:
        """ARC2 of goal i on every piece, finishing the skipped polygon tests."""
        if self.unsure is not None and self.unsure[i].any():
            k = np.flatnonzero(self.unsure[i])
            assert limb.polygon is not None and self.u is not None  # a skipped test is a polygon's, at its midpoints
            self.patch[i, k] = limb.polygon.contains(self.u[i, k])
            self.unsure[i, k] = False
        return self.patch[i]


def cut_circles(limb: Limb, c: ElbowCircle, current_psi) -> Pieces:
    """The circles cut at every candidate root, each piece feasible or not as its midpoint is
    (``current_psi``: U's ψ now, radians, for straight limbs)."""
    b = _breaks(limb, c)
    ends = np.concatenate([b, np.full((len(b), 1), np.pi)], axis=1)
    starts, stops = ends[:, :-1], ends[:, 1:]
    mids = (starts + stops) / 2
    u, theta, phi, psi = at_swivel(limb, c, mids)
    u = np.stack(u, axis=-1)
    twist = sm.psi_inside(psi, limb.psi_range, ARRAYS)
    if c.straight.any():  # the swivel only spins the straight limb: keep the current twist
        now = sm.psi_inside(np.asarray(current_psi, float), limb.psi_range, ARRAYS)
        twist = np.where(c.straight[:, None], np.broadcast_to(now, c.straight.shape)[:, None], twist)
    width = (stops > starts) & (c.code == OK)[:, None]
    patch = sm.ranges_inside(limb.theta_range, limb.phi_range, theta, phi, ARRAYS)
    unsure = None
    if limb.polygon is not None:
        # the polygon test (the costly one) only where everything else holds; rows left with no
        # feasible piece get the rest too, so the reason can say which limit blocks
        test = patch & twist & width
        patch_all = patch.copy()
        idx = np.nonzero(test)
        patch[idx] = limb.polygon.contains(u[idx])
        blocked = ~np.any(patch & test, axis=1)
        more = patch_all & ~test & width & blocked[:, None]
        idx = np.nonzero(more)
        patch[idx] = limb.polygon.contains(u[idx])
        unsure = patch_all & ~test & ~more
    feasible = patch & twist & width
    if unsure is not None:
        feasible &= ~unsure
    return Pieces(starts, stops, patch, twist, feasible, unsure, u)


# --- step 7: the policies' choice ------------------------------------------------------------------
def closest_feasible(pieces: Pieces, target):
    """The swivel in the feasible set closest to ``target`` (N,), around the circle: the target
    itself in a piece holding it, else the nearer end of the nearest piece, a hair inside;
    (chosen (N,), found (N,) bool)."""
    t = wrap_radians(target)[:, None]
    s, e, ok = pieces.starts, pieces.stops, pieces.feasible
    inside = ok & (s <= t) & (t <= e)
    ds = sm.circular_distance(t, s, ARRAYS)
    de = sm.circular_distance(t, e, ARRAYS)
    dist = np.where(inside, 0.0, np.minimum(ds, de))
    dist = np.where(ok, dist, np.inf)
    k = np.argmin(dist, axis=1)
    r = np.arange(len(k))
    end = sm.nearer_end(s[r, k], e[r, k], ds[r, k], de[r, k], ARRAYS)
    chosen = np.where(inside[r, k], t[:, 0], end)
    return chosen, ok.any(axis=1)


def merged_intervals(starts, stops, flags) -> list[tuple[float, float]]:
    """One row's pieces → canonical interval list (``aohm.kinematics.sphere`` form)."""
    out: list[list[float]] = []
    for s, e, k in zip(starts, stops, flags):
        if not k or e <= s:
            continue
        if out and out[-1][1] >= s - 1e-15:
            out[-1][1] = e
        else:
            out.append([float(s), float(e)])
    if not out:
        return []
    if len(out) == 1 and out[0][0] <= -np.pi + 1e-15 and out[0][1] >= np.pi - 1e-15:
        return [(-np.pi, np.pi)]
    if len(out) > 1 and out[0][0] <= -np.pi + 1e-15 and out[-1][1] >= np.pi - 1e-15:
        first = out.pop(0)
        out[-1][1] = first[1] + 2 * np.pi
    return sorted((float(wrap_radians(s)), float(wrap_radians(s)) + (e - s)) for s, e in out)


@dataclass
class SwivelCircle:
    """The circle the middle joint (elbow, knee) may lie on for one goal, in world cm.

    Angles are swivel values α (radians): α = 0 where the middle joint points the way it goes
    when the limb bends from rest (elbow back, knee forward), increasing right-handedly about
    ``axis`` (upper joint → goal)."""

    centre: np.ndarray
    axis: np.ndarray
    radius: float
    e1: np.ndarray
    e2: np.ndarray
    feasible: list[tuple[float, float]]
    blocked: list[tuple[float, float]]
    twist_ok: list[tuple[float, float]]  # ARC1
    patch_ok: list[tuple[float, float]]  # ARC2
    reason: str | None
    current: float | None = None  # the swivel of the pose as it is

    def points(self, alpha) -> np.ndarray:
        a = np.asarray(alpha, float)[..., None]
        return self.centre + self.radius * (np.cos(a) * self.e1 + np.sin(a) * self.e2)
