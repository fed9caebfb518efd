"""The swivel circle of a limb and its feasible intervals (thesis section 3.2.1, after Korien;
DESIGN.md section 3 "Reach"), vectorised over N goals.

Steps 1-6 of the method in ``aohm.kinematics.reach``: the goal's distance and the middle
joint's flexion (the triangle, in half-angle form), the elbow circle (CIR(φ) of the thesis)
as an affine function of (cos α, sin α), every limit boundary on it as one equation
``A cos α + B sin α = C`` (ARC1 from U's twist limits, ARC2 from its limit patch), and the
circle cut at every root into pieces that are feasible or not as their midpoints are.

The swivel α = 0 is where the middle joint goes when the limb bends from rest (the elbow
back, the knee forward), increasing right-handedly about ŵ. Angles are radians here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.kinematics import sphere
from aohm.kinematics.limb import REACH_SLACK, Limb
from aohm.kinematics.reasons import FLEXION, OK, TOO_CLOSE, TOO_FAR, GoalError
from aohm.model.rotation import wrap_radians

#: Swivel margin (radians) kept from an interval end when the policy picks an end: the end is
#: a root of a limit equation, so the state there sits on the limit; a hair inside it is in.
END_MARGIN = 1e-7


# --- geometry of one goal ---------------------------------------------------------------------
def swivel_value(swivel, n: int):
    """A swivel given as a number or an array, read for n goals: ("pole", (n, 3) or (3,)) for a
    pole target, ("angle", (n,) or () degrees) for angles. A pole target is one world point
    (3,) or one per goal (n, 3); angles are one number, or one per goal (n,) — given as (n, 1)
    when n is 3, since (3,) is always a pole. Any other shape raises GoalError."""
    sw = np.asarray(swivel, float)
    if sw.shape == (3,) or (sw.ndim == 2 and sw.shape in ((n, 3), (1, 3))):
        return "pole", sw
    if sw.ndim == 0:
        return "angle", sw
    if sw.shape in ((n,), (n, 1), (1,), (1, 1)):
        return "angle", sw.reshape(-1)
    raise GoalError(f"a swivel is closest, largest, an angle in degrees, {n} angles, a pole target x y z or "
                    f"{n} of them; not an array of shape {sw.shape}")


def _cross(a, b):
    """a × b over the last axis (np.cross costs tens of µs on small arrays)."""
    ax, ay, az = a[..., 0], a[..., 1], a[..., 2]
    bx, by, bz = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx], axis=-1)


@dataclass
class _Circle:
    """The elbow circle of N goals, everything affine in (1, cos α, sin α).

    ``u`` (N, 3, 3): rows are the constant, cos α and sin α parts of the upper-segment
    direction u(α) = cos β ŵ + sin β (cos α e1 + sin α e2) in U's limit frame.
    ``twist_n``, ``twist_t`` (N, 3): the same parts of S₁₀ − S₀₁ and 1 + tr S, where S(α) is
    U's swing-twist matrix: ψ_U = 2 atan2(S₁₀ − S₀₁, 1 + tr S) (the twist of the quaternion).
    S = [u | f⊥ | u × f⊥] · [z | h⊥ | z × h⊥]ᵀ with f the forearm direction and h the forearm
    in U's twist-free frame; u, f⊥ and u × f⊥ = (u × w)/(l_l sin θ_M) are all affine in
    (cos α, sin α), so a twist limit ψ = c is the line ``A cos α + B sin α = C`` too — ARC1 in
    closed form, like the thesis's ARC1 from the elbow's limits.
    """

    w: np.ndarray       # (N, 3) goal in U's limit frame
    dist: np.ndarray    # (N,)
    axis: np.ndarray    # (N, 3) ŵ
    e1: np.ndarray
    e2: np.ndarray
    cb: np.ndarray      # cos β
    sb: np.ndarray      # sin β
    flex: np.ndarray    # M's θ (radians, signed as chosen)
    code: np.ndarray    # (N,) reason codes
    straight: np.ndarray  # (N,) the elbow sits on the axis: the swivel moves nothing
    u: np.ndarray = None
    twist_n: np.ndarray = None
    twist_t: np.ndarray = None
    twist_z: np.ndarray = None  # 1 − S₀₀ − S₁₁ + S₂₂ = 4 q_z², for ψ near ±180° where 4 q_w² → 0


def _circle(limb: Limb, w, current_flex) -> _Circle:
    lu, ll = limb.upper_length, limb.lower_length
    d = np.sqrt(np.einsum("ni,ni->n", w, w))
    code = np.zeros(len(d), int)
    code[d > lu + ll + REACH_SLACK] = TOO_FAR
    code[(d < abs(lu - ll) - REACH_SLACK) | (d < 1e-9)] = TOO_CLOSE
    # the triangle's angles by the half-angle (Heron) forms: exact near the straight and the
    # fully folded limb, where arccos of the law of cosines loses half the digits
    sp = (lu + ll + d) / 2
    ta, tb_, tc = np.maximum(sp - lu, 0.0), np.maximum(sp - ll, 0.0), np.maximum(sp - d, 0.0)
    flex = 2.0 * np.arctan2(np.sqrt(sp * tc), np.sqrt(ta * tb_))
    beta = 2.0 * np.arctan2(np.sqrt(ta * tc), np.sqrt(sp * tb_))
    if limb.flexion_range is not None:
        lo, hi = np.radians(limb.flexion_range)
        tol = 1e-12
        pos_ok = (flex >= lo - tol) & (flex <= hi + tol)
        neg_ok = (-flex >= lo - tol) & (-flex <= hi + tol)
        if neg_ok.any():  # both bends allowed (a joint with negative θ): keep the side it is on now
            use_neg = neg_ok & (~pos_ok | (np.asarray(current_flex) < 0))
            flex = np.where(use_neg, np.clip(-flex, lo, hi), np.where(pos_ok, np.clip(flex, lo, hi), flex))
        else:
            flex = np.where(pos_ok, np.clip(flex, lo, hi), flex)
        code[(code == OK) & ~(pos_ok | neg_ok)] = FLEXION
    dd = np.where(d > 1e-12, d, 1.0)
    axis = w / dd[:, None]
    cb, sb = np.cos(beta), np.sin(beta)
    # e1 towards the limb's swivel reference, e2 = ŵ × e1
    e1 = limb.reference - (axis @ limb.reference)[:, None] * axis
    n1 = np.sqrt(np.einsum("ni,ni->n", e1, e1))
    weak = n1 < 1e-6
    if weak.any():
        alt = limb.fallback - (axis @ limb.fallback)[:, None] * axis
        e1 = np.where(weak[:, None], alt, e1)
        n1 = np.sqrt(np.einsum("ni,ni->n", e1, e1))
    e1 = e1 / n1[:, None]
    e2 = _cross(axis, e1)
    sm = np.sin(flex)
    straight = (sb < 1e-12) | (np.abs(sm) < 1e-12)
    c = _Circle(w, d, axis, e1, e2, cb, sb, flex, code, straight)
    # affine parts of u, f⊥ and u × f⊥ (rows: constant, cos α, sin α)
    u = np.stack([cb[:, None] * axis, sb[:, None] * e1, sb[:, None] * e2], axis=1)
    f = -(lu / ll) * u
    f[:, 0] += w / ll
    asm = np.where(straight, 1.0, np.abs(sm))
    p = (f - np.cos(flex)[:, None, None] * u) / asm[:, None, None]
    g = _cross(u, w[:, None, :]) / (ll * asm)[:, None, None]
    sign = np.where(sm < 0, -1.0, 1.0)
    hx = (sign * np.cos(limb.bend_azimuth))[:, None]
    hy = (sign * np.sin(limb.bend_azimuth))[:, None]
    c.u = u
    c.twist_n = p[..., 1] * hx - p[..., 0] * hy - g[..., 1] * hy - g[..., 0] * hx
    t = u[..., 2] + p[..., 0] * hx + p[..., 1] * hy - g[..., 0] * hy + g[..., 1] * hx
    t[:, 0] += 1.0
    c.twist_t = t
    z = u[..., 2] - p[..., 0] * hx - p[..., 1] * hy + g[..., 0] * hy - g[..., 1] * hx
    z[:, 0] += 1.0
    c.twist_z = z
    return c


def _evaluate(limb: Limb, c: _Circle, alpha):
    """U's direction u and (θ, φ, ψ) in radians at swivel angles alpha (N, M)."""
    ca, sa = np.cos(alpha), np.sin(alpha)
    uc = c.u
    u = uc[:, None, 0] + ca[..., None] * uc[:, None, 1] + sa[..., None] * uc[:, None, 2]
    ux, uy, uz = u[..., 0], u[..., 1], u[..., 2]
    tn, tt = c.twist_n, c.twist_t
    tz = c.twist_z
    n = tn[:, 0:1] + tn[:, 1:2] * ca + tn[:, 2:3] * sa
    t = tt[:, 0:1] + tt[:, 1:2] * ca + tt[:, 2:3] * sa
    z = tz[:, 0:1] + tz[:, 1:2] * ca + tz[:, 2:3] * sa
    # ψ/2 = atan2(q_z, q_w) = atan2(4 q_w q_z, 4 q_w²) = atan2(4 q_z², 4 q_w q_z): take the
    # better conditioned pair (both give ψ mod 2π)
    psi = 2.0 * np.where(t >= z, np.arctan2(n, t), np.arctan2(z, n))
    theta = np.arctan2(np.hypot(ux, uy), uz)
    phi = np.arctan2(uy, ux)
    return u, theta, phi, psi


