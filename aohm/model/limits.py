"""Joint limits (DESIGN.md section 3, thesis section 2.3 and its Fig. 2.7c).

Two kinds, combinable on one joint:

* range limits — independent [min, max] for θ, φ and ψ, in degrees. On the sphere a θ limit
  is a small circle about the pole and a φ limit a meridian; φ ranges may wrap through ±180°
  (a range [150, 210] is the 60° wedge behind the x axis).
* a spherical polygon — vertices (θ, φ) joined by great-circle arcs; the allowed patch is the
  side holding the pole (Korien 1985; Jack). Inside test: the arc from the pole to the query
  direction crosses the boundary an even number of times.

Everything is vectorised over any number of states; values are in degrees as stored in poses.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aohm.errors import LimitViolation
from aohm.model.rotation import direction, polar_angles

#: Directions closer than this (radians) to a polygon edge count as on it, hence inside.
BOUNDARY_TOLERANCE = 1e-9
DOF_NAMES = ("θ", "φ", "ψ")


def wrap_degrees(a):
    """Angles into [-180, 180)."""
    return (np.asarray(a, float) + 180.0) % 360.0 - 180.0


@dataclass(frozen=True)
class RangeLimit:
    """[lo, hi] in degrees. For φ the range is read around the circle from lo to hi."""

    lo: float
    hi: float
    periodic: bool = False

    def contains(self, values, tol: float = 1e-9) -> np.ndarray:
        v = np.asarray(values, float)
        if self.periodic:
            span = self.hi - self.lo
            if span >= 360.0:
                return np.ones(v.shape, bool)
            rel = (v - self.lo) % 360.0
            return (rel <= span + tol) | (rel >= 360.0 - tol)
        return (v >= self.lo - tol) & (v <= self.hi + tol)

    def clamp(self, values) -> np.ndarray:
        v = np.asarray(values, float)
        if not self.periodic:
            return np.clip(v, self.lo, self.hi)
        span = self.hi - self.lo
        if span >= 360.0:
            return v
        rel = (v - self.lo) % 360.0
        outside = rel > span
        # nearer end of the wedge, measured around the circle
        to_hi = rel - span
        to_lo = 360.0 - rel
        clamped = np.where(to_hi <= to_lo, self.hi, self.lo)
        return np.where(outside, wrap_degrees(clamped), v)

    def __str__(self) -> str:
        return f"[{self.lo:g}°, {self.hi:g}°]"


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def arcs_cross(p, q, a, b) -> np.ndarray:
    """Whether minor great-circle arcs p→q and a→b cross (broadcasting over leading axes).

    Each arc's end points must lie on opposite sides of the other arc's great circle, and the
    circles' intersection that lies on p→q must be the one on a→b (not its antipode). a and b
    are classified half-open (on the circle counts as the positive side), so a crossing through
    a polygon vertex is counted once, not twice or never.
    """
    n1 = np.cross(p, q)
    n2 = np.cross(a, b)
    sa = np.einsum("...i,...i->...", n1, a)
    sb = np.einsum("...i,...i->...", n1, b)
    sp = np.einsum("...i,...i->...", n2, p)
    sq = np.einsum("...i,...i->...", n2, q)
    straddle = ((sa >= 0) != (sb >= 0)) & (sp * sq < 0)
    t = np.cross(n1, n2)
    # t lies on arc p→q when it is on the same side as p→q's midpoint
    mid1 = p + q
    mid2 = a + b
    on1 = np.einsum("...i,...i->...", t, mid1)
    on2 = np.einsum("...i,...i->...", t, mid2)
    return straddle & (on1 * on2 > 0)


def distance_to_arc(points, a, b) -> np.ndarray:
    """Angular distance (radians) from unit vectors ``points`` (..., 3) to the arc a→b."""
    n = np.cross(a, b)
    nn = np.linalg.norm(n)
    ends = np.minimum(
        np.arccos(np.clip(points @ a, -1, 1)), np.arccos(np.clip(points @ b, -1, 1))
    )
    if nn < 1e-15:
        return ends
    n = n / nn
    # foot of the perpendicular on the great circle; inside the arc when between a and b
    foot = points - (points @ n)[..., None] * n
    fn = np.linalg.norm(foot, axis=-1)
    ok = fn > 1e-15
    foot = np.where(ok[..., None], foot / np.where(ok, fn, 1)[..., None], a)
    within = (np.cross(a, foot) @ n >= 0) & (np.cross(foot, b) @ n >= 0)
    perp = np.abs(np.arcsin(np.clip(points @ n, -1, 1)))
    return np.where(within & ok, perp, ends)


def nearest_on_arc(points, a, b) -> np.ndarray:
    """Nearest point of arc a→b to each unit vector in ``points`` (..., 3)."""
    n = np.cross(a, b)
    nn = np.linalg.norm(n)
    da = np.arccos(np.clip(points @ a, -1, 1))
    db = np.arccos(np.clip(points @ b, -1, 1))
    end = np.where((da <= db)[..., None], a, b)
    if nn < 1e-15:
        return np.broadcast_to(end, points.shape).copy()
    n = n / nn
    foot = points - (points @ n)[..., None] * n
    fn = np.linalg.norm(foot, axis=-1)
    ok = fn > 1e-15
    foot = np.where(ok[..., None], foot / np.where(ok, fn, 1)[..., None], a)
    within = (np.cross(a, foot) @ n >= 0) & (np.cross(foot, b) @ n >= 0) & ok
    return np.where(within[..., None], foot, end)


@dataclass(frozen=True)
class SphericalPolygon:
    """A limit boundary: vertices (θ, φ) in degrees in the joint's limit frame.

    The allowed patch is the region bounded by great-circle arcs between consecutive vertices
    that contains the pole (θ = 0). Construction checks there are at least three vertices, that
    no edge spans half the sphere and that the boundary does not cross itself.
    """

    vertices: tuple[tuple[float, float], ...]
    units: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        v = np.asarray(self.vertices, float)
        if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
            raise ValueError("a limit polygon needs at least 3 vertices (θ φ pairs)")
        units = direction(np.radians(v[:, 0]), np.radians(v[:, 1]))
        object.__setattr__(self, "units", units)
        a, b = units, np.roll(units, -1, axis=0)
        dots = np.einsum("ij,ij->i", a, b)
        if np.any(dots < -1 + 1e-9):
            raise ValueError("a limit polygon edge joins two opposite points; its arc is undefined")
        if np.any(np.linalg.norm(np.cross(a, b), axis=1) < 1e-12):
            raise ValueError("a limit polygon has two equal consecutive vertices")
        n = len(units)
        if n > 3:
            i, j = np.triu_indices(n, 2)
            keep = (j - i) % n != n - 1  # edge n-1 and edge 0 share vertex 0
            i, j = i[keep], j[keep]
            if np.any(arcs_cross(a[i], b[i], a[j], b[j])):
                raise ValueError("a limit polygon crosses itself")
        pole = np.array([0.0, 0.0, 1.0])
        if np.min([distance_to_arc(pole[None], a[k], b[k])[0] for k in range(n)]) < 1e-9:
            raise ValueError("a limit polygon passes through its own pole")

    @property
    def edges(self) -> tuple[np.ndarray, np.ndarray]:
        return self.units, np.roll(self.units, -1, axis=0)

    def boundary_distance(self, dirs) -> np.ndarray:
        dirs = np.asarray(dirs, float)
        a, b = self.edges
        flat = dirs.reshape(-1, 3)
        d = np.min(np.stack([distance_to_arc(flat, a[k], b[k]) for k in range(len(a))]), axis=0)
        return d.reshape(dirs.shape[:-1])

    def contains_directions(self, dirs, tol: float = BOUNDARY_TOLERANCE) -> np.ndarray:
        """Inside test for unit vectors (..., 3) in the limit frame."""
        dirs = np.asarray(dirs, float)
        flat = dirs.reshape(-1, 3)
        a, b = self.edges
        pole = np.broadcast_to(np.array([0.0, 0.0, 1.0]), flat.shape)
        crossings = arcs_cross(pole[:, None, :], flat[:, None, :], a[None], b[None]).sum(axis=1)
        inside = crossings % 2 == 0
        # the antipode of the pole has no arc from the pole: it is inside only if every
        # other direction near it is, which a patch holding the pole never allows
        inside &= flat[:, 2] > -1 + 1e-12
        if tol > 0:
            inside |= self.boundary_distance(flat) <= tol
        return inside.reshape(dirs.shape[:-1])

    def contains(self, theta_deg, phi_deg, tol: float = BOUNDARY_TOLERANCE) -> np.ndarray:
        return self.contains_directions(direction(np.radians(theta_deg), np.radians(phi_deg)), tol)

    def nearest_direction(self, dirs) -> np.ndarray:
        """Each direction itself if inside, else the nearest point of the boundary."""
        dirs = np.asarray(dirs, float)
        flat = dirs.reshape(-1, 3)
        a, b = self.edges
        cands = np.stack([nearest_on_arc(flat, a[k], b[k]) for k in range(len(a))], axis=1)
        dist = np.einsum("nki,ni->nk", cands, flat)
        best = cands[np.arange(len(flat)), np.argmax(dist, axis=1)]
        inside = self.contains_directions(flat, tol=0)
        return np.where(inside[:, None], flat, best).reshape(dirs.shape)

    def __str__(self) -> str:
        pts = " ".join(f"({t:g}, {p:g})" for t, p in self.vertices)
        return f"polygon {pts}"


@dataclass(frozen=True)
class JointLimits:
    """All limits of one joint; any part may be absent (no limit)."""

    theta: RangeLimit | None = None
    phi: RangeLimit | None = None
    psi: RangeLimit | None = None
    polygon: SphericalPolygon | None = None

    @property
    def ranges(self) -> tuple[RangeLimit | None, RangeLimit | None, RangeLimit | None]:
        return (self.theta, self.phi, self.psi)

    def inside(self, states, tol: float = 1e-9) -> np.ndarray:
        """Bool array (...) for states (..., 3) = (θ, φ, ψ) in degrees."""
        s = np.asarray(states, float)
        ok = np.ones(s.shape[:-1], bool)
        for k, rng in enumerate(self.ranges):
            if rng is not None:
                inside = rng.contains(s[..., k], tol)
                if k == 1:  # on the pole every meridian meets: φ is undefined there
                    inside |= np.abs(np.sin(np.radians(s[..., 0]))) < 1e-12
                ok &= inside
        if self.polygon is not None:
            ok &= self.polygon.contains(s[..., 0], s[..., 1], tol=max(tol * np.pi / 180, BOUNDARY_TOLERANCE))
        return ok

    def violation(self, joint: str, state) -> LimitViolation | None:
        """The first limit the single state (θ, φ, ψ) breaks, as a ready message, or None."""
        s = np.asarray(state, float)
        for k, rng in enumerate(self.ranges):
            if rng is not None and not rng.contains(s[k]):
                if k == 1 and abs(np.sin(np.radians(s[0]))) < 1e-12:
                    continue
                return LimitViolation(joint, DOF_NAMES[k], float(s[k]), str(rng))
        if self.polygon is not None and not self.polygon.contains(s[0], s[1]):
            return LimitViolation(joint, "(θ, φ)", float(s[0]), f"{self.polygon} [at φ = {s[1]:.4g}°]")
        return None

    def clamp(self, states, iterations: int = 8) -> np.ndarray:
        """Nearest in-limit states (degrees): the patch's nearest point, then the ranges.

        Alternating projections onto the polygon and the range sets converge for the convex
        pieces a human joint has; the result is checked by :meth:`inside` by the caller.
        """
        s = np.array(states, float)
        for _ in range(iterations):
            if self.inside(s).all():
                break
            if self.polygon is not None:
                d = direction(np.radians(s[..., 0]), np.radians(s[..., 1]))
                t, p = polar_angles(self.polygon.nearest_direction(d))
                moved = ~self.polygon.contains(s[..., 0], s[..., 1])
                s[..., 0] = np.where(moved, np.degrees(t), s[..., 0])
                s[..., 1] = np.where(moved, np.degrees(p), s[..., 1])
            for k, rng in enumerate(self.ranges):
                if rng is not None:
                    s[..., k] = rng.clamp(s[..., k])
        return s
