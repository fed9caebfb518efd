"""What a film edit changed, as the frames it replaced: the undo history of a long film.

A film edit (save, insert, copy, delete frames, inbetween, reduce keys, ...) used to keep the
whole film before and after it for undo: two copies per step, 91 MB for a 100 000-frame film,
with no limit on the steps, and ~120 ms an edit spent copying. Nearly every edit changes one
run of frames — a saved frame, an inserted one, a deleted range, a gap's inbetweens — so the
step keeps that run instead: the frames before and after it agree, and the patch holds the
``before`` frames and the ``after`` frames that replaced them from ``start`` on. Applying it
copies the film once (a new Film, so no one holding the old one sees it change).

Frames are compared by their bits, so undo gives back the film to the bit (-0.0 and 0.0
differ, as they do in the file).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.model.film import Film


@dataclass(frozen=True)
class FilmPatch:
    start: int  # 0-based first frame that differs
    before: Film  # the frames the edit replaced (maybe none: an insert)
    after: Film  # the frames that took their place (maybe none: a delete)

    @classmethod
    def between(cls, old: Film, new: Film) -> FilmPatch | None:
        """The patch turning ``old`` into ``new``, or None when they differ in more than their
        frames (another figure, frame rate or figure mode): then the edit keeps both films."""
        if (
            old.skeleton is not new.skeleton
            or old.fps != new.fps
            or old.figure != new.figure
            or (old.shifts is None) != (new.shifts is None)
            or old.layers is not new.layers
            or old.pins is not new.pins
        ):
            return None  # (other layers or pins: the edit keeps both films)
        n_old, n_new = len(old), len(new)
        common = min(n_old, n_new)
        same = _same_rows(old, slice(0, common), new, slice(0, common))
        head = int(np.argmin(same)) if not same.all() else common
        room = common - head  # frames left on both sides after the equal head
        same_tail = _same_rows(old, slice(n_old - room, n_old), new, slice(n_new - room, n_new))[::-1]
        tail = int(np.argmin(same_tail)) if not same_tail.all() else room
        return cls(head, old.take(slice(head, n_old - tail)), new.take(slice(head, n_new - tail)))

    def forward(self, film: Film) -> Film:
        """``film`` (the state before the edit) with the edit applied."""
        return _spliced(film, self.start, len(self.before), self.after)

    def backward(self, film: Film) -> Film:
        """``film`` (the state after the edit) with the edit taken back."""
        return _spliced(film, self.start, len(self.after), self.before)

    @property
    def frames(self) -> int:
        """Frames the patch holds (what the undo step keeps)."""
        return len(self.before) + len(self.after)


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a).view(np.int64)


def _same_rows(a: Film, ra: slice, b: Film, rb: slice) -> np.ndarray:
    """(n,) whether frame rows ``ra`` of ``a`` and ``rb`` of ``b`` are equal to the bit."""
    n = len(range(*ra.indices(len(a))))
    if n == 0:
        return np.ones(0, bool)
    same = np.ones(n, bool)
    mine, theirs = a._columns(), b._columns()
    for name, col in mine.items():
        x, y = col[ra].reshape(n, -1), theirs[name][rb].reshape(n, -1)
        if x.dtype == np.float64:
            x, y = _bits(x), _bits(y)
        same &= (x == y).all(axis=1)
    return same


def _spliced(film: Film, start: int, removed: int, rows: Film) -> Film:
    """A new film: ``film`` with its frames ``start``..``start + removed`` replaced by ``rows``."""
    end = start + removed
    if end > len(film):
        raise ValueError(f"the patch replaces frames {start + 1}-{end} of a film of {len(film)}")

    theirs = rows._columns()
    return film._with(
        {name: np.concatenate([mine[:start], theirs[name], mine[end:]]) for name, mine in film._columns().items()}
    )
