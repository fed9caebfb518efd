"""Reach of one goal on plain floats (the N = 1 case of ``aohm.kinematics.reach.solve``).

A single solve (a drag step, a menu command) takes the same steps as the batched path, but on
arrays of one row numpy spends its time in call overhead; the same formulas on Python floats
run several times faster. A test keeps the two paths in agreement. Three shortcuts, none of
which changes an answer:

* the swivel a policy names (closest, an angle, a pole target) is tested first: when it is
  inside every limit it is the answer, and the circle is cut into pieces only when the
  intervals are asked for or that swivel is blocked;
* the pieces are then tested nearest the target first, each on first need;
* the frame the limb hangs from is remembered from the last call with the same root and
  states above the limb (a drag keeps the body still).
"""

from __future__ import annotations

import math
import weakref

import numpy as np

from aohm.kinematics import sphere
from aohm.kinematics.limb import REACH_SLACK, Limb
from aohm.kinematics.reasons import FLEXION, NO_BOTH, NO_PATCH, NO_TWIST, OK, TOO_CLOSE, TOO_FAR
from aohm.kinematics.solution import LimbSolve
from aohm.kinematics.swivel import END_MARGIN, _Circle, _Pieces, merged_intervals
from aohm.kinematics.swivel_policy import CLOSEST, LARGEST, POLE, SwivelPolicy
from aohm.model.skeleton import Skeleton

_ONE: "weakref.WeakKeyDictionary[Limb, dict]" = weakref.WeakKeyDictionary()
#: The cap test that skips polygon edges the circle cannot meet is widened by this (radians):
#: an edge kept needlessly only adds a candidate cut, which splits a piece and changes nothing
#: (the batched path keeps every edge), while an edge wrongly skipped would lose a root.
CAP_SLACK = 1e-6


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
            links.append((int(j), _t3(left), tuple(map(float, sk.rest_correction[j] @ sk.offsets[nxt]))))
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
            "above": [j for j, _, _ in links],
            "flexion": None if limb.flexion_range is None else tuple(map(math.radians, limb.flexion_range)),
            "bend": (math.cos(limb.bend_azimuth), math.sin(limb.bend_azimuth)),
            "frame": None,   # the last (root, states above U, F, O): see _frame_memo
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
        rows.append((tuple(map(float, n)), tuple(map(float, na)), tuple(map(float, bn)), tuple(map(float, m)),
                     math.cos(rho), math.sin(rho)))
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


# Float copies of ``aohm.model.limits.on_range_branch`` and ``aohm.model.rotation.wrap_radians``
# (and their inlined forms below): on one Python float the numpy versions take ~2.5 µs a call,
# these ~0.1 µs, and a solve makes a dozen such calls.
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


class _Cut:
    """The pieces of one goal's circle between consecutive candidate roots, each tested at its
    midpoint only when first needed: the closest policy usually settles on the first or second
    piece it looks at. ``feasible``, ``twist`` and ``full_patch()`` give every piece's tests."""

    def __init__(self, starts, stops, ok, u_at, twist_at, ranges_at, polygon):
        self.starts, self.stops = starts, stops
        self.mids = [(s + e) / 2 for s, e in zip(starts, stops)]
        self._ok = ok              # the circle exists (reason code OK)
        self._u_at, self._twist_at, self._ranges_at, self._polygon = u_at, twist_at, ranges_at, polygon
        n = len(starts)
        self._pt = [None] * n      # u at each midpoint
        self._tw = [None] * n      # ARC1
        self._rg = [None] * n      # U's θ, φ ranges (part of ARC2)
        self._pg = [None] * n      # U's limit polygon (the rest of ARC2)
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
            r = self._rg[i] = self._ranges_at is None or self._ranges_at(self._point(i))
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
        """The swivel of the feasible set nearest ``target``, as ``swivel._choose``: ``target``
        itself in a piece holding it, else the nearer end of the nearest piece, a hair inside
        (None when no piece is feasible). Pieces are tested nearest first."""
        starts, stops = self.starts, self.stops
        pi, two_pi = math.pi, 2 * math.pi
        keys = []
        for i, (s, e) in enumerate(zip(starts, stops)):
            if s <= target <= e:
                keys.append((False, 0.0, i))
            else:  # circular distances to the two ends, as _wrap
                ds, de = abs((target - s + pi) % two_pi - pi), abs((target - e + pi) % two_pi - pi)
                keys.append((True, ds if ds < de else de, i))
        keys.sort()
        for away, _, i in keys:
            if not self.piece_feasible(i):
                continue
            if not away:
                return target
            s, e = starts[i], stops[i]
            margin = min(END_MARGIN, (e - s) / 2)
            return s + margin if abs(_wrap(target - s)) <= abs(_wrap(target - e)) else e - margin
        return None


