"""The film edit: an edit of the film as a whole, whose undo puts back the film, frame and
pose before it, keeping only the frames it changed (``aohm.editor.film_patch``). The base of
the frame edits (``aohm.editor.frame_edits``) and the film edits (``aohm.editor.film_edits``)."""

from __future__ import annotations

import dataclasses

from aohm.editor.command import Command
from aohm.editor.film_patch import FilmPatch
from aohm.editor.session import Session, Snapshot, new_revision
from aohm.interp import live
from aohm.model.film import Film
from aohm.model.pose import Pose


class FilmEdit(Command):
    """An edit of the film as a whole; undo puts back the film, frame and pose before it.

    The step keeps only the frames the edit changed (``FilmPatch``), not the film before and
    after it: a long film's history stays small. A film that changed more than its frames
    (another figure, frame rate or figure mode), or a whole film replaced, is kept whole."""

    whole_film = False  # True: replaces the film, with its file and saved state (open, import, new)

    def __init__(self, session: Session, label: str):
        self.session = session
        self.label = label
        session.settle()  # a gesture's key edits are evaluated before a film edit
        before = session._snapshot(copy_film=False)  # _make edits its own copy, not this film
        self.before_revision = session.revision
        self.after_revision = new_revision()
        after = self._make(session._snapshot())  # errors here: nothing has changed
        old, new = before.film, after.film
        assert old is not None and new is not None  # a session's snapshots hold its film
        self.patch = None if self.whole_film else FilmPatch.between(old, new)
        if self.patch is not None:
            # the inbetweens follow the keys the edit changed: the frames it marked, or the run
            # of frames it changed when it built a new film without marks
            if new.stale is None and (len(self.patch.before) or len(self.patch.after)):
                new.mark(self.patch.start, self.patch.start + len(self.patch.after))
            if live.settle(new) is not None:
                self.patch = FilmPatch.between(old, new)
                if after.current:
                    after.pose = new.load_frame(min(after.current, len(new)))
        self._made = None
        if self.patch is None and new.stale is not None and not self.whole_film:
            live.settle(new)  # (a film whose pins or layers moved is kept whole: settled here)
            if after.current:
                after.pose = new.load_frame(min(after.current, len(new)))
        if self.patch is None:
            before = dataclasses.replace(before, film=old.copy())  # the live film changes later
        else:
            self._made = new  # the first do() hands it to the session; then only the patch stays
            before = dataclasses.replace(before, film=None)
            after = dataclasses.replace(after, film=None)
        self.before, self.after = before, after

    def _make(self, snap: Snapshot) -> Snapshot:
        raise NotImplementedError

    def do(self) -> None:
        if self.patch is None:
            self.session._put_snapshot(self.after, self.after_revision, self.whole_film)
            return
        film = self._made if self._made is not None else self.patch.forward(self.session.film)
        self._made = None
        self.session._put_snapshot(self.after, self.after_revision, self.whole_film, film=film)

    def undo(self) -> None:
        if self.patch is None:
            self.session._put_snapshot(self.before, self.before_revision, self.whole_film)
            return
        self.session._put_snapshot(
            self.before, self.before_revision, self.whole_film, film=self.patch.backward(self.session.film)
        )


def _frame_and_pose(film: Film, number: int | None, fallback: Pose):
    if not len(film):
        return None, fallback
    n = min(max(number or 1, 1), len(film))
    return n, film.load_frame(n)
