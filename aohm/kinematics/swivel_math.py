"""The reach's formulas, written once (thesis section 3.2.1, after Korien; docs/design.md section 3
"Reach"; the steps are listed in ``aohm.kinematics.reach``).

A goal's elbow circle is a few numbers (``aohm.kinematics.components``): a vector is a tuple
of its three components, the circle's affine parts (constant, cos α, sin α) a tuple of three
vectors. Every function here takes such components and a backend, and runs unchanged on
Python floats — one goal (a drag step, a menu command: ``reach_one``), where numpy would spend
its time in call overhead — and on numpy arrays of any shape — many goals at once
(``swivel``: spline paths, the envelope) — the backend (:data:`FLOATS` or :data:`ARRAYS`)
only saying which sqrt, atan2 and select to use. So the single-goal and the batched solves
are the same math by construction.

Angles are radians. The swivel α = 0 is where the middle joint goes when the limb bends from
rest (the elbow back, the knee forward), increasing right-handedly about ŵ.
"""

from __future__ import annotations

import math
from typing import Any

from aohm.kinematics.components import ARRAYS, FLOATS, cross, dot, mat_vec, swing_rows  # noqa: F401 (the backends, for callers)
from aohm.kinematics.limb import REACH_SLACK
from aohm.kinematics.reasons import OK, TOO_CLOSE, TOO_FAR
from aohm.kinematics.sphere import DEGENERATE
from aohm.model.rotation import wrap_degrees

#: One boundary's (c₀, c₁, c₂) of c₀ + c₁ cos α + c₂ sin α = 0: floats or arrays (the backend's).
Equation = tuple[Any, Any, Any]

#: Swivel margin (radians) kept from an interval end when the policy picks an end: the end is
#: a root of a limit equation, so the state there sits on the limit; a hair inside it is in.
END_MARGIN = 1e-7
_TAU = 2.0 * math.pi


def point_at(parts, ca, sa):
    """u(α) = parts[0] + cos α · parts[1] + sin α · parts[2] (each part a vector)."""
    a0, a1, a2 = parts
    return (a0[0] + a1[0] * ca + a2[0] * sa, a0[1] + a1[1] * ca + a2[1] * sa, a0[2] + a1[2] * ca + a2[2] * sa)


def affine_at(c, ca, sa):
    """c[0] + c[1] cos α + c[2] sin α for one affine quantity c."""
    return c[0] + c[1] * ca + c[2] * sa


# --- steps 1-3: the elbow circle (step 2's triangle is aohm.kinematics.triangle) --------------------------------------------
def reach_code(lu, ll, d, xp):
    """OK, TOO_FAR or TOO_CLOSE for goals at distance d from U."""
    far = d > lu + ll + REACH_SLACK
    close = (d < abs(lu - ll) - REACH_SLACK) | (d < 1e-9)
    return xp.where(close, TOO_CLOSE, xp.where(far, TOO_FAR, OK))


def flexion(flex, current, limits, xp):
    """(M's θ, allowed): the triangle's flexion inside M's θ limits (radians, or None), signed
    when both bends are allowed (a joint with negative θ keeps the side it is on now)."""
    if limits is None:
        return flex, True
    lo, hi = limits
    tol = 1e-12
    pos_ok = (flex >= lo - tol) & (flex <= hi + tol)
    neg_ok = (-flex >= lo - tol) & (-flex <= hi + tol)
    use_neg = neg_ok & (xp.not_(pos_ok) | (current < 0))
    flex = xp.where(use_neg, xp.clip(-flex, lo, hi), xp.where(pos_ok, xp.clip(flex, lo, hi), flex))
    return flex, pos_ok | neg_ok


def circle_frame(axis, reference, fallback, xp):
    """(e1, e2): e1 towards the limb's swivel reference (its fallback where ŵ is parallel to
    it), perpendicular to ŵ; e2 = ŵ × e1."""
    k = dot(axis, reference)
    e1 = (reference[0] - k * axis[0], reference[1] - k * axis[1], reference[2] - k * axis[2])
    n1 = xp.sqrt(dot(e1, e1))
    weak = n1 < 1e-6
    if xp.any(weak):
        k = dot(axis, fallback)
        alt = (fallback[0] - k * axis[0], fallback[1] - k * axis[1], fallback[2] - k * axis[2])
        e1 = (xp.where(weak, alt[0], e1[0]), xp.where(weak, alt[1], e1[1]), xp.where(weak, alt[2], e1[2]))
        n1 = xp.sqrt(dot(e1, e1))
    e1 = (e1[0] / n1, e1[1] / n1, e1[2] / n1)
    return e1, cross(axis, e1)