def _cut(limb, tb, code, ax, cb, sb, a0, a1, a2, tn, tt, full_twist) -> tuple[list, list]:
    """The circle's pieces (starts, stops): cut at every candidate root of the edges' arcs, the
    θ and φ ranges and the ψ limits (see ``aohm.kinematics.swivel``)."""
    breaks = [-math.pi]
    if code == OK:
        for n, na, bn, m, cr, sr in tb["edges"]:
            # the arc lies in a cap of radius ρ about m: the circle (radius β about ŵ) can only
            # meet it if β − ρ ≤ gap ≤ β + ρ, gap the angle between m and ŵ — compared as cosines
            # (a cheap test that skips most edges; cos β cos ρ ∓ sin β sin ρ = cos(β ± ρ))
            dot = ax[0] * m[0] + ax[1] * m[1] + ax[2] * m[2]
            if sb * cr + cb * sr > 0.0 and dot < cb * cr - sb * sr:   # β + ρ < π and gap > β + ρ
                continue
            if cb * sr < sb * cr and dot > cb * cr + sb * sr:         # β − ρ > 0 and gap < β − ρ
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
        if not full_twist:
            pi, two_pi = math.pi, 2 * math.pi
            for c in limb.psi_range:  # _roots, inline
                ch, sh = math.cos(c / 2), math.sin(c / 2)
                c1, c2 = tn[1] * ch - tt[1] * sh, tn[2] * ch - tt[2] * sh
                r = math.hypot(c1, c2)
                if r <= sphere.DEGENERATE:
                    continue
                ratio = -(tn[0] * ch - tt[0] * sh) / r
                if abs(ratio) > 1.0 + 1e-12:
                    continue
                base = math.atan2(c2, c1)
                half = math.acos(max(-1.0, min(1.0, ratio)))
                breaks.append((base + half + pi) % two_pi - pi)
                breaks.append((base - half + pi) % two_pi - pi)
    breaks.sort()
    return breaks, breaks[1:] + [math.pi]


