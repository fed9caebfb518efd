"""Analytic reach of a two-segment limb inside its joint limits (thesis section 3.2.2, after
Korien; DESIGN.md section 3 "Reach").

A limb is upper joint U (shoulder, hip: spherical + twist), middle joint M (elbow, knee: a
flexion joint whose pole runs along the upper segment) and end joint E (wrist, ankle). To put E
on a goal G, with everything above U fixed:

1. w = G − U in U's limit frame; |w| must lie in the reach of the two segments;
2. M's flexion θ_M from the law of cosines (thesis step 2), checked against M's θ limits;
3. the upper-segment direction u lies on a small circle about ŵ (the elbow circle,
   CIR(φ) of the thesis) of angular radius β, parameterised by the swivel α;
4. ARC1 — the swivel values for which U's twist ψ_U (which, with the swivel, sets where the
   elbow plane points) lies in U's ψ limits. ψ_U(α) = ψ_lim is a trigonometric polynomial of
   degree 3 in α; its roots come from a 6×6 companion matrix, refined by Newton steps;
5. ARC2 — the swivel values whose u lies in U's limit patch: circle ∩ each edge's great
   circle, θ limits (small circles about the pole) and φ limits (meridians) via
   ``A cos α + B sin α = C`` (``aohm.kinematics.sphere``);
6. the circle is cut at every candidate root; each piece is feasible or not as its midpoint
   is, which settles "all inside / all outside" (thesis Fig. 3.8c-d) with no special case.
   A spurious cut (a great-circle root off its arc, the other twist branch) only splits a
   piece, so the feasible set is exact as long as no true root is missed — and each
   constraint's true roots are all among its candidates.

Everything is vectorised over N goals (``reach_batch``: spline paths, drags); a single solve is
the N = 1 case. Angles are radians inside, degrees in poses.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass, field

import numpy as np

from aohm.kinematics import sphere
from aohm.model.pose import Pose
from aohm.model.rotation import direction, swing_twist
from aohm.model.skeleton import Skeleton

#: Swivel margin (radians) kept from an interval end when the policy picks an end: the end is
#: a root of a limit equation, so the state there sits on the limit; a hair inside it is in.
END_MARGIN = 1e-7
#: Reach distances are compared with this slack (cm) so goals made by forward kinematics at
#: full stretch still count as reachable.
REACH_SLACK = 1e-9

OK, TOO_FAR, TOO_CLOSE, FLEXION, NO_PATCH, NO_TWIST, NO_BOTH = range(7)


@dataclass(frozen=True, eq=False)
class Limb:
    """A two-segment limb of a figure, with what the solver precomputes about it."""

    upper: int
    middle: int
    end: int
    upper_length: float
    lower_length: float
    ancestors: tuple[int, ...]    # root .. parent of the upper joint
    bend_azimuth: float           # azimuth of M's bend plane in U's twist-free body frame (rad)
    reference: np.ndarray         # swivel α = 0 direction, in U's limit frame
    fallback: np.ndarray          # used where ŵ is parallel to ``reference``
    polygon: sphere.PolygonTest | None
    theta_range: tuple[float, float] | None   # U, radians
    phi_range: object | None                  # U's RangeLimit (degrees) or None
    psi_range: tuple[float, float]            # U, radians (±π when unlimited)
    flexion_range: tuple[float, float] | None  # M's θ, degrees
    names: tuple[str, str, str] = ("", "", "")
    edge_normals: np.ndarray = field(default=None, repr=False)
    edge_start: np.ndarray = field(default=None, repr=False)   # n × a: p · (n × a) ≥ 0 past a
    edge_end: np.ndarray = field(default=None, repr=False)     # b × n: p · (b × n) ≥ 0 before b

    @property
    def reach(self) -> float:
        return self.upper_length + self.lower_length


_LIMBS: "weakref.WeakKeyDictionary[Skeleton, dict]" = weakref.WeakKeyDictionary()


def _along_pole(vec) -> float | None:
    """Length of ``vec`` if it points along +z (a segment along its joint's pole), else None."""
    n = float(np.linalg.norm(vec))
    if n < 1e-9 or np.hypot(vec[0], vec[1]) > 1e-9 * max(n, 1.0) or vec[2] <= 0:
        return None
    return n


def limb_of(skeleton: Skeleton, joint: str) -> Limb | None:
    """The two-segment limb ending at ``joint`` (its parent and grandparent), or None when the
    joint does not end one: the grandparent must be spherical + twist, the parent a flexion
    joint bending about the upper segment, and each segment must run to the next joint."""
    cache = _LIMBS.setdefault(skeleton, {})
    if joint in cache:
        return cache[joint]
    e = skeleton.joint_index(joint)
    cache[joint] = limb = _build_limb(skeleton, e)
    return limb


def _build_limb(sk: Skeleton, e: int) -> Limb | None:
    m = int(sk.parents[e])
    if m < 0:
        return None
    u = int(sk.parents[m])
    if u < 0:
        return None
    if not (sk.free[u].all() and not sk.flexion[u] and sk.flexion[m] and sk.free[m, 0]):
        return None
    if sk.axis_child[u] != m or sk.axis_child[m] != e:
        return None
    lu = _along_pole(sk.rest_correction[u] @ sk.offsets[m])
    ll = _along_pole(sk.rest_correction[m] @ sk.offsets[e])
    k = sk.rest_correction[u] @ sk.limit_frames[m]  # M's limit frame in U's twist-free frame
    if lu is None or ll is None or np.linalg.norm(k[:, 2] - [0, 0, 1]) > 1e-9:
        return None
    phi_m = np.radians(sk.rest_state[m, 1])
    bend_az = float(np.arctan2(k[1, 0], k[0, 0]) + phi_m)
    # swivel zero: where the middle joint goes when the limb bends from its rest pose
    # (the elbow backwards, the knee forwards); the rest limb direction where that fails
    rest = np.radians(sk.rest_state[u])
    s0 = swing_twist(rest[0], rest[1], 0.0)
    u0 = s0[:, 2]
    bend = s0 @ direction(np.pi / 2, bend_az)
    ref = -(bend - np.dot(bend, u0) * u0)
    ref /= np.linalg.norm(ref)
    lim = sk.limits[u]
    poly = sphere.PolygonTest(lim.polygon.units) if lim.polygon is not None else None
    th = (np.radians(lim.theta.lo), np.radians(lim.theta.hi)) if lim.theta is not None else None
    ps = (np.radians(lim.psi.lo), np.radians(lim.psi.hi)) if lim.psi is not None else (-np.pi, np.pi)
    fl = (sk.limits[m].theta.lo, sk.limits[m].theta.hi) if sk.limits[m].theta is not None else None
    return Limb(u, m, e, lu, ll, tuple(sk.chain(sk.names[u])[:-1]), bend_az, ref, u0, poly, th, lim.phi, ps, fl,
                (sk.names[u], sk.names[m], sk.names[e]), *_edge_tables(poly))


def _edge_tables(poly):
    if poly is None:
        return np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3))
    n = poly.normals
    return n, np.cross(n, poly.a), np.cross(poly.b, n)