def circle_parts(w, axis, e1, e2, cb, sb, flex, lu, ll, bend, xp):
    """The circle's affine parts: (u, twist, straight).

    ``u``: the constant, cos α and sin α parts of the upper-segment direction u(α) = cos β ŵ +
    sin β (cos α e1 + sin α e2) in U's limit frame. ``twist`` (n, t, z): the same parts of
    S₁₀ − S₀₁, 1 + tr S and 1 − S₀₀ − S₁₁ + S₂₂, S(α) U's swing-twist matrix, so that ψ_U =
    2 atan2(S₁₀ − S₀₁, 1 + tr S) (the quaternion's twist; z = 4 q_z² for ψ near ±180°, where
    4 q_w² → 0). S = [u | f⊥ | u × f⊥] · [z | h⊥ | z × h⊥]ᵀ with f the forearm direction and h
    the forearm in U's twist-free frame (``bend``: cos, sin of its bend azimuth); u, f⊥ and
    u × f⊥ = (u × w)/(l_l sin θ_M) are all affine in (cos α, sin α), so a twist limit ψ = c is
    the line ``A cos α + B sin α = C`` too — ARC1 in closed form, like the thesis's ARC1 from
    the elbow's limits. ``straight``: the elbow sits on the axis, the swivel moves nothing."""
    sm, cm = xp.sin(flex), xp.cos(flex)
    straight = (sb < 1e-12) | (abs(sm) < 1e-12)
    u = (
        (cb * axis[0], cb * axis[1], cb * axis[2]),
        (sb * e1[0], sb * e1[1], sb * e1[2]),
        (sb * e2[0], sb * e2[1], sb * e2[2]),
    )
    asm = xp.where(straight, 1.0, abs(sm))
    sign = xp.where(sm < 0, -1.0, 1.0)
    hx, hy = sign * bend[0], sign * bend[1]
    k_f = -(lu / ll)
    s_g = 1.0 / (ll * asm)
    w0, w1, w2 = w
    tn, tt, tz = [], [], []
    for i, (ux, uy, uz) in enumerate(u):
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
    return u, (tuple(tn), tuple(tt), tuple(tz)), straight


# --- the swing-twist state on the circle -------------------------------------------------------
def twist_at(twist, ca, sa, xp):
    """U's twist ψ at swivels with cos α = ca, sin α = sa.

    ψ/2 = atan2(q_z, q_w) = atan2(4 q_w q_z, 4 q_w²) = atan2(4 q_z², 4 q_w q_z): the better
    conditioned pair is taken (both give ψ mod 2π)."""
    (n0, n1, n2), (t0, t1, t2), (z0, z1, z2) = twist
    n, t, z = n0 + n1 * ca + n2 * sa, t0 + t1 * ca + t2 * sa, z0 + z1 * ca + z2 * sa
    return 2.0 * xp.where(t >= z, xp.atan2(n, t), xp.atan2(z, n))


def swing_of(u, xp):
    """(θ, φ) of upper-segment directions u in U's limit frame."""
    return xp.atan2(xp.hypot(u[0], u[1]), u[2]), xp.atan2(u[1], u[0])


def direction_of(theta, phi, xp):
    """The unit vector at polar angle θ, azimuth φ (``aohm.model.rotation.direction``)."""
    st = xp.sin(theta)
    return st * xp.cos(phi), st * xp.sin(phi), xp.cos(theta)


def swivel_of(p, e1, e2, xp):
    """The swivel α of a point's (or direction's) projection onto the circle's plane."""
    return xp.atan2(dot(p, e2), dot(p, e1))


def psi_inside(psi, psi_range, xp):
    """ARC1: ψ inside U's twist limits (radians; ±π is no limit)."""
    lo, hi = psi_range
    if hi - lo >= _TAU - 1e-15:
        return psi == psi  # True, of psi's shape
    return abs(xp.wrap(psi - (lo + hi) / 2)) <= (hi - lo) / 2


def ranges_inside(theta_range, phi_range, theta, phi, xp):
    """U's θ and φ range limits (the patch's small circles and meridians); the polygon is
    ``sphere.PolygonTest``'s."""
    ok = theta == theta
    if theta_range is not None:
        ok = ok & (theta >= theta_range[0]) & (theta <= theta_range[1])
    if phi_range is not None:
        ok = ok & (phi_range.contains(xp.degrees(phi), tol=0.0) | (xp.sin(theta) < 1e-12))
    return ok