def solve_one(sk: Skeleton, limb: Limb, root, angles, goal, swivel):
    """``solve`` for one goal on floats; returns the same LimbSolve (with one-row arrays).

    The policies that name a swivel (closest, an angle, a pole target) test that swivel first:
    when it is inside every limit, the piece of the circle holding it is feasible, so it is the
    answer ``_choose`` would give, and the cut of the circle into pieces (the roots of every
    limit equation, the tests of each piece) is left until the intervals are asked for."""
    tb = _tables(sk, limb)
    given = np.asarray(angles, float)
    angles = given.tolist()
    F, O = _frame_memo(sk, limb, tb, root, angles)
    gv = (float(goal[0]) - O[0], float(goal[1]) - O[1], float(goal[2]) - O[2])
    w = _mtv(F, gv)
    lu, ll = limb.upper_length, limb.lower_length
    d = math.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
    code = OK
    if d > lu + ll + REACH_SLACK:
        code = TOO_FAR
    if d < abs(lu - ll) - REACH_SLACK or d < 1e-9:
        code = TOO_CLOSE
    sp = (lu + ll + d) / 2  # half-angle forms, as in swivel._circle
    ta, tb_, tc = max(sp - lu, 0.0), max(sp - ll, 0.0), max(sp - d, 0.0)
    flex = 2.0 * math.atan2(math.sqrt(sp * tc), math.sqrt(ta * tb_))
    beta = 2.0 * math.atan2(math.sqrt(ta * tc), math.sqrt(sp * tb_))
    if tb["flexion"] is not None:
        lo, hi = tb["flexion"]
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
    # affine parts (constant, cos α, sin α) of u, f⊥ and u × f⊥ — see swivel._Circle
    U = ((cb * ax[0], cb * ax[1], cb * ax[2]), (sb * e1[0], sb * e1[1], sb * e1[2]),
         (sb * e2[0], sb * e2[1], sb * e2[2]))
    asm = 1.0 if straight else abs(sm)
    sign = -1.0 if sm < 0 else 1.0
    hx, hy = sign * tb["bend"][0], sign * tb["bend"][1]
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
    pi, two_pi = math.pi, 2 * math.pi

    def u_at(al):
        ca, sa = math.cos(al), math.sin(al)
        return (a0[0] + a1[0] * ca + a2[0] * sa, a0[1] + a1[1] * ca + a2[1] * sa, a0[2] + a1[2] * ca + a2[2] * sa)

    def psi_at(al):
        ca, sa = math.cos(al), math.sin(al)
        n = tn[0] + tn[1] * ca + tn[2] * sa
        t = tt[0] + tt[1] * ca + tt[2] * sa
        z = tz[0] + tz[1] * ca + tz[2] * sa
        return 2.0 * (math.atan2(n, t) if t >= z else math.atan2(z, n))

    cur_u = angles[limb.upper]
    plo, phi_ = limb.psi_range
    full_twist = phi_ - plo >= two_pi - 1e-15
    centre, half_w = (plo + phi_) / 2, (phi_ - plo) / 2
    cur_psi_ok = full_twist or abs(_wrap(math.radians(cur_u[2]) - centre)) <= half_w
    ranges = limb.theta_range is not None or limb.phi_range is not None

    t0, t1, t2 = tn
    q0, q1, q2 = tt
    z0, z1, z2 = tz

    def twist_at(al) -> bool:  # ARC1 at one swivel (or piece midpoint): psi_at, inline
        if straight or full_twist:  # the swivel only spins the straight limb: the current twist
            return cur_psi_ok
        ca, sa = math.cos(al), math.sin(al)
        n = t0 + t1 * ca + t2 * sa
        t = q0 + q1 * ca + q2 * sa
        z = z0 + z1 * ca + z2 * sa
        psi = 2.0 * (math.atan2(n, t) if t >= z else math.atan2(z, n))
        return abs((psi - centre + pi) % two_pi - pi) <= half_w

    def ranges_at(p) -> bool:  # U's θ and φ range limits at one direction
        theta = math.atan2(math.hypot(p[0], p[1]), p[2])
        if limb.theta_range is not None and not limb.theta_range[0] <= theta <= limb.theta_range[1]:
            return False
        if limb.phi_range is not None and math.sin(theta) >= 1e-12:
            return bool(limb.phi_range.contains(math.degrees(math.atan2(p[1], p[0])), tol=0.0))
        return True

    cut = None

    def pieces():
        """The circle cut at every root of every limit equation, its pieces tested lazily."""
        nonlocal cut
        if cut is None:
            cut = _Cut(*_cut(limb, tb, code, ax, cb, sb, a0, a1, a2, tn, tt, full_twist), code == OK, u_at, twist_at,
                       ranges_at if ranges else None, limb.polygon)
        return cut

    # the swivel the policy asks for
    policy = SwivelPolicy.parse(swivel, 1)
    kind = policy.kind
    largest = kind == LARGEST
    if kind == CLOSEST:
        r = math.radians
        st, sf = math.sin(r(cur_u[0])), math.cos(r(cur_u[0]))
        cu = (st * math.cos(r(cur_u[1])), st * math.sin(r(cur_u[1])), sf)
        target = math.atan2(cu[0] * e2[0] + cu[1] * e2[1] + cu[2] * e2[2], cu[0] * e1[0] + cu[1] * e1[1] + cu[2] * e1[2])
    elif largest:
        target = 0.0
        if code == OK:
            ivs = merged_intervals(pieces().starts, cut.stops, cut.feasible)
            target = sphere.interval_middle(sphere.largest_interval(ivs)) if ivs else 0.0
    elif kind == POLE:
        sw = policy.pole()
        loc = _mtv(F, (sw[0] - O[0], sw[1] - O[1], sw[2] - O[2]))
        target = math.atan2(loc[0] * e2[0] + loc[1] * e2[1] + loc[2] * e2[2],
                            loc[0] * e1[0] + loc[1] * e1[1] + loc[2] * e1[2])
    else:
        target = math.radians(policy.angle())
    target = _wrap(target)
    alpha = math.nan
    found = False
    if code == OK and not largest:
        p_target = p = u_at(target)
        if twist_at(target) and (not ranges or ranges_at(p)) and (
                limb.polygon is None or limb.polygon.contains_list((p,))[0]):
            alpha, found = target, True
    if code == OK and not found:
        c = pieces()
        best = c.closest(target)
        if best is not None:
            alpha = best
        else:
            patch = c.full_patch()
            pos = [e > s for s, e in zip(c.starts, c.stops)]
            patch_any = any(p and q for p, q in zip(patch, pos))
            twist_any = any(p and q for p, q in zip(c.twist, pos))
            code = NO_PATCH if not patch_any else (NO_TWIST if not twist_any else NO_BOTH)
    out = given.copy()[None]
    ok = code == OK
    achieved = None
    if ok:
        p = p_target if found else u_at(alpha)
        theta = math.atan2(math.hypot(p[0], p[1]), p[2])
        lim = sk.limits[limb.upper]
        phi_deg = cur_u[1] if math.sin(theta) < 1e-12 else math.degrees(math.atan2(p[1], p[0]))
        psi_deg = cur_u[2] if straight else math.degrees(psi_at(alpha))
        su = (math.degrees(theta), _represent_one(phi_deg, lim.phi), _represent_one(psi_deg, lim.psi))
        out[0, limb.upper] = su
        out[0, limb.middle, 0] = math.degrees(flex)
        # where the end joint lands with the angles as stored (forward kinematics on floats)
        # FK of the limb: end = U + F·S_U·(l_u z + l_l K·d(θ_M, φ_M)), K = C_U·L_M (see limb._build_limb)
        rad = math.pi / 180.0
        t_m, p_m = math.degrees(flex) * rad, angles[limb.middle][1] * rad
        st_m = math.sin(t_m)
        kd = _mv(tb["K"], (st_m * math.cos(p_m), st_m * math.sin(p_m), math.cos(t_m)))
        v = _mv(_swing(su[0] * rad, su[1] * rad, su[2] * rad), (ll * kd[0], ll * kd[1], lu + ll * kd[2]))
        v = _mv(F, v)
        achieved = (O[0] + v[0], O[1] + v[1], O[2] + v[2])

    def raw():
        c = pieces()
        return c.starts, c.stops, c.feasible, c.full_patch, c.twist, code

    def build():
        c = pieces()
        patch = c.full_patch()
        circle = _Circle(np.array([w]), np.array([d]), np.array([ax]), np.array([e1]), np.array([e2]),
                         np.array([cb]), np.array([sb]), np.array([flex]), np.array([code]), np.array([straight]))
        rows = _Pieces(np.array([c.starts]), np.array([c.stops]), np.array([patch]), np.array([c.twist]),
                       np.array([c.feasible]))
        return circle, rows, np.array([F]), np.array([O])

    sol = LimbSolve(limb, None, None, None, None, np.array([alpha if ok else math.nan]), np.array([ok]),
                    np.array([code]), out, build=build)
    sol.achieved = achieved
    sol.raw_pieces = raw
    return sol
