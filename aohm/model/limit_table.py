"""Every joint's limits tested at once: the inside test of ``JointLimits.inside`` (plus the
freedoms a joint lacks, as ``aohm.model.pose.joint_limit_mask``) for states (N, J, 3) of many
joints in one pass of array operations.

Why: the inbetweener tests limits several times per call (the swing repair, the keys, the
correction after stage 1), and a joint-by-joint loop cost about 40 % of a small call's time
— the interactive case, where one key's gaps are evaluated again — in per-call overhead, not
in arithmetic. The ranges are compared as (J, 3) tables; the spherical polygons (docs/design.md
section 3: crossing parity of the arc from the pole, per azimuth sector) share one table of
sectors, each polygon's azimuths offset into a span of their own so one sorted search finds
every joint's sector.
"""

from __future__ import annotations

import weakref

import numpy as np

from aohm.model.limits import BOUNDARY_TOLERANCE
from aohm.model.pose import joint_limit_mask
from aohm.model.rotation import direction
from aohm.model.skeleton import Skeleton

_TABLES: "weakref.WeakKeyDictionary[Skeleton, LimitTable]" = weakref.WeakKeyDictionary()
_SPAN = 8 * np.pi  # each polygon's azimuths (−π, π] are moved into a span of their own


#: Above this many states per joint, a joint's own test is as fast (its arithmetic dominates,
#: and it tests only the freedoms the joint has), so the table hands the work to it.
PER_JOINT_ROWS = 1000


class LimitTable:
    def __init__(self, skeleton: Skeleton):
        j = len(skeleton)
        self._skeleton = weakref.ref(skeleton)  # the table must not keep its figure alive
        self.fixed = ~skeleton.free
        self.rest = skeleton.rest_state.copy()
        self.has = np.zeros((j, 3), bool)
        self.periodic = np.zeros((j, 3), bool)
        self.lo = np.zeros((j, 3))
        self.hi = np.zeros((j, 3))
        for i, lim in enumerate(skeleton.limits):
            for k, rng in enumerate(lim.ranges):
                if rng is not None:
                    self.has[i, k], self.periodic[i, k] = True, rng.periodic
                    self.lo[i, k], self.hi[i, k] = rng.lo, rng.hi
        self.span = self.hi - self.lo
        self.polygons = {i: lim.polygon for i, lim in enumerate(skeleton.limits) if lim.polygon is not None}
        self.slot = np.full(j, -1)  # each polygon joint's place in the tables
        cuts, tables, starts = [], [], []
        width = max([p.sectors[1].shape[1] for p in self.polygons.values()], default=1)
        at = 0
        for p, (i, poly) in enumerate(self.polygons.items()):
            c, t = poly.sectors
            self.slot[i] = p
            cuts.append(c + _SPAN * p)
            tables.append(np.pad(t, ((0, 0), (0, width - t.shape[1]), (0, 0))))
            starts.append(at)
            at += len(c)
        self.cuts = np.concatenate(cuts) if cuts else np.zeros(0)
        self.table = np.concatenate(tables) if tables else np.zeros((0, width, 3))
        self.starts = np.array(starts, int)
        self.sizes = np.array([len(c) for c in cuts], int)

    def inside(self, states, joints=None, strict: bool = False, tol: float = 1e-9) -> np.ndarray:
        """(N, M) bool for states (N, M, 3) of ``joints`` (M,) (default every joint, M = J):
        ``joint_limit_mask`` of each column."""
        s = np.asarray(states, float)
        js = np.arange(s.shape[1]) if joints is None else np.asarray(joints, int).reshape(-1)
        if len(s) > PER_JOINT_ROWS:
            sk = self._skeleton()
            assert sk is not None  # the figure holds its table: it is alive while the table is used
            return (
                np.stack([joint_limit_mask(sk, j, s[:, c], strict=strict) for c, j in enumerate(js.tolist())], axis=1)
                if len(js)
                else np.ones((len(s), 0), bool)
            )
        return self._test(s, js, strict, tol)  # the joints' tables broadcast over the rows

    def inside_pairs(self, states, joints, strict: bool = False, tol: float = 1e-9) -> np.ndarray:
        """(P,) bool: state ``states[p]`` (P, 3) of joint ``joints[p]`` inside its limits."""
        s, js = np.asarray(states, float).reshape(-1, 3), np.asarray(joints, int).reshape(-1)
        if len(s) > PER_JOINT_ROWS * max(len(self.fixed) // 2, 1):
            sk, out = self._skeleton(), np.zeros(len(s), bool)
            assert sk is not None  # as above
            for j in np.unique(js):
                sel = np.flatnonzero(js == j)
                out[sel] = joint_limit_mask(sk, int(j), s[sel], strict=strict)
            return out
        return self._test(s, js, strict, tol)

    def _test(self, s: np.ndarray, js: np.ndarray, strict: bool, tol: float) -> np.ndarray:
        """States s (..., 3) of joints js (shaped like s[..., 0]'s last axis, broadcast)."""
        fixed, has = self.fixed[js], self.has[js]
        ok = np.ones(s.shape[:-1], bool)
        for k in range(3):  # a freedom's tests only where some joint has them
            v = s[..., k]
            if fixed[..., k].any():
                ok &= ~fixed[..., k] | (np.abs(v - self.rest[js, k]) < 1e-9)
            if not has[..., k].any():
                continue
            lo, hi, periodic = self.lo[js, k], self.hi[js, k], self.periodic[js, k]
            within = ((v >= lo - tol) & (v <= hi + tol)) | ~has[..., k]
            if periodic.any():  # a wedge around the circle (few figures have one)
                span = self.span[js, k]
                with np.errstate(invalid="ignore"):
                    rel = (v - lo) % 360.0
                within = np.where(periodic, (span >= 360.0) | (rel <= span + tol) | (rel >= 360.0 - tol), within)
            if k == 1:  # φ on the pole: any φ (every meridian meets there)
                within |= np.abs(np.sin(np.radians(s[..., 0]))) < 1e-12
            ok &= within
        slots = np.broadcast_to(self.slot[js], ok.shape)
        at = np.nonzero(ok & (slots >= 0))
        if len(at[0]):
            ok[at] = self._in_polygons(s[at], slots[at], 0.0 if strict else max(tol * np.pi / 180, BOUNDARY_TOLERANCE))
        return ok

    def _in_polygons(self, states: np.ndarray, slots: np.ndarray, band: float) -> np.ndarray:
        """(R,) inside test of states (R, 3) each against polygon ``slots[r]``."""
        q = direction(np.radians(states[:, 0]), np.radians(states[:, 1]))
        az = np.arctan2(q[:, 1], q[:, 0]) + _SPAN * slots
        start, size = self.starts[slots], self.sizes[slots]
        k = start + (np.searchsorted(self.cuts, az, side="right") - 1 - start) % size
        n = self.table[k]  # (R, M, 3)
        side = np.einsum("nmi,ni->nm", n, q) * n[:, :, 2]
        inside = (np.count_nonzero(side < 0, axis=1) % 2 == 0) & (q[:, 2] > -1 + 1e-12)
        if band > 0:
            out = np.flatnonzero(~inside)
            for p in np.unique(slots[out]):
                sel = out[slots[out] == p]
                poly = list(self.polygons.values())[int(p)]
                inside[sel] = poly.boundary_distance(q[sel]) <= band
        return inside


def limit_table(skeleton: Skeleton) -> LimitTable:
    """The skeleton's table (made once per skeleton)."""
    table = _TABLES.get(skeleton)
    if table is None:
        table = _TABLES[skeleton] = LimitTable(skeleton)
    return table