def _psi_in(limb: Limb, psi):
    lo, hi = limb.psi_range
    if hi - lo >= 2 * np.pi - 1e-15:
        return np.ones(np.shape(psi), bool)
    centre = (lo + hi) / 2
    rel = wrap_radians(psi - centre)
    return np.abs(rel) <= (hi - lo) / 2


def _ranges_in(limb: Limb, theta, phi):
    """U's θ and φ range limits (the patch's small circles and meridians)."""
    ok = np.ones(theta.shape, bool)
    if limb.theta_range is not None:
        ok &= (theta >= limb.theta_range[0]) & (theta <= limb.theta_range[1])
    if limb.phi_range is not None:
        ok &= limb.phi_range.contains(np.degrees(phi), tol=0.0) | (np.sin(theta) < 1e-12)
    return ok


def _breaks(limb: Limb, c: _Circle):
    """Every candidate cut of the elbow circle, sorted, (N, K): −π first, π as padding.

    Each boundary is a linear functional of u(α) (or of the twist parts) that vanishes on it,
    so all of them are the one equation c₀ + c₁ cos α + c₂ sin α = 0, solved in one call."""
    n = len(c.dist)
    coefs = []
    edges = limb.edge_normals
    ne = len(edges)
    if ne:
        coefs.append(c.u @ edges.T)                                   # (N, 3, E) great circles
    if limb.theta_range is not None:                                  # small circles about the pole
        for t in limb.theta_range:
            k = c.u[..., 2:3].copy()
            k[:, 0] -= np.cos(t)
            coefs.append(k)
    if limb.phi_range is not None:                                    # meridians
        ph = np.radians([limb.phi_range.lo, limb.phi_range.hi])
        coefs.append(c.u @ np.stack([-np.sin(ph), np.cos(ph), np.zeros(2)]))
    lo, hi = limb.psi_range
    if hi - lo < 2 * np.pi - 1e-15:                                   # ARC1: ψ_U = each ψ limit
        half = np.array([lo, hi]) / 2
        coefs.append(c.twist_n[..., None] * np.cos(half) - c.twist_t[..., None] * np.sin(half))
    k = np.concatenate(coefs, axis=2)                                 # (N, 3, K)
    a1, a2 = sphere.solve_cos_sin(k[:, 1], k[:, 2], -k[:, 0])
    if ne:
        # a great circle's roots off its edge's arc cut nothing: drop them (ends kept, inclusive)
        for a in (a1, a2):
            al = a[:, :ne]
            ok = np.isfinite(al)
            cs, sn = np.cos(al), np.sin(al)
            pts = c.u[:, None, 0] + cs[..., None] * c.u[:, None, 1] + sn[..., None] * c.u[:, None, 2]
            on = (np.einsum("nek,ek->ne", pts, limb.edge_start) >= -1e-9) & \
                 (np.einsum("nek,ek->ne", pts, limb.edge_end) >= -1e-9)
            al[ok & ~on] = np.nan
    b = np.concatenate([np.full((n, 1), -np.pi), a1, a2], axis=1)
    b = np.where(np.isfinite(b), b, np.pi)
    b.sort(axis=1)
    used = int(np.max(np.count_nonzero(b < np.pi, axis=1)))
    return b[:, :max(used, 1)]