# --- the frame the limb hangs from ----------------------------------------------------------
def parent_frames(sk: Skeleton, limb: Limb, roots, angles):
    """(F, P): U's limit frame in world (N, 3, 3) and U's world position (N, 3).

    Only the chain above U is composed (at most a handful of joints), not the whole figure."""
    roots = np.asarray(roots, float).reshape(-1, 3)
    angles = np.asarray(angles, float).reshape(len(roots), len(sk), 3)
    idx = list(limb.ancestors)
    a = np.radians(angles[:, idx])
    loc = sk.limit_frames[idx] @ swing_twist(a[..., 0], a[..., 1], a[..., 2]) @ sk.rest_correction[idx]
    w = loc[:, 0]
    p = roots
    for k in range(1, len(idx)):
        p = p + np.einsum("nab,b->na", w, sk.offsets[idx[k]])
        w = w @ loc[:, k]
    p = p + np.einsum("nab,b->na", w, sk.offsets[limb.upper])
    return w @ sk.limit_frames[limb.upper], p


# --- geometry of one goal ---------------------------------------------------------------------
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
    cos_m = np.clip((d * d - lu * lu - ll * ll) / (2 * lu * ll), -1.0, 1.0)
    flex = np.arccos(cos_m)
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
    cb = np.clip((lu * lu + d * d - ll * ll) / (2 * lu * dd), -1.0, 1.0)
    sb = np.sqrt(1.0 - cb * cb)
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
    rel = sphere.wrap_angle(psi - centre)
    return np.abs(rel) <= (hi - lo) / 2


