"""A plan of key-frames for key reduction: the fewest keys along the film's world paths.

Splitting a film top-down at its worst frames (Douglas–Peucker) and pruning afterwards keeps
more keys than needed: a key put at the worst frame of a long gap is rarely where the fewest
keys would go. Here the keys are chosen by dynamic programming instead, on a stand-in for the
inbetweener cheap enough to try every gap: a Catmull-Rom curve through the *world* positions of
every joint and end at the two keys, its tangents from the frames one gap length before and
after (mirrored at the film's ends, as the inbetweener's splines are).

The stand-in is not the inbetweener: that interpolates joint rotations with auto-clamped
tangents (flat where a joint turns back among the keys, which a capture's knee does between
frames, not at them) and stage 2 holds contacts. So each point of each frame has its own
allowance, which ``aohm.interp.reduce`` tightens where the inbetweener itself missed, and the
plan is made again (``StandIn.plan``): the gaps were tried once, at the loosest allowance, and
only their misses are compared again.

A gap from a frame is tried one frame longer only while the shorter one fitted, so the work
follows the keys the film needs, not the square of its length.
"""

from __future__ import annotations

import numpy as np

#: The longest gap tried (frames): beyond it a gap is split anyway (a still stretch of minutes).
LONGEST_GAP = 480


def _hermite_rows(length: int) -> np.ndarray:
    """(length − 1, 4): the cubic Hermite basis (h00, h10, h01, h11) at u = s / length."""
    u = np.arange(1, length) / length
    u2, u3 = u * u, u * u * u
    return np.stack([2 * u3 - 3 * u2 + 1, u3 - 2 * u2 + u, -2 * u3 + 3 * u2, u3 - u2], axis=1)


