"""Analytic reach of a two-segment limb inside its joint limits (thesis section 3.2.1, after
Korien; DESIGN.md section 3 "Reach").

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
single goal takes the same steps on plain floats (``_solve_one``), several times faster than
arrays of one row; a test keeps the two in agreement. Angles are radians inside, degrees in
poses. The swivel α = 0 is where the middle joint goes when the limb bends from rest (the elbow
back, the knee forward), increasing right-handedly about ŵ.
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
_NO_CIRCLE = (TOO_FAR, TOO_CLOSE, FLEXION)  # no elbow circle: no swivel intervals of any kind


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
    rel = sphere.wrap_angle(psi - centre)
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
class LimbSolve:
    """Everything one vectorised solve found, for N goals.

    ``circle``, ``pieces``, ``frames`` (U's limit frame in world, (N, 3, 3)) and ``origin``
    (U in world, (N, 3)) may be built lazily by a single solve, on first use."""

    _lazy = ("circle", "pieces", "frames", "origin")

    def __init__(self, limb, circle, pieces, frames, origin, alpha, ok, code, angles, build=None):
        self.limb = limb
        self.alpha = alpha      # (N,) the chosen swivel (NaN where none)
        self.ok = ok            # (N,)
        self.code = code        # (N,) reason codes
        self.angles = angles    # (N, J, 3) the new angles (the input where not ok)
        self._build = build
        if build is None:
            self.circle, self.pieces, self.frames, self.origin = circle, pieces, frames, origin

    def __getattr__(self, name):  # only called for attributes not yet set
        if name in LimbSolve._lazy and self.__dict__.get("_build") is not None:
            self.circle, self.pieces, self.frames, self.origin = self._build()
            self._build = None
            return getattr(self, name)
        raise AttributeError(name)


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
    goals = np.asarray(goals, float)
    if len(roots) == 1 and goals.size == 3:
        return _solve_one(sk, limb, roots[0], np.asarray(angles, float).reshape(len(sk), 3), goals.reshape(3), swivel)
    angles = np.asarray(angles, float).reshape(len(roots), len(sk), 3)
    goals = np.broadcast_to(goals, roots.shape)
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
    raw = sol.__dict__.get("raw_pieces")
    if raw is not None and i == 0:
        starts, stops, feasible, patch, twist, code = raw
        if code in _NO_CIRCLE or (code != OK and which == "feasible"):
            return []
        if which == "patch":
            patch = patch()
        flags = {"feasible": feasible, "twist": twist, "patch": patch}[which]
        return merged_intervals(starts, stops, [f and e > s for f, s, e in zip(flags, starts, stops)])
    p = sol.pieces
    code = int(sol.code[i])
    if code in _NO_CIRCLE or (code != OK and which == "feasible"):
        return []
    flags = p.patch_row(sol.limb, i) if which == "patch" else {"feasible": p.feasible, "twist": p.twist}[which][i]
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

    ``swivel``: "closest" (to each frame's own pose: pass the previous frame's result for a
    smooth path), "largest", one angle in degrees, or a pole target — one world point (3,) or
    one per frame (F, 3). Frames where the goal is out of reach keep their input angles;
    ``reasons`` says why (None where reached)."""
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


# --- one goal in plain floats -------------------------------------------------------------------
# A single solve (a drag step, a menu command) is the N = 1 case of ``solve``, but on arrays of
# one row numpy spends its time in call overhead (≈ 200 calls); the same formulas on Python
# floats run several times faster. Only the point-in-patch test stays in numpy (one call).
import math  # noqa: E402

_ONE: "weakref.WeakKeyDictionary[Limb, dict]" = weakref.WeakKeyDictionary()


def _t3(m):
    return tuple(tuple(float(x) for x in row) for row in np.asarray(m))


def _mm(a, b):
    (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = a
    (b00, b01, b02), (b10, b11, b12), (b20, b21, b22) = b
    return ((a00 * b00 + a01 * b10 + a02 * b20, a00 * b01 + a01 * b11 + a02 * b21, a00 * b02 + a01 * b12 + a02 * b22),
            (a10 * b00 + a11 * b10 + a12 * b20, a10 * b01 + a11 * b11 + a12 * b21, a10 * b02 + a11 * b12 + a12 * b22),
            (a20 * b00 + a21 * b10 + a22 * b20, a20 * b01 + a21 * b11 + a22 * b21, a20 * b02 + a21 * b12 + a22 * b22))


def _mv(a, v):
    return (a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
            a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
            a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2])


def _mtv(a, v):  # aᵀ v
    return (a[0][0] * v[0] + a[1][0] * v[1] + a[2][0] * v[2],
            a[0][1] * v[0] + a[1][1] * v[1] + a[2][1] * v[2],
            a[0][2] * v[0] + a[1][2] * v[1] + a[2][2] * v[2])


def _swing(theta, phi, psi):
    """S(θ, φ, ψ) = Rz(φ) Ry(θ) Rz(ψ − φ) as nested tuples (``aohm.model.rotation.zyz_matrix``)."""
    ca, sa = math.cos(phi), math.sin(phi)
    cb, sb = math.cos(theta), math.sin(theta)
    cc, sc = math.cos(psi - phi), math.sin(psi - phi)
    return ((ca * cb * cc - sa * sc, -ca * cb * sc - sa * cc, ca * sb),
            (sa * cb * cc + ca * sc, -sa * cb * sc + ca * cc, sa * sb),
            (-sb * cc, sb * sc, cb))


def _tables(sk: Skeleton, limb: Limb) -> dict:
    t = _ONE.get(limb)
    if t is None:
        # W = L₀S₀C₀ · L₁S₁C₁ ⋯ and F = W·L_U: fold each C_k·L_(k+1) into one constant matrix,
        # and each C_k·offset_(k+1) into one vector, so a joint costs two 3×3 products
        idx = list(limb.ancestors)
        links = []
        for k, j in enumerate(idx):
            left = sk.limit_frames[j] if k == 0 else sk.rest_correction[idx[k - 1]] @ sk.limit_frames[j]
            nxt = idx[k + 1] if k + 1 < len(idx) else limb.upper
            links.append((j, _t3(left), tuple(map(float, sk.rest_correction[j] @ sk.offsets[nxt]))))
        t = {
            "chain": links,
            "close": _t3(sk.rest_correction[idx[-1]] @ sk.limit_frames[limb.upper] if idx
                         else sk.limit_frames[limb.upper]),
            "offset_u": tuple(map(float, sk.offsets[limb.upper])),
            "L_u": _t3(sk.limit_frames[limb.upper]),
            "C_u": _t3(sk.rest_correction[limb.upper]),
            "L_m": _t3(sk.limit_frames[limb.middle]),
            "K": _t3(sk.rest_correction[limb.upper] @ sk.limit_frames[limb.middle]),
            "C_m": _t3(sk.rest_correction[limb.middle]),
            "offset_m": tuple(map(float, sk.offsets[limb.middle])),
            "offset_e": tuple(map(float, sk.offsets[limb.end])),
            "edges": _edge_rows(limb),
        }
        _ONE[limb] = t
    return t


def _edge_rows(limb: Limb) -> list:
    """Per edge: normal, the two end tests, and the cap (centre, radius) holding the arc."""
    if limb.polygon is None:
        return []
    rows = []
    for n, na, bn, a, b in zip(limb.edge_normals, limb.edge_start, limb.edge_end, limb.polygon.a, limb.polygon.b):
        m = (a + b) / np.linalg.norm(a + b)
        rho = float(np.arccos(np.clip(a @ b, -1.0, 1.0))) / 2
        rows.append((tuple(map(float, n)), tuple(map(float, na)), tuple(map(float, bn)), tuple(map(float, m)), rho))
    return rows


def _frame_one(sk, limb, tables, root, angles):
    """U's limit frame in world (nested tuples) and U's world position, for one pose."""
    v = None
    p = (float(root[0]), float(root[1]), float(root[2]))
    rad = math.pi / 180.0
    for j, left, off in tables["chain"]:
        a = angles[j]
        s = _swing(a[0] * rad, a[1] * rad, a[2] * rad)
        v = _mm(left, s) if v is None else _mm(_mm(v, left), s)
        d = _mv(v, off)
        p = (p[0] + d[0], p[1] + d[1], p[2] + d[2])
    return (tables["close"] if v is None else _mm(v, tables["close"])), p


def _represent_one(value, rng) -> float:
    centre = 0.0 if rng is None else (rng.lo + rng.hi) / 2
    return centre + (value - centre + 180.0) % 360.0 - 180.0


def _roots(c0, c1, c2):
    """α with c0 + c1 cos α + c2 sin α = 0 (``sphere.solve_cos_sin`` on floats)."""
    r = math.hypot(c1, c2)
    if r <= sphere.DEGENERATE:
        return ()
    ratio = -c0 / r
    if abs(ratio) > 1.0 + 1e-12:
        return ()
    base = math.atan2(c2, c1)
    half = math.acos(max(-1.0, min(1.0, ratio)))
    return (base + half, base - half)


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def _solve_one(sk: Skeleton, limb: Limb, root, angles, goal, swivel):
    """``solve`` for one goal on floats; returns the same LimbSolve (with one-row arrays)."""
    tb = _tables(sk, limb)
    given = np.asarray(angles, float)
    angles = given.tolist()
    F, O = _frame_one(sk, limb, tb, root, angles)
    gv = (float(goal[0]) - O[0], float(goal[1]) - O[1], float(goal[2]) - O[2])
    w = _mtv(F, gv)
    lu, ll = limb.upper_length, limb.lower_length
    d = math.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
    code = OK
    if d > lu + ll + REACH_SLACK:
        code = TOO_FAR
    if d < abs(lu - ll) - REACH_SLACK or d < 1e-9:
        code = TOO_CLOSE
    sp = (lu + ll + d) / 2  # half-angle forms, as in _circle
    ta, tb_, tc = max(sp - lu, 0.0), max(sp - ll, 0.0), max(sp - d, 0.0)
    flex = 2.0 * math.atan2(math.sqrt(sp * tc), math.sqrt(ta * tb_))
    beta = 2.0 * math.atan2(math.sqrt(ta * tc), math.sqrt(sp * tb_))
    if limb.flexion_range is not None:
        lo, hi = math.radians(limb.flexion_range[0]), math.radians(limb.flexion_range[1])
        pos_ok = lo - 1e-12 <= flex <= hi + 1e-12
        neg_ok = lo - 1e-12 <= -flex <= hi + 1e-12
        if neg_ok and (not pos_ok or angles[limb.middle][0] < 0):
            flex = min(max(-flex, lo), hi)
        elif pos_ok:
            flex = min(max(flex, lo), hi)
        if code == OK and not (pos_ok or neg_ok):
            code = FLEXION
    dd = d if d > 1e-12 else 1.0
    ax = (w[0] / dd, w[1] / dd, w[2] / dd)
    cb, sb = math.cos(beta), math.sin(beta)
    ref = limb.reference
    k = ax[0] * ref[0] + ax[1] * ref[1] + ax[2] * ref[2]
    e1 = (ref[0] - k * ax[0], ref[1] - k * ax[1], ref[2] - k * ax[2])
    n1 = math.sqrt(e1[0] ** 2 + e1[1] ** 2 + e1[2] ** 2)
    if n1 < 1e-6:
        fb = limb.fallback
        k = ax[0] * fb[0] + ax[1] * fb[1] + ax[2] * fb[2]
        e1 = (fb[0] - k * ax[0], fb[1] - k * ax[1], fb[2] - k * ax[2])
        n1 = math.sqrt(e1[0] ** 2 + e1[1] ** 2 + e1[2] ** 2)
    e1 = (e1[0] / n1, e1[1] / n1, e1[2] / n1)
    e2 = (ax[1] * e1[2] - ax[2] * e1[1], ax[2] * e1[0] - ax[0] * e1[2], ax[0] * e1[1] - ax[1] * e1[0])
    sm = math.sin(flex)
    cm = math.cos(flex)
    straight = sb < 1e-12 or abs(sm) < 1e-12
    # affine parts (constant, cos α, sin α) of u, f⊥ and u × f⊥ — see _Circle
    U = ((cb * ax[0], cb * ax[1], cb * ax[2]), (sb * e1[0], sb * e1[1], sb * e1[2]),
         (sb * e2[0], sb * e2[1], sb * e2[2]))
    asm = 1.0 if straight else abs(sm)
    sign = -1.0 if sm < 0 else 1.0
    hx, hy = sign * math.cos(limb.bend_azimuth), sign * math.sin(limb.bend_azimuth)
    tn, tt, tz = [], [], []
    k_f = -(lu / ll)
    s_g = 1.0 / (ll * asm)
    w0, w1, w2 = w
    for i, (ux, uy, uz) in enumerate(U):
        fx, fy = k_f * ux, k_f * uy
        if i == 0:
            fx, fy = fx + w0 / ll, fy + w1 / ll
        px, py = (fx - cm * ux) / asm, (fy - cm * uy) / asm
        gx, gy = (uy * w2 - uz * w1) * s_g, (uz * w0 - ux * w2) * s_g
        one = 1.0 if i == 0 else 0.0
        a_ = px * hx + py * hy
        b_ = gy * hx - gx * hy
        tn.append(py * hx - px * hy - gy * hy - gx * hx)
        tt.append(one + uz + a_ + b_)
        tz.append(one + uz - a_ - b_)
    a0, a1, a2 = U

    def u_at(al):
        ca, sa = math.cos(al), math.sin(al)
        return (a0[0] + a1[0] * ca + a2[0] * sa, a0[1] + a1[1] * ca + a2[1] * sa, a0[2] + a1[2] * ca + a2[2] * sa)

    def psi_at(al):
        ca, sa = math.cos(al), math.sin(al)
        n = tn[0] + tn[1] * ca + tn[2] * sa
        t = tt[0] + tt[1] * ca + tt[2] * sa
        z = tz[0] + tz[1] * ca + tz[2] * sa
        return 2.0 * (math.atan2(n, t) if t >= z else math.atan2(z, n))

    breaks = [-math.pi]
    if code == OK:
        for n, na, bn, m, rho in tb["edges"]:
            # the arc lies in a cap of radius ρ about m: the circle (radius β about ŵ) can only
            # meet it if their angular distance allows (a cheap test that skips most edges)
            gap = math.acos(max(-1.0, min(1.0, ax[0] * m[0] + ax[1] * m[1] + ax[2] * m[2])))
            if abs(gap - beta) > rho + 1e-9:
                continue
            # the edge's great circle meets the circle where n · u(α) = 0 ...
            c1 = a1[0] * n[0] + a1[1] * n[1] + a1[2] * n[2]
            c2 = a2[0] * n[0] + a2[1] * n[1] + a2[2] * n[2]
            r = math.hypot(c1, c2)
            if r <= sphere.DEGENERATE:
                continue
            ratio = -(a0[0] * n[0] + a0[1] * n[1] + a0[2] * n[2]) / r
            if abs(ratio) > 1.0 + 1e-12:
                continue
            base = math.atan2(c2, c1)
            half = math.acos(max(-1.0, min(1.0, ratio)))
            # ... and cuts it only between the edge's ends: u · (n × a) ≥ 0 and u · (b × n) ≥ 0
            ka = (a0[0] * na[0] + a0[1] * na[1] + a0[2] * na[2], a1[0] * na[0] + a1[1] * na[1] + a1[2] * na[2],
                  a2[0] * na[0] + a2[1] * na[1] + a2[2] * na[2])
            kb = (a0[0] * bn[0] + a0[1] * bn[1] + a0[2] * bn[2], a1[0] * bn[0] + a1[1] * bn[1] + a1[2] * bn[2],
                  a2[0] * bn[0] + a2[1] * bn[1] + a2[2] * bn[2])
            for al in (base + half, base - half):
                ca, sa = math.cos(al), math.sin(al)
                if ka[0] + ka[1] * ca + ka[2] * sa >= -1e-9 and kb[0] + kb[1] * ca + kb[2] * sa >= -1e-9:
                    breaks.append(_wrap(al))
        if limb.theta_range is not None:
            for th in limb.theta_range:
                breaks += [_wrap(x) for x in _roots(a0[2] - math.cos(th), a1[2], a2[2])]
        if limb.phi_range is not None:
            for ph in (math.radians(limb.phi_range.lo), math.radians(limb.phi_range.hi)):
                sx, cy = -math.sin(ph), math.cos(ph)
                breaks += [_wrap(x) for x in _roots(a0[0] * sx + a0[1] * cy, a1[0] * sx + a1[1] * cy,
                                                    a2[0] * sx + a2[1] * cy)]
        plo, phi_ = limb.psi_range
        if phi_ - plo < 2 * math.pi - 1e-15:
            for c in (plo, phi_):
                ch, sh = math.cos(c / 2), math.sin(c / 2)
                breaks += [_wrap(x) for x in _roots(tn[0] * ch - tt[0] * sh, tn[1] * ch - tt[1] * sh,
                                                    tn[2] * ch - tt[2] * sh)]
    breaks.sort()
    starts = breaks
    stops = breaks[1:] + [math.pi]
    mids = [(s + e) / 2 for s, e in zip(starts, stops)]
    # ARC2 and ARC1 at the midpoints: the patch test in one numpy call, the rest on floats
    pts = [None] * len(mids)

    def pt(i):  # u at piece i's midpoint, computed when first needed
        p = pts[i]
        if p is None:
            p = pts[i] = u_at(mids[i])
        return p

    twist = []
    cur_u = angles[limb.upper]
    plo, phi_ = limb.psi_range
    full_twist = phi_ - plo >= 2 * math.pi - 1e-15
    centre, half_w = (plo + phi_) / 2, (phi_ - plo) / 2
    cur_psi_ok = full_twist or abs(_wrap(math.radians(cur_u[2]) - centre)) <= half_w
    ranges = limb.theta_range is not None or limb.phi_range is not None
    two_pi = 2 * math.pi
    patch = [True] * len(pts)
    for i, m in enumerate(mids):
        if ranges:
            p = pt(i)
            theta = math.atan2(math.hypot(p[0], p[1]), p[2])
            if limb.theta_range is not None:
                patch[i] = limb.theta_range[0] <= theta <= limb.theta_range[1]
            if patch[i] and limb.phi_range is not None and math.sin(theta) >= 1e-12:
                patch[i] = bool(limb.phi_range.contains(math.degrees(math.atan2(p[1], p[0])), tol=0.0))
        if straight or full_twist:
            twist.append(cur_psi_ok)
        else:
            ca, sa = math.cos(m), math.sin(m)
            n_ = tn[0] + tn[1] * ca + tn[2] * sa
            t_ = tt[0] + tt[1] * ca + tt[2] * sa
            z_ = tz[0] + tz[1] * ca + tz[2] * sa
            psi = 2.0 * (math.atan2(n_, t_) if t_ >= z_ else math.atan2(z_, n_))
            twist.append(abs((psi - centre + math.pi) % two_pi - math.pi) <= half_w)
    # the patch test last, only where the rest holds (all of them when nothing does, for the reason)
    if limb.polygon is not None:
        ask = [i for i, (pa, tw, s, e) in enumerate(zip(patch, twist, starts, stops)) if pa and tw and e > s]
        if not ask:
            ask = [i for i, pa in enumerate(patch) if pa]
        inside = limb.polygon.contains_list([pt(i) for i in ask])
        asked = set(ask)
        for i, v in zip(ask, inside):
            patch[i] = v
        if len(asked) < len(patch):  # ARC2 on the other pieces: only on request (SwivelCircle)
            lazy_patch = [i for i in range(len(patch)) if i not in asked and patch[i]]
        else:
            lazy_patch = None
    else:
        lazy_patch = None
    feasible = [code == OK and pa and tw and e > s for pa, tw, s, e in zip(patch, twist, starts, stops)]

    def full_patch():
        nonlocal lazy_patch
        if lazy_patch is not None:
            rest = lazy_patch
            for i, v in zip(rest, limb.polygon.contains_list([pt(i) for i in rest])):
                patch[i] = v
            lazy_patch = None
        return patch

    # the swivel the policy asks for
    if isinstance(swivel, str) and swivel == "closest":
        r = math.radians
        cu = (math.sin(r(cur_u[0])) * math.cos(r(cur_u[1])), math.sin(r(cur_u[0])) * math.sin(r(cur_u[1])),
              math.cos(r(cur_u[0])))
        target = math.atan2(sum(x * y for x, y in zip(cu, e2)), sum(x * y for x, y in zip(cu, e1)))
    elif isinstance(swivel, str) and swivel == "largest":
        ivs = merged_intervals(starts, stops, feasible)
        target = sphere.interval_middle(sphere.largest_interval(ivs)) if ivs else 0.0
    elif isinstance(swivel, str):
        raise ValueError(f"unknown swivel policy {swivel!r} (closest, largest, an angle or a pole target)")
    else:
        sw = np.asarray(swivel, float).reshape(-1)
        if sw.size == 3:
            loc = _mtv(F, (sw[0] - O[0], sw[1] - O[1], sw[2] - O[2]))
            target = math.atan2(sum(x * y for x, y in zip(loc, e2)), sum(x * y for x, y in zip(loc, e1)))
        else:
            target = math.radians(float(sw[0]))
    target = _wrap(target)
    best, best_d, alpha = None, math.inf, math.nan
    for s, e, ok_ in zip(starts, stops, feasible):
        if not ok_:
            continue
        if s <= target <= e:
            best, alpha = (s, e), target
            break
        ds, de = abs(_wrap(target - s)), abs(_wrap(target - e))
        dist = min(ds, de)
        if dist < best_d:
            margin = min(END_MARGIN, (e - s) / 2)
            best_d, best, alpha = dist, (s, e), (s + margin if ds <= de else e - margin)
    if code == OK and best is None:
        full_patch()
        pos = [e > s for s, e in zip(starts, stops)]
        patch_any = any(p and q for p, q in zip(patch, pos))
        twist_any = any(p and q for p, q in zip(twist, pos))
        code = NO_PATCH if not patch_any else (NO_TWIST if not twist_any else NO_BOTH)
    out = given.copy()[None]
    ok = code == OK
    achieved = None
    if ok:
        p = u_at(alpha)
        theta = math.atan2(math.hypot(p[0], p[1]), p[2])
        lim = sk.limits[limb.upper]
        phi_deg = cur_u[1] if math.sin(theta) < 1e-12 else math.degrees(math.atan2(p[1], p[0]))
        psi_deg = cur_u[2] if straight else math.degrees(psi_at(alpha))
        out[0, limb.upper] = (math.degrees(theta), _represent_one(phi_deg, lim.phi), _represent_one(psi_deg, lim.psi))
        out[0, limb.middle, 0] = math.degrees(flex)
        # where the end joint lands with the angles as stored (forward kinematics on floats)
        # FK of the limb: end = U + F·S_U·(l_u z + l_l K·d(θ_M, φ_M)), K = C_U·L_M (see _build_limb)
        su, sm_ = out[0, limb.upper].tolist(), out[0, limb.middle].tolist()
        rad = math.pi / 180.0
        t_m, p_m = sm_[0] * rad, sm_[1] * rad
        kd = _mv(tb["K"], (math.sin(t_m) * math.cos(p_m), math.sin(t_m) * math.sin(p_m), math.cos(t_m)))
        v = _mv(_swing(su[0] * rad, su[1] * rad, su[2] * rad), (ll * kd[0], ll * kd[1], lu + ll * kd[2]))
        v = _mv(F, v)
        achieved = (O[0] + v[0], O[1] + v[1], O[2] + v[2])
    def build():
        full_patch()
        circle = _Circle(np.array([w]), np.array([d]), np.array([ax]), np.array([e1]), np.array([e2]),
                         np.array([cb]), np.array([sb]), np.array([flex]), np.array([code]), np.array([straight]))
        pieces = _Pieces(np.array([starts]), np.array([stops]), np.array([patch]), np.array([twist]),
                         np.array([feasible]))
        return circle, pieces, np.array([F]), np.array([O])

    sol = LimbSolve(limb, None, None, None, None, np.array([alpha if ok else math.nan]), np.array([ok]),
                    np.array([code]), out, build=build)
    sol.achieved = achieved
    sol.raw_pieces = (starts, stops, feasible, full_patch, twist, code)
    return sol