def upper_state(u, psi, straight, current_phi, current_psi, phi_limit, psi_limit, xp):
    """U's (θ, φ, ψ) in degrees at the chosen swivel: φ and ψ on their ranges' branches
    (``aohm.model.limits.on_range_branch``), the current φ on the pole (where φ is undefined)
    and the current ψ for a straight limb (where the swivel only spins it)."""
    theta, phi = swing_of(u, xp)
    phi_deg = xp.where(xp.sin(theta) < 1e-12, current_phi, xp.degrees(phi))
    psi_deg = xp.where(straight, current_psi, xp.degrees(psi))
    return xp.degrees(theta), on_branch(phi_deg, phi_limit), on_branch(psi_deg, psi_limit)


def limb_end(k, upper, flex, phi_m, lu, ll, xp):
    """Where the end joint is, in U's limit frame, for U's state ``upper`` (θ, φ, ψ) and M's
    θ, φ (radians): S_U · (l_u z + l_l K · d(θ_M, φ_M)), K = C_U · L_M (M's limit frame in U's
    twist-free frame, rows as vectors; ``limb._build_limb``) — the limb's own forward
    kinematics, without the figure's."""
    d = direction_of(flex, phi_m, xp)
    b = (ll * dot(k[0], d), ll * dot(k[1], d), lu + ll * dot(k[2], d))
    return mat_vec(swing_rows(upper[0], upper[1], upper[2], xp), b)


def on_branch(value, rng):
    """``aohm.model.limits.on_range_branch`` on either backend: the branch within 180° of the
    range's centre, [-180, 180) without a range."""
    centre = 0.0 if rng is None else (rng.lo + rng.hi) / 2
    return centre + wrap_degrees(value - centre)


# --- steps 4-5: every limit boundary is one equation c₀ + c₁ cos α + c₂ sin α = 0 ---------------
def cos_sin_roots(c0, c1, c2, xp):
    """Both α in [-π, π) with c0 + c1 cos α + c2 sin α = 0, NaN where there are none.

    A tangent gives a double root; a ratio a hair over 1 (rounding) still counts as tangent so
    that tangent cases are defined, not lost."""
    r = xp.hypot(c1, c2)
    ok = r > DEGENERATE
    ratio = -c0 / xp.where(ok, r, 1.0)
    ok = ok & (abs(ratio) <= 1.0 + 1e-12)
    if xp is FLOATS and not ok:  # one equation without roots (most of a solve's): nothing more to do
        return _NO_ROOTS
    base = xp.atan2(c2, c1)
    half = xp.acos(xp.clip(ratio, -1.0, 1.0))
    return xp.where(ok, xp.wrap(base + half), xp.nan), xp.where(ok, xp.wrap(base - half), xp.nan)


_NO_ROOTS = (math.nan, math.nan)


def edge_equation(u, normal) -> Equation:
    """A polygon edge's great circle: n · u(α) = 0."""
    return dot(u[0], normal), dot(u[1], normal), dot(u[2], normal)


def on_edge(p, start, end):
    """A point of an edge's great circle lies on the edge's arc (ends kept, inclusive):
    p · (n × a) ≥ 0 and p · (b × n) ≥ 0."""
    return (dot(p, start) >= -1e-9) & (dot(p, end) >= -1e-9)


def theta_equation(u, theta) -> Equation:
    """A θ limit, the small circle about the pole: u_z(α) = cos θ."""
    return u[0][2] - math.cos(theta), u[1][2], u[2][2]


def phi_equation(u, phi) -> Equation:
    """A φ limit, a meridian: (−sin φ, cos φ, 0) · u(α) = 0."""
    sx, cy = -math.sin(phi), math.cos(phi)
    c0, c1, c2 = (p[0] * sx + p[1] * cy for p in u)
    return c0, c1, c2


def twist_equation(twist, limit) -> Equation:
    """ARC1: ψ_U(α) = ``limit``, i.e. n(α) cos(ψ/2) − t(α) sin(ψ/2) = 0."""
    ch, sh = math.cos(limit / 2), math.sin(limit / 2)
    tn, tt = twist[0], twist[1]
    return tn[0] * ch - tt[0] * sh, tn[1] * ch - tt[1] * sh, tn[2] * ch - tt[2] * sh


# --- step 7: the policies' choice -----------------------------------------------------------------
def circular_distance(a, b, xp):
    """Unsigned angle between a and b around the circle, in [0, π]."""
    return abs(xp.wrap(a - b))


def nearer_end(start, stop, to_start, to_stop, xp):
    """The end of a feasible piece nearer the target, a hair (:data:`END_MARGIN`) inside."""
    margin = xp.where(stop - start < 2 * END_MARGIN, (stop - start) / 2, END_MARGIN)
    return xp.where(to_start <= to_stop, start + margin, stop - margin)
