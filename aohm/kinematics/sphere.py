"""Spherical geometry for the reach solver (thesis section 3.2.1, Figs. 3.7-3.11, App. A).

The elbow (knee) circle is a *small circle* on the unit sphere of upper-segment directions:
all points at angular radius β from an axis w,

    p(α) = cos β · w + sin β · (cos α · e1 + sin α · e2),

with (e1, e2) an orthonormal pair perpendicular to w. Every limit boundary the solver meets
is either a great circle (a polygon edge, a φ meridian) or a small circle about the pole (a θ
limit); each meets p(α) where ``A cos α + B sin α = C``, solved with ``atan2`` (docs/design.md:
never the thesis's ``tan⁻¹(A/B)`` forms, which lose quadrants).

Angle interval sets on the circle are lists of ``(start, end)`` pairs in radians with
``start`` in [-π, π) and ``start <= end <= start + 2π`` (so an interval crossing ±π has
``end > π``); the full circle is ``(-π, π)``. Everything is vectorised over leading axes.
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from aohm.model.limits import SphericalPolygon
from aohm.model.rotation import polar_angles, wrap_radians

TAU = 2.0 * np.pi
#: Below this |A, B| magnitude ``A cos α + B sin α = C`` has no usable roots (the circle is
#: parallel to the boundary, or degenerate); callers get NaN, never a division by zero.
DEGENERATE = 1e-14


def circular_distance(a, b):
    """Unsigned angle between a and b around the circle, in [0, π]."""
    return np.abs(wrap_radians(np.asarray(a, float) - b))


def solve_cos_sin(A, B, C):
    """Roots α of ``A cos α + B sin α = C``: (α1, α2) in [-π, π), NaN where there are none.

    A tangent (|C| = hypot(A, B)) gives a double root; |C| a hair over hypot(A, B) (rounding)
    still counts as tangent so that tangent cases are defined, not lost.
    """
    A, B, C = np.broadcast_arrays(np.asarray(A, float), np.asarray(B, float), np.asarray(C, float))
    r = np.hypot(A, B)
    ok = r > DEGENERATE
    ratio = np.where(ok, C / np.where(ok, r, 1.0), 2.0)
    ok &= np.abs(ratio) <= 1.0 + 1e-12
    base = np.arctan2(B, A)
    half = np.arccos(np.clip(ratio, -1.0, 1.0))
    a1 = np.where(ok, wrap_radians(base + half), np.nan)
    a2 = np.where(ok, wrap_radians(base - half), np.nan)
    return a1, a2


# --- small circles ---------------------------------------------------------------------------
def circle_angle(axis, e1, e2, points):
    """The circle parameter α of each point's projection onto the circle's plane."""
    p = np.asarray(points, float)
    return np.arctan2(np.sum(p * e2, -1), np.sum(p * e1, -1))


# --- spherical polygons -----------------------------------------------------------------------
class PolygonTest:
    """The limit patch's inside test as the reach solver asks it: the core's sector-based
    crossing test (``aohm.model.limits.SphericalPolygon.contains_directions``) without the
    boundary band, for arrays, and the same sectors walked on plain floats for the handful of
    swivel pieces of one solve (a numpy call costs more than the whole test there).

    ``a``, ``b`` (E, 3) are the edges' ends and ``normals`` their unit great-circle normals,
    for the solver's circle ∩ arc equations.
    """

    def __init__(self, units, polygon: SphericalPolygon | None = None):
        a = np.asarray(units, float)
        b = np.roll(a, -1, axis=0)
        self.a, self.b = a, b
        n = np.cross(a, b)
        self.normals = n / np.linalg.norm(n, axis=1, keepdims=True)
        if polygon is None:
            t, p = polar_angles(a)
            polygon = SphericalPolygon(tuple(zip(np.degrees(t).tolist(), np.degrees(p).tolist())))
        self.polygon = polygon
        # the core's sectors: the azimuth cuts, and per sector the normals of the edges its
        # meridians meet (zero rows are padding, never a crossing)
        cuts, table = polygon.sectors
        self._cuts = cuts.tolist()
        self._sector_normals = [tuple(tuple(v) for v in row if any(v)) for row in table.tolist()]

    def contains(self, points) -> np.ndarray:
        return self.polygon.contains_directions(points, tol=0.0)

    def contains_list(self, points) -> list[bool]:
        """:meth:`contains` for a few points given as (x, y, z) tuples, on plain floats."""
        out = []
        cuts, rows, last = self._cuts, self._sector_normals, len(self._cuts) - 1
        for px, py, pz in points:
            # searchsorted(side="right") - 1, wrapped: the sector holding the point's azimuth
            k = bisect.bisect_right(cuts, math.atan2(py, px)) - 1
            count = 0
            for nx, ny, nz in rows[k if k >= 0 else last]:
                if (nx * px + ny * py + nz * pz) * nz < 0:
                    count += 1
            out.append(count % 2 == 0 and pz > -1 + 1e-12)
        return out


# --- angle interval sets ----------------------------------------------------------------------
def _in_interval(x, s, e):
    return (np.asarray(x, float) - s) % TAU <= (e - s) + 1e-15


def interval_contains(intervals, x) -> np.ndarray:
    """Whether angle(s) x lie in any interval of the set."""
    x = np.asarray(x, float)
    out = np.zeros(x.shape, bool)
    for s, e in intervals:
        out |= _in_interval(x, s, e)
    return out


def normalize_intervals(intervals) -> list[tuple[float, float]]:
    """Canonical form: starts in [-π, π), overlapping or touching intervals merged, sorted."""
    ivs = [(float(s), float(e)) for s, e in intervals if e >= s]
    if any(e - s >= TAU - 1e-15 for s, e in ivs):
        return [(-np.pi, np.pi)]
    if not ivs:
        return []
    breaks = sorted({float(wrap_radians(s)) for s, _ in ivs} | {float(wrap_radians(e)) for _, e in ivs})
    return _runs(breaks, lambda m: interval_contains(ivs, m), point_sets=[ivs])


def _runs(breaks, member, point_sets=()) -> list[tuple[float, float]]:
    """Merge the sub-arcs between sorted breaks (in [-π, π)) whose midpoints are members."""
    b = np.asarray(breaks, float)
    if b.size == 0:
        return [(-np.pi, np.pi)] if member(np.array([0.0]))[0] else []
    starts = b
    stops = np.append(b[1:], b[0] + TAU)
    mids = (starts + stops) / 2
    ok = member(wrap_radians(mids)) & (stops > starts)
    if ok.all():
        return [(-np.pi, np.pi)]
    out: list[list[float]] = []
    for s, e, k in zip(starts, stops, ok):
        if not k:
            continue
        if out and abs(out[-1][1] - s) < 1e-15:
            out[-1][1] = e
        else:
            out.append([s, e])
    if len(out) > 1 and abs(out[-1][1] - (out[0][0] + TAU)) < 1e-15:  # joined across ±π
        first = out.pop(0)
        out[-1][1] = first[1] + TAU
    # isolated points (zero-width intervals) survive only if given as such
    for ivs in point_sets:
        for s, e in ivs:
            if e == s and not interval_contains([tuple(x) for x in out], s):
                out.append([float(wrap_radians(s)), float(wrap_radians(s))])
    res = [(float(wrap_radians(s)), float(wrap_radians(s)) + (e - s)) for s, e in out]
    return sorted(res)


def complement_intervals(a) -> list[tuple[float, float]]:
    a = normalize_intervals(a)
    if not a:
        return [(-np.pi, np.pi)]
    if a == [(-np.pi, np.pi)]:
        return []
    breaks = sorted({float(wrap_radians(x)) for s, e in a for x in (s, e)})
    return _runs(breaks, lambda m: ~interval_contains(a, m))


def largest_interval(intervals) -> tuple[float, float] | None:
    if not intervals:
        return None
    return max(intervals, key=lambda iv: iv[1] - iv[0])


def interval_middle(interval) -> float:
    s, e = interval
    return float(wrap_radians((s + e) / 2))
