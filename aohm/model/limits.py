"""Joint limits (docs/design.md section 3, thesis section 2.3 and its Fig. 2.7c).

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

import functools
from dataclasses import dataclass, field

import numpy as np

from aohm.errors import LimitViolation
from aohm.model.rotation import direction, wrap_degrees

#: Directions closer than this (radians) to a polygon edge count as on it, hence inside.
BOUNDARY_TOLERANCE = 1e-9
DOF_NAMES = ("θ", "φ", "ψ")


def nearest_branch(values, reference):
    """``values`` shifted by whole turns to lie within 180° of ``reference`` (degrees)."""
    return reference + wrap_degrees(np.asarray(values) - reference)


def on_range_branch(values, rng: "RangeLimit | None"):
    """Angles written the way their range is (ψ ∈ [-70, 90], φ ∈ [150, 210] ...): on the branch
    within 180° of the range's centre, [-180, 180) without a range."""
    return nearest_branch(values, 0.0 if rng is None else (rng.lo + rng.hi) / 2)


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
        if self.boundary_distance(np.array([0.0, 0.0, 1.0])) < 1e-9:
            raise ValueError("a limit polygon passes through its own pole")

    @property
    def edges(self) -> tuple[np.ndarray, np.ndarray]:
        return self.units, np.roll(self.units, -1, axis=0)

    @functools.cached_property
    def _edge_frames(self) -> tuple[np.ndarray, ...]:
        """Edge ends a, b, unit circle normals n, and n×a, b×n (the within-arc tests)."""
        a, b = self.edges
        n = np.cross(a, b)
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        return a, b, n, np.cross(n, a), np.cross(b, n)

    @functools.cached_property
    def sectors(self) -> tuple[np.ndarray, np.ndarray]:
        """Azimuth sectors and the normals of the edges each sector's meridians meet.

        A minor arc that misses the pole sweeps its azimuths monotonically, less than 180°,
        and meets each meridian half-plane at most once; cutting the azimuth circle at the
        vertices' azimuths gives sectors in each of which the same edges are met. Returns the
        sorted cuts (S,) and the normals (S, M, 3), zero-padded (never a crossing).
        """
        a, b = self.edges
        az_a = np.arctan2(a[:, 1], a[:, 0])
        az_b = np.arctan2(b[:, 1], b[:, 0])
        cuts = np.unique(az_a)
        mids = cuts + np.diff(np.append(cuts, cuts[0] + 2 * np.pi)) / 2
        span = (az_b - az_a + np.pi) % (2 * np.pi) - np.pi
        lo = np.where(span >= 0, az_a, az_b)
        covers = ((mids[:, None] - lo[None]) % (2 * np.pi)) < np.abs(span)[None]
        normals = np.cross(a, b)
        table = np.zeros((len(cuts), max(int(covers.sum(axis=1).max()), 1), 3))
        for k in range(len(cuts)):
            e = np.flatnonzero(covers[k])
            table[k, : len(e)] = normals[e]
        return cuts, table

    def boundary_distance(self, dirs) -> np.ndarray:
        """Angular distance (radians) of unit vectors (..., 3) to the boundary, all edges at once.

        The foot of the perpendicular from q on an edge's great circle lies within the arc
        exactly when q·(n×a) ≥ 0 and q·(b×n) ≥ 0; then the distance is |asin(q·n)|, else the
        angle to the nearer end (by atan2, which keeps its digits near 0 where arccos does not).
        """
        dirs = np.asarray(dirs, float)
        q = dirs.reshape(-1, 3)
        a, b, n, na, bn = self._edge_frames
        within = (q @ na.T >= 0) & (q @ bn.T >= 0)
        to_a = np.arctan2(np.linalg.norm(np.cross(q[:, None], a[None]), axis=-1), q @ a.T)
        ends = np.minimum(to_a, np.roll(to_a, -1, axis=1))  # edge k ends at vertex k + 1
        d = np.where(within, np.abs(np.arcsin(np.clip(q @ n.T, -1.0, 1.0))), ends)
        return d.min(axis=1).reshape(dirs.shape[:-1])

    def contains_directions(self, dirs, tol: float = BOUNDARY_TOLERANCE) -> np.ndarray:
        """Inside test for unit vectors (..., 3) in the limit frame (docs/design.md section 3).

        Crossing parity of the arc from the pole to q, counted per azimuth sector: q is
        beyond an edge its meridian meets when q and the pole lie on opposite sides of that
        edge's great circle. Sectors are half-open, so a meridian through a vertex counts the
        crossing there once. Directions within ``tol`` radians of the boundary are inside.
        """
        dirs = np.asarray(dirs, float)
        q = dirs.reshape(-1, 3)
        cuts, table = self.sectors
        az = np.arctan2(q[:, 1], q[:, 0])
        k = (np.searchsorted(cuts, az, side="right") - 1) % len(cuts)
        n = table[k]
        side = np.einsum("nmi,ni->nm", n, q) * n[:, :, 2]
        # the pole's antipode has no arc from the pole; a patch holding the pole never holds it
        inside = (np.count_nonzero(side < 0, axis=1) % 2 == 0) & (q[:, 2] > -1 + 1e-12)
        out = np.flatnonzero(~inside)
        if len(out) and tol > 0:
            inside[out] = self.boundary_distance(q[out]) <= tol
        return inside.reshape(dirs.shape[:-1])

    def contains(self, theta_deg, phi_deg, tol: float = BOUNDARY_TOLERANCE) -> np.ndarray:
        return self.contains_directions(direction(np.radians(theta_deg), np.radians(phi_deg)), tol)

    def nearest_boundary_point(self, dirs) -> np.ndarray:
        """Nearest point of the boundary to each unit vector (..., 3), all edges at once."""
        dirs = np.asarray(dirs, float)
        q = dirs.reshape(-1, 3)
        a, b, n, na, bn = self._edge_frames
        foot = q[:, None, :] - (q @ n.T)[..., None] * n[None]
        size = np.linalg.norm(foot, axis=-1, keepdims=True)
        foot = foot / np.where(size > 1e-15, size, 1.0)
        within = (q @ na.T >= 0) & (q @ bn.T >= 0) & (size[..., 0] > 1e-15)
        end = np.where(((q @ a.T) >= (q @ b.T))[..., None], a[None], b[None])
        cands = np.where(within[..., None], foot, end)
        pick = np.argmax(np.einsum("nei,ni->ne", cands, q), axis=1)
        return cands[np.arange(len(q)), pick].reshape(dirs.shape)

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

    def inside(self, states, tol: float = 1e-9, strict: bool = False) -> np.ndarray:
        """Bool array (...) for states (..., 3) = (θ, φ, ψ) in degrees: the ranges (φ on the
        pole always passes: every meridian meets there), then the polygon with a band of
        ``BOUNDARY_TOLERANCE`` (or ``tol`` in degrees if wider) — none when ``strict`` (a state a
        correction moved inside must pass by the crossing count itself). The one inside test:
        ``aohm.model.pose.joint_limit_mask`` adds only the joint's fixed freedoms."""
        s = np.asarray(states, float)
        ok = np.ones(s.shape[:-1], bool)
        for k, rng in enumerate(self.ranges):
            if rng is not None:
                inside = rng.contains(s[..., k], tol)
                if k == 1:
                    inside |= np.abs(np.sin(np.radians(s[..., 0]))) < 1e-12
                ok &= inside
        if self.polygon is not None:
            band = 0.0 if strict else max(tol * np.pi / 180, BOUNDARY_TOLERANCE)
            if ok.ndim == 0:
                ok = ok & self.polygon.contains(s[0], s[1], tol=band)
            else:
                rows = np.nonzero(ok)
                ok[rows] = self.polygon.contains(s[..., 0][rows], s[..., 1][rows], tol=band)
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
