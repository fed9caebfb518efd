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
                (sk.names[u], sk.names[m], sk.names[e]),
                poly.normals if poly is not None else np.zeros((0, 3)))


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
@dataclass
class _Circle:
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


def _circle(limb: Limb, w, current_flex) -> _Circle:
    lu, ll = limb.upper_length, limb.lower_length
    d = np.linalg.norm(w, axis=-1)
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
        # both bends allowed (a joint with negative θ): keep the side the joint is on now
        use_neg = neg_ok & (~pos_ok | (np.asarray(current_flex) < 0))
        flex = np.where(use_neg, np.clip(-flex, lo, hi), np.where(pos_ok, np.clip(flex, lo, hi), flex))
        code[(code == OK) & ~(pos_ok | neg_ok)] = FLEXION
    dd = np.where(d > 1e-12, d, 1.0)
    axis = w / dd[:, None]
    cb = np.clip((lu * lu + d * d - ll * ll) / (2 * lu * dd), -1.0, 1.0)
    sb = np.sqrt(1.0 - cb * cb)
    e1, e2 = sphere.circle_basis(axis, limb.reference, limb.fallback)
    straight = (sb < 1e-12) | (np.abs(np.sin(flex)) < 1e-12)
    return _Circle(w, d, axis, e1, e2, cb, sb, flex, code, straight)


def _evaluate(limb: Limb, c: _Circle, alpha):
    """U's (θ, φ, ψ) in radians and the ARC2 / ARC1 tests at swivel angles alpha (N, M)."""
    ca, sa = np.cos(alpha), np.sin(alpha)
    u = (c.cb[:, None, None] * c.axis[:, None]
         + c.sb[:, None, None] * (ca[..., None] * c.e1[:, None] + sa[..., None] * c.e2[:, None]))
    f = (c.w[:, None] - limb.upper_length * u) / limb.lower_length
    ux, uy, uz = u[..., 0], u[..., 1], u[..., 2]
    fx, fy, fz = f[..., 0], f[..., 1], f[..., 2]
    # q = Swing(u)ᵀ f: the forearm seen from U's frame before twist; its azimuth is ψ_U plus the
    # bend plane's azimuth. (1+uz)·q avoids the division, singular only at the pole's antipode.
    s = ux * fy - uy * fx
    qx = (1 + uz) * (uz * fx - ux * fz) - uy * s
    qy = (1 + uz) * (uz * fy - uy * fz) + ux * s
    psi = sphere.wrap_angle(np.arctan2(qy, qx) - limb.bend_azimuth)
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


_SAMPLES = 2 * np.pi * np.arange(8) / 8


def _twist_roots(limb: Limb, c: _Circle):
    """Swivel values where ψ_U(α) meets either ψ limit: (N, 12), NaN where none.

    With m = (−sin c0, cos c0, 0), m · (1+uz) q(α) = 0 says "q's azimuth is c0 or c0 + π";
    it is a trigonometric polynomial of degree 3 in α (u and f are affine in cos α, sin α),
    so 8 samples give its exact Fourier coefficients and its roots are those of a degree-6
    polynomial in z = e^{iα}."""
    lo, hi = limb.psi_range
    n = len(c.dist)
    if hi - lo >= 2 * np.pi - 1e-15:
        return np.full((n, 0), np.nan)
    alpha = np.broadcast_to(_SAMPLES, (n, 8))
    ca, sa = np.cos(alpha), np.sin(alpha)
    u = (c.cb[:, None, None] * c.axis[:, None]
         + c.sb[:, None, None] * (ca[..., None] * c.e1[:, None] + sa[..., None] * c.e2[:, None]))
    f = (c.w[:, None] - limb.upper_length * u) / limb.lower_length
    ux, uy, uz = u[..., 0], u[..., 1], u[..., 2]
    fx, fy, fz = f[..., 0], f[..., 1], f[..., 2]
    s = ux * fy - uy * fx
    qx = (1 + uz) * (uz * fx - ux * fz) - uy * s
    qy = (1 + uz) * (uz * fy - uy * fz) + ux * s
    c0 = np.array([lo, hi]) + limb.bend_azimuth
    e = -np.sin(c0)[None, :, None] * qx[:, None] + np.cos(c0)[None, :, None] * qy[:, None]  # (N, 2, 8)
    coef = np.fft.rfft(e, axis=-1)[..., :4] / 8.0          # c_0 .. c_3
    # z³·E(z) = Σ_j p_j z^j with p_j = c_{j-3}, c_{-k} = conj(c_k)
    p = np.concatenate([np.conj(coef[..., :0:-1]), coef], axis=-1)  # p_0 .. p_6, (N, 2, 7)
    scale = np.max(np.abs(p), axis=-1, keepdims=True)
    scale = np.where(scale > 0, scale, 1.0)
    p = p / scale
    lead = p[..., 6]
    lead = np.where(np.abs(lead) < 1e-13, 1e-13, lead)
    comp = np.zeros(p.shape[:-1] + (6, 6), complex)
    comp[..., 0, :] = -p[..., 5::-1] / lead[..., None]
    comp[..., np.arange(1, 6), np.arange(5)] = 1.0
    z = np.linalg.eigvals(comp)                             # (N, 2, 6)
    near = np.abs(np.abs(z) - 1.0) < 0.05
    a = np.angle(z)
    # Newton on the real trigonometric polynomial to polish the roots
    k = np.arange(1, 4)
    ck = coef[..., 1:, None]                                 # (N, 2, 3, 1)
    c0r = coef[..., 0:1].real
    for _ in range(3):
        ez = np.exp(1j * k[:, None] * a[..., None, :])        # (N, 2, 3, 6)
        val = c0r + 2 * np.sum((ck * ez).real, axis=-2)
        der = 2 * np.sum((1j * k[:, None] * ck * ez).real, axis=-2)
        step = np.where(np.abs(der) > 1e-300, val / np.where(der == 0, 1.0, der), 0.0)
        step = np.where(np.abs(step) < 0.05, step, 0.0)
        a = a - step
    return np.where(near, sphere.wrap_angle(a), np.nan).reshape(n, 12)


def _breaks(limb: Limb, c: _Circle):
    """All candidate cuts of the elbow circle, sorted, (N, K) with −π first and π padding."""
    n = len(c.dist)
    cols = [np.full((n, 1), -np.pi)]
    if len(limb.edge_normals):
        a1, a2 = sphere.circle_meets_great_circle(
            c.axis[:, None], c.e1[:, None], c.e2[:, None], np.arccos(c.cb)[:, None],
            limb.edge_normals[None])
        cols += [a1, a2]
    beta = np.arccos(c.cb)
    pole = np.array([0.0, 0.0, 1.0])
    if limb.theta_range is not None:
        for t in limb.theta_range:
            a1, a2 = sphere.circle_meets_small_circle(c.axis, c.e1, c.e2, beta, pole, t)
            cols += [a1[:, None], a2[:, None]]
    if limb.phi_range is not None:
        for ph in np.radians([limb.phi_range.lo, limb.phi_range.hi]):
            nrm = np.array([-np.sin(ph), np.cos(ph), 0.0])
            a1, a2 = sphere.circle_meets_great_circle(c.axis, c.e1, c.e2, beta, nrm)
            cols += [a1[:, None], a2[:, None]]
    cols.append(_twist_roots(limb, c))
    b = np.concatenate(cols, axis=1)
    b = np.where(np.isfinite(b), b, np.pi)
    b.sort(axis=1)
    return b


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