def _patch_in(limb: Limb, u, theta, phi):
    ok = np.ones(theta.shape, bool)
    if limb.polygon is not None:
        ok &= limb.polygon.contains(u)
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
    patch: np.ndarray     # (N, K) bool: ARC2 on this piece
    twist: np.ndarray     # ARC1
    feasible: np.ndarray  # both, on a piece of positive length


def _pieces(limb: Limb, c: _Circle, current_psi) -> _Pieces:
    b = _breaks(limb, c)
    ends = np.concatenate([b, np.full((len(b), 1), np.pi)], axis=1)
    starts, stops = ends[:, :-1], ends[:, 1:]
    mids = (starts + stops) / 2
    u, theta, phi, psi = _evaluate(limb, c, mids)
    patch = _patch_in(limb, u, theta, phi)
    twist = _psi_in(limb, psi)
    if c.straight.any():  # the swivel only spins the straight limb: keep the current twist
        twist = np.where(c.straight[:, None], _psi_in(limb, np.asarray(current_psi))[:, None], twist)
    feasible = patch & twist & (stops > starts) & (c.code == OK)[:, None]
    return _Pieces(starts, stops, patch, twist, feasible)


def _choose(pieces: _Pieces, target):
    """The swivel in the feasible set closest to ``target`` (N,), around the circle."""
    t = sphere.wrap_angle(target)[:, None]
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
    return sorted((float(sphere.wrap_angle(s)), float(sphere.wrap_angle(s)) + (e - s)) for s, e in out)


# --- solving ----------------------------------------------------------------------------------
@dataclass
class LimbSolve:
    """Everything one vectorised solve found, for N goals."""

    limb: Limb
    circle: _Circle
    pieces: _Pieces | None
    frames: np.ndarray     # (N, 3, 3) U's limit frame in world
    origin: np.ndarray     # (N, 3) U in world
    alpha: np.ndarray      # (N,) the chosen swivel (NaN where none)
    ok: np.ndarray         # (N,)
    code: np.ndarray       # (N,) reason codes
    angles: np.ndarray     # (N, J, 3) the new angles (the input where not ok)


def _represent(value_deg, rng):
    """An angle written the way its range is (ψ ∈ [-70, 90], φ ∈ [150, 210] ...)."""
    if rng is None:
        return sphere.wrap_angle(np.radians(value_deg)) * 180 / np.pi
    centre = (rng.lo + rng.hi) / 2
    return centre + (np.asarray(value_deg) - centre + 180.0) % 360.0 - 180.0


def _swivel_target(limb: Limb, c: _Circle, frames, origin, angles, swivel):
    n = len(c.dist)
    if isinstance(swivel, str):
        if swivel == "closest":
            cur = np.radians(angles[:, limb.upper])
            u_cur = direction(cur[:, 0], cur[:, 1])
            return sphere.circle_angle(c.axis, c.e1, c.e2, u_cur)
        if swivel == "largest":
            return np.zeros(n)  # replaced per row after the pieces are known
        raise ValueError(f"unknown swivel policy {swivel!r} (closest, largest, an angle or a pole target)")
    sw = np.asarray(swivel, float)
    if sw.shape[-1:] == (3,) and sw.ndim >= 1:  # a pole target: the elbow/knee points at it
        local = np.einsum("nba,nb->na", frames, np.broadcast_to(sw, (n, 3)) - origin)
        return sphere.circle_angle(c.axis, c.e1, c.e2, local)
    return np.broadcast_to(np.radians(sw), (n,)).astype(float)


