"""Film edits for captured motion: reduce keys, spread a pose edit over a range.

Both are one undo step (``FilmEdit``: undo puts back the film, frame and pose before) and keep
the frame on show, so the animator sees the same moment before and after.
"""

from __future__ import annotations

from aohm.editor.commands import FilmEdit, PoseEdit
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.interp import DEFAULT_MODE
from aohm.interp.reduce import check_tolerance, reduce_keys
from aohm.model.pose import Pose
from aohm.motion.layer import check_range, layer_edit


class ReduceKeys(FilmEdit):
    """Film → Reduce keys: the fewest key-frames the default inbetweens need to stay within
    ``tolerance`` cm of every frame (``aohm.interp.reduce``); the rest become those inbetweens."""

    def __init__(self, session: Session, tolerance: float, mode: str = DEFAULT_MODE):
        self.tolerance, self.mode = check_tolerance(tolerance), mode
        self.result = None
        super().__init__(session, f"reduce keys to {self.tolerance:g} cm")

    def _make(self, snap):
        if len(snap.film) < 3:
            raise AohmError("reducing keys needs a film of three frames or more")
        self.result = reduce_keys(snap.film, self.tolerance, self.mode)
        snap.film = self.result.film
        snap.pose = snap.film.load_frame(snap.current) if snap.current else snap.pose
        return snap

    def summary(self) -> str:
        r = self.result
        return (f"kept {r.kept} of {len(r.film)} frames as key-frames; worst error {r.worst_cm:.3g} cm "
                f"at frame {r.worst_frame} (tolerance {self.tolerance:g} cm)")


class SpreadEdit(FilmEdit):
    """Spread the last pose edit of one frame over frames first..last as a layer, blended in
    and out over ``falloff`` frames either side (``aohm.motion.layer``), so it does not pop."""

    def __init__(self, session: Session, edit: PoseEdit, first: int, last: int, falloff: int):
        if edit.frame is None:
            raise AohmError("the last edit was not of a frame of the film")
        check_range(session.film, first, last, falloff)
        if not first <= edit.frame <= last:
            raise AohmError(f"the edited frame {edit.frame} is not in frames {first} to {last}")
        self.edit, self.first, self.last, self.falloff = edit, first, last, falloff
        self.layered = None
        super().__init__(session, f"spread the edit of frame {edit.frame} over frames {first}-{last}"
                                  + (f", blending over {falloff}" if falloff else ""))

    def _make(self, snap):
        f = self.edit.frame
        before: Pose = self.edit.before
        after = snap.film.load_frame(f)
        film = snap.film.copy()
        film.angles[f - 1], film.roots[f - 1] = before.angles, before.root
        self.layered = layer_edit(film, before, after, self.first, self.last, self.falloff)
        snap.film = self.layered.film
        snap.current = f
        snap.pose = snap.film.load_frame(f)
        self.notes = ([f"{len(self.layered.corrected)} states kept inside joint limits"]
                      if self.layered.corrected else [])
        return snap