class StandIn:
    """Every gap the stand-in curve keeps within ``ceiling`` cm, with its misses per frame and
    point, for plans under any allowance up to the ceiling.

    points (F, P, 3): every joint and end of every frame."""

    def __init__(self, points: np.ndarray, ceiling: float, longest: int = LONGEST_GAP):
        p = np.asarray(points, float)
        f, n_points = p.shape[:2]
        flat = p.reshape(f, -1)
        self.frames, self.points = f, n_points
        self._flat = flat
        starts, lengths, misses, where = [np.arange(max(f - 1, 0))], [np.ones(max(f - 1, 0), np.int64)], [], []
        alive = np.arange(max(f - 1, 0))  # gaps of the last length that fitted
        for length in range(2, min(longest, f - 1) + 1):
            i = alive[alive + length < f]
            if not len(i):
                break
            j = i + length
            p0, p1 = flat[i], flat[j]
            before = np.where((i >= length)[:, None], flat[np.maximum(i - length, 0)], 2 * p0 - p1)
            after = np.where((j + length < f)[:, None], flat[np.minimum(j + length, f - 1)], 2 * p1 - p0)
            terms = np.stack([p0, (p1 - before) / 2, p1, (after - p0) / 2])  # (4, N, 3P)
            curve = np.einsum("sk,knc->nsc", _hermite_rows(length), terms)  # (N, L−1, 3P)
            at = i[:, None] + np.arange(1, length)[None, :]  # (N, L−1) frames
            d = curve.reshape(len(i), length - 1, n_points, 3) - p[at]
            miss = np.sqrt(np.einsum("nspk,nspk->nsp", d, d))  # (N, L−1, P)
            fits = miss.max(axis=(1, 2)) <= ceiling
            starts.append(i[fits])
            lengths.append(np.full(int(fits.sum()), length, np.int64))
            kept = miss[fits].reshape(-1)
            # float32 halves the memory the plans read; rounded up, so a plan never fits a gap
            # the float64 misses would not
            low = kept.astype(np.float32)
            misses.append(np.where(low < kept, np.nextafter(low, np.float32(np.inf)), low))
            where.append(
                (
                    np.repeat(at[fits].reshape(-1), n_points) * n_points
                    + np.tile(np.arange(n_points), int(fits.sum()) * (length - 1))
                ).astype(np.int32)
            )
            alive = i[fits]
        self.starts = np.concatenate(starts)
        self.lengths = np.concatenate(lengths)
        # the gaps of length ≥ 2, their misses laid out one block of (L − 1)·P after another
        self.miss = np.concatenate(misses) if misses else np.zeros(0, np.float32)
        self.at = np.concatenate(where) if where else np.zeros(0, np.int32)  # frame · P + point
        sizes = (self.lengths - 1) * n_points
        self.offset = np.concatenate([[0], np.cumsum(sizes)])[:-1]  # each gap's first miss
        self.long = np.flatnonzero(sizes > 0)
        # the last plan's allowance and every gap's worst miss over it: a plan made again
        # compares only the gaps over frames whose allowance changed
        self._allowed: np.ndarray | None = None
        self._worst = np.zeros(len(self.starts))

    def _worst_of(self, gaps: np.ndarray, allow: np.ndarray) -> np.ndarray:
        """The largest miss over allowance of each of the (long) ``gaps``, allowance flat (F·P,)."""
        sizes = (self.lengths[gaps] - 1) * self.points
        first = np.concatenate([[0], np.cumsum(sizes)[:-1]])
        rows = np.repeat(self.offset[gaps] - first, sizes) + np.arange(int(sizes.sum()))
        return np.maximum.reduceat(self.miss[rows] / allow[self.at[rows]], first)

    def misses(self, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """(G, P): the stand-in's largest miss of each point in the gaps ``starts`` → ``ends``
        (frame indices; any gaps, tried or not)."""
        out = np.zeros((len(starts), self.points))
        for k, (i, j) in enumerate(zip(np.asarray(starts).tolist(), np.asarray(ends).tolist())):
            length = j - i
            if length < 2:
                continue
            p0, p1 = self._flat[i], self._flat[j]
            before = self._flat[i - length] if i >= length else 2 * p0 - p1
            after = self._flat[j + length] if j + length < self.frames else 2 * p1 - p0
            curve = _hermite_rows(length) @ np.stack([p0, (p1 - before) / 2, p1, (after - p0) / 2])
            d = curve.reshape(length - 1, self.points, 3) - self._flat[i + 1 : j].reshape(length - 1, self.points, 3)
            out[k] = np.sqrt(np.einsum("spk,spk->sp", d, d)).max(axis=0)
        return out

    def plan(self, allowance) -> np.ndarray:
        """(F,) bool: the fewest keys (first and last frame included) such that in every gap
        between them the stand-in misses no point of any frame by more than its allowance (one
        number of cm, or (F, P)); among as few keys, the plan whose worst gap has the most room
        under its allowance (for the inbetweener's own differences: measured on the shared
        captures, fewer keys in the end than the least sum of squared misses)."""
        f = self.frames
        keys = np.zeros(f, bool)
        if f <= 2:
            keys[:] = True
            return keys
        allow = np.array(np.broadcast_to(np.asarray(allowance, float), (f, self.points)))
        if self._allowed is None:
            self._worst = np.zeros(len(self.starts))
            redo = self.long
        else:
            # only the gaps with a frame whose allowance changed since the last plan
            changed = np.cumsum(np.any(allow != self._allowed, axis=1))
            ends = self.starts[self.long] + self.lengths[self.long]
            redo = self.long[changed[ends - 1] > changed[self.starts[self.long]]]
        self._allowed = allow
        flat = allow.reshape(-1).astype(np.float32)
        if len(redo) > len(self.long) // 3:  # most of them: one pass over every miss
            self._worst[self.long] = np.maximum.reduceat(self.miss / flat[self.at], self.offset[self.long])
        elif len(redo):
            self._worst[redo] = self._worst_of(redo, flat)
        worst = self._worst
        ok = worst <= 1.0 - 1e-6  # below float32's rounding of the ratio
        return _fewest(self.starts[ok], self.starts[ok] + self.lengths[ok], worst[ok], f)


def _fewest(starts: np.ndarray, ends: np.ndarray, cost: np.ndarray, f: int) -> np.ndarray:
    """Keys from frame 0 to f − 1 through allowed gaps (starts → ends): fewest, then the least
    largest ``cost`` of a gap on the way."""
    order = np.argsort(ends, kind="stable")
    starts, ends, cost = starts[order], ends[order], cost[order]
    bounds = np.searchsorted(ends, np.arange(f + 1))
    count = np.full(f, np.iinfo(np.int64).max // 2)
    spare = np.zeros(f)
    came = np.zeros(f, np.int64)
    count[0] = 1
    for j in range(1, f):  # the gaps ending at j, all at once
        a, b = bounds[j], bounds[j + 1]
        i = starts[a:b]
        c = count[i] + 1
        s = np.maximum(spare[i], cost[a:b])
        best = np.lexsort((s, c))[0]
        count[j], spare[j], came[j] = c[best], s[best], i[best]
    keys = np.zeros(f, bool)
    j = f - 1
    while j > 0:
        keys[j] = True
        j = came[j]
    keys[0] = True
    return keys


__all__ = ["StandIn", "LONGEST_GAP"]