@dataclass
class _Pieces:
    starts: np.ndarray    # (N, K)
    stops: np.ndarray
    patch: np.ndarray     # (N, K) bool: ARC2 on this piece (where ``unsure`` is False)
    twist: np.ndarray     # ARC1
    feasible: np.ndarray  # both, on a piece of positive length
    unsure: np.ndarray | None = None   # pieces whose polygon test was skipped (not needed)
    u: np.ndarray | None = None        # (N, K, 3) the pieces' midpoint directions

    def patch_row(self, limb: Limb, i: int) -> np.ndarray:
        """ARC2 of goal i on every piece, finishing the skipped polygon tests."""
        if self.unsure is not None and self.unsure[i].any():
            k = np.flatnonzero(self.unsure[i])
            self.patch[i, k] = limb.polygon.contains(self.u[i, k])
            self.unsure[i, k] = False
        return self.patch[i]


def _pieces(limb: Limb, c: _Circle, current_psi) -> _Pieces:
    b = _breaks(limb, c)
    ends = np.concatenate([b, np.full((len(b), 1), np.pi)], axis=1)
    starts, stops = ends[:, :-1], ends[:, 1:]
    mids = (starts + stops) / 2
    u, theta, phi, psi = _evaluate(limb, c, mids)
    twist = _psi_in(limb, psi)
    if c.straight.any():  # the swivel only spins the straight limb: keep the current twist
        twist = np.where(c.straight[:, None], _psi_in(limb, np.asarray(current_psi))[:, None], twist)
    width = (stops > starts) & (c.code == OK)[:, None]
    patch = _ranges_in(limb, theta, phi)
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
    return _Pieces(starts, stops, patch, twist, feasible, unsure, u)


def _choose(pieces: _Pieces, target):
    """The swivel in the feasible set closest to ``target`` (N,), around the circle."""
    t = wrap_radians(target)[:, None]
    s, e, ok = pieces.starts, pieces.stops, pieces.feasible
    inside = ok & (s <= t) & (t <= e)
    ds = sphere.circular_distance(t, s)
    de = sphere.circular_distance(t, e)
    dist = np.where(inside, 0.0, np.minimum(ds, de))
    dist = np.where(ok, dist, np.inf)
    k = np.argmin(dist, axis=1)
    r = np.arange(len(k))
    s_k, e_k = s[r, k], e[r, k]
    margin = np.minimum(END_MARGIN, (e_k - s_k) / 2)
    end = np.where(ds[r, k] <= de[r, k], s_k + margin, e_k - margin)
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
    twist_ok: list[tuple[float, float]]   # ARC1
    patch_ok: list[tuple[float, float]]   # ARC2
    reason: str | None
    current: float | None = None          # the swivel of the pose as it is

    def points(self, alpha) -> np.ndarray:
        a = np.asarray(alpha, float)[..., None]
        return self.centre + self.radius * (np.cos(a) * self.e1 + np.sin(a) * self.e2)