def solve(sk: Skeleton, limb: Limb, roots, angles, goals, swivel="closest") -> LimbSolve:
    """Vectorised reach of ``limb``'s end joint to goals (N, 3) from poses (N,) given as roots
    (N, 3) and angles (N, J, 3) in degrees."""
    roots = np.asarray(roots, float).reshape(-1, 3)
    angles = np.asarray(angles, float).reshape(len(roots), len(sk), 3)
    goals = np.broadcast_to(np.asarray(goals, float), roots.shape)
    frames, origin = parent_frames(sk, limb, roots, angles)
    w = np.einsum("nba,nb->na", frames, goals - origin)
    cur_m = angles[:, limb.middle, 0]
    c = _circle(limb, w, cur_m)
    cur_psi = np.radians(angles[:, limb.upper, 2])
    pieces = _pieces(limb, c, cur_psi)
    target = _swivel_target(limb, c, frames, origin, angles, swivel)
    if isinstance(swivel, str) and swivel == "largest":
        for i in range(len(target)):
            ivs = merged_intervals(pieces.starts[i], pieces.stops[i], pieces.feasible[i])
            if ivs:
                target[i] = sphere.interval_middle(sphere.largest_interval(ivs))
    alpha, found = _choose(pieces, target)
    code = c.code.copy()
    none = (code == OK) & ~found
    if none.any():
        patch_any = (pieces.patch & (pieces.stops > pieces.starts)).any(axis=1)
        twist_any = (pieces.twist & (pieces.stops > pieces.starts)).any(axis=1)
        code[none & ~patch_any] = NO_PATCH
        code[none & patch_any & ~twist_any] = NO_TWIST
        code[none & patch_any & twist_any] = NO_BOTH
    ok = code == OK
    u, theta, phi, psi = _evaluate(limb, c, alpha[:, None])
    theta, phi, psi = theta[:, 0], phi[:, 0], psi[:, 0]
    lim = sk.limits[limb.upper]
    cur = angles[:, limb.upper]
    psi_deg = np.where(c.straight, cur[:, 2], np.degrees(psi))
    on_pole = np.sin(theta) < 1e-12
    phi_deg = np.where(on_pole, cur[:, 1], np.degrees(phi))
    out = angles.copy()
    new_u = np.stack([np.degrees(theta), _represent(phi_deg, lim.phi), _represent(psi_deg, lim.psi)], axis=-1)
    out[:, limb.upper] = np.where(ok[:, None], new_u, cur)
    out[:, limb.middle, 0] = np.where(ok, np.degrees(c.flex), angles[:, limb.middle, 0])
    return LimbSolve(limb, c, pieces, frames, origin, np.where(ok, alpha, np.nan), ok, code, out)


def reason_text(sol: LimbSolve, i: int = 0) -> str | None:
    """Why goal i is out of reach, in the animator's words (None if it was reached)."""
    limb, c, code = sol.limb, sol.circle, int(sol.code[i])
    up, mid, end = limb.names
    d = float(c.dist[i])
    if code == OK:
        return None
    if code == TOO_FAR:
        return (f"too far by {d - limb.reach:.4g} cm: the goal is {d:.4g} cm from {up}, "
                f"the {up}-{mid}-{end} limb reaches {limb.reach:.4g} cm")
    if code == TOO_CLOSE:
        near = abs(limb.upper_length - limb.lower_length)
        return (f"too close by {near - d:.4g} cm: the goal is {d:.4g} cm from {up}, "
                f"the limb folds no closer than {near:.4g} cm")
    if code == FLEXION:
        lo, hi = limb.flexion_range
        need = np.degrees(np.arccos(np.clip((d * d - limb.upper_length ** 2 - limb.lower_length ** 2)
                                            / (2 * limb.upper_length * limb.lower_length), -1, 1)))
        return f"{mid} flexion limit: the goal needs θ = {need:.4g}°, {mid} allows [{lo:g}°, {hi:g}°]"
    lo, hi = np.degrees(limb.psi_range)
    if code == NO_PATCH:
        return f"no swivel inside the limits: the {mid} circle lies outside the {up} limit patch"
    if code == NO_TWIST:
        return f"no swivel inside the limits: every swivel needs {up} twist ψ outside [{lo:g}°, {hi:g}°]"
    return (f"no swivel inside the limits: where {up}'s limit patch allows the {mid}, "
            f"its twist ψ leaves [{lo:g}°, {hi:g}°]")


