"""Film edits for captured motion: reduce keys, spread a pose edit over a range.

Both are one undo step (``FilmEdit``: undo puts back the film, frame and pose before) and keep
the frame on show, so the animator sees the same moment before and after.
"""

from __future__ import annotations

import numpy as np

from aohm.editor.commands import FilmEdit, PoseEdit
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.interp import DEFAULT_MODE
from aohm.interp.layers import layer_of_edit, reduce_beneath, set_layers
from aohm.interp.reduce import Reduction, check_tolerance, reduce_keys
from aohm.motion.layer import Layered, check_range


class ReduceKeys(FilmEdit):
    """Film → Reduce keys: the fewest key-frames the default inbetweens need to stay within
    ``tolerance`` cm of every frame (``aohm.interp.reduce``); the rest become those inbetweens."""

    def __init__(self, session: Session, tolerance: float, mode: str = DEFAULT_MODE):
        self.tolerance, self.mode = check_tolerance(tolerance), mode
        self.result: Reduction | None = None
        super().__init__(session, f"reduce keys to {self.tolerance:g} cm")

    def _make(self, snap):
        if len(snap.film) < 3:
            raise AohmError("reducing keys needs a film of three frames or more")
        self.result = reduce_beneath(snap.film, lambda f: reduce_keys(f, self.tolerance, self.mode))
        snap.film = self.result.film
        snap.pose = snap.film.load_frame(snap.current) if snap.current else snap.pose
        return snap

    def summary(self) -> str:
        r = self.result
        assert r is not None  # the summary of a reduction that ran (the command's first do)
        return (
            f"kept {r.kept} of {len(r.film)} frames as key-frames; worst error {r.worst_cm:.3g} cm "
            f"at frame {r.worst_frame} (tolerance {self.tolerance:g} cm)"
        )


class SpreadEdit(FilmEdit):
    """Spread the last pose edit of one frame over frames first..last as an animation layer
    (``aohm.model.layers``), blended in and out over ``falloff`` frames either side,
    so it does not pop; the layer stays one: it can be reweighted, muted or removed later."""

    def __init__(self, session: Session, edit: PoseEdit, first: int, last: int, falloff: int, name: str | None = None):
        if edit.frame is None:
            raise AohmError("the last edit was not of a frame of the film")
        check_range(session.film, first, last, falloff)
        if not first <= edit.frame <= last:
            raise AohmError(f"the edited frame {edit.frame} is not in frames {first} to {last}")
        taken = {lay.name for lay in session.film.layers or ()}
        self.name = name or next(f"spread-{k}" for k in range(1, len(taken) + 2) if f"spread-{k}" not in taken)
        if self.name in taken:
            raise AohmError(f"the film has a layer called {self.name!r} already")
        self.edit, self.first, self.last, self.falloff = edit, first, last, falloff
        self.layered: Layered | None = None
        super().__init__(
            session,
            f"spread the edit of frame {edit.frame} over frames {first}-{last} as layer "
            f"{self.name}" + (f", blending over {falloff}" if falloff else ""),
        )

    def _make(self, snap):
        f = self.edit.frame
        assert f is not None  # refused above: an edit not of a frame
        film = snap.film.copy()
        rows = getattr(self.edit, "_rows", None)
        if rows is not None:  # the frames as they were before the pose edit, to the bit
            film.put_rows(rows[0], rows[1])
            film.stale = None
        else:
            film.roots[f - 1], film.angles[f - 1] = self.edit.before.root, self.edit.before.angles
        layer = layer_of_edit(
            film, self.name, self.edit.before, self.edit.after, f, self.first, self.last, self.falloff
        )
        set_layers(film, (*(film.layers or ()), layer))
        self.layer = layer
        w = layer.envelope(np.arange(len(film)))
        self.layered = Layered(film, w, [])
        snap.film = film
        snap.current = f
        snap.pose = snap.film.load_frame(f)
        self.notes = []
        return snap