def reach_distance_range(limb: Limb) -> tuple[float, float]:
    """Nearest and farthest goal distances from U the limb reaches within M's flexion limits."""
    lu, ll = limb.upper_length, limb.lower_length
    lo, hi = (0.0, 180.0) if limb.flexion_range is None else limb.flexion_range
    ts = np.radians(np.clip([lo, hi], -180, 180))
    ds = np.sqrt(lu * lu + ll * ll + 2 * lu * ll * np.cos(ts))
    near = float(ds.min()) if not (lo <= 180 <= hi or lo <= -180) else abs(lu - ll)
    far = lu + ll if lo <= 0 <= hi else float(ds.max())
    return near, far


def intervals(sol: LimbSolve, i: int = 0, which: str = "feasible") -> list[tuple[float, float]]:
    """Goal i's swivel intervals: "feasible" (ARC1 ∩ ARC2), "twist" (ARC1) or "patch" (ARC2)."""
    p = sol.pieces
    if sol.circle.code[i] != OK and which == "feasible":
        return []
    flags = {"feasible": p.feasible, "twist": p.twist, "patch": p.patch}[which][i]
    return merged_intervals(p.starts[i], p.stops[i], flags & (p.stops[i] > p.starts[i]))


# --- the public API -----------------------------------------------------------------------------
def _limb_or_error(skeleton: Skeleton, joint: str) -> Limb:
    from aohm.errors import AohmError

    limb = limb_of(skeleton, joint)
    if limb is None:
        raise AohmError(f"{joint} does not end a two-segment limb (such as RWRIST via RSHOULDER and RELBOW)")
    return limb


def reach_batch(skeleton: Skeleton, roots, angles, joint: str, goals, swivel="closest"):
    """Put ``joint`` on goals (F, 3), one per frame: (angles_out (F, J, 3), ok (F,), reasons).

    Frames where the goal is out of reach keep their input angles; ``reasons`` says why."""
    limb = _limb_or_error(skeleton, joint)
    goals = np.asarray(goals, float).reshape(-1, 3)
    roots = np.broadcast_to(np.asarray(roots, float), goals.shape)
    angles = np.broadcast_to(np.asarray(angles, float), (len(goals), len(skeleton), 3))
    sol = solve(skeleton, limb, roots, angles, goals, swivel)
    reasons = [None if k else reason_text(sol, i) for i, k in enumerate(sol.ok)]
    return sol.angles, sol.ok, reasons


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


def swivel_circle(skeleton: Skeleton, pose: Pose, joint: str, goal) -> SwivelCircle:
    limb = _limb_or_error(skeleton, joint)
    sol = solve(skeleton, limb, pose.root, pose.angles, np.asarray(goal, float)[None])
    c, fr, o = sol.circle, sol.frames[0], sol.origin[0]
    feas = intervals(sol, 0, "feasible")
    cur = np.radians(pose.angles[limb.upper])
    current = float(sphere.circle_angle(c.axis[0], c.e1[0], c.e2[0], direction(cur[0], cur[1])))
    return SwivelCircle(
        centre=o + fr @ (limb.upper_length * c.cb[0] * c.axis[0]),
        axis=fr @ c.axis[0],
        radius=float(limb.upper_length * c.sb[0]),
        e1=fr @ c.e1[0], e2=fr @ c.e2[0],
        feasible=feas, blocked=sphere.complement_intervals(feas),
        twist_ok=intervals(sol, 0, "twist"), patch_ok=intervals(sol, 0, "patch"),
        reason=reason_text(sol, 0), current=current)
