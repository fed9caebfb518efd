"""Film edits: INTER-POL (the whole film or a range of its keys), Bake, INIT-FILM, a film
replaced (LOAD-FILM, WALK) or placed (a new film, after the last frame, at the current frame:
WALK's or an import's frames). Each is a film edit (``aohm.editor.film_edit``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aohm.editor.command import Command
from aohm.editor.files import open_film
from aohm.editor.film_edit import FilmEdit, _frame_and_pose
from aohm.editor.session import Session, Snapshot
from aohm.errors import AohmError
from aohm.interp import DEFAULT_MODE, live
from aohm.interp.check import CheckReport, check_film
from aohm.interp.check import summary as check_summary
from aohm.interp.timing import check_memory, current_counts, gap_counts
from aohm.kinematics.fk import forward_pose
from aohm.model.film import Film
from aohm.model.pose import Pose
from aohm.model.skeleton import body_hub
from aohm.motion.walk import walk


class Interpolate(FilmEdit):
    """INTER-POL: ``inbetweens`` frames between consecutive key-frames (thesis section 3.2.2)."""

    def __init__(self, session: Session, inbetweens: int | None, mode: str = DEFAULT_MODE):
        """``inbetweens`` None keeps the present number of frames between the keys."""
        if inbetweens is not None and (isinstance(inbetweens, bool) or int(inbetweens) != inbetweens or inbetweens < 0):
            raise AohmError(f"inbetweens must be a whole number ≥ 0, not {inbetweens!r}")
        self.inbetweens, self.mode = (None if inbetweens is None else int(inbetweens)), mode
        self.report = None
        self.check: CheckReport | None = None  # the motion lint of the result (aohm.interp.check), as ``aohm check``
        what = "at the present spacing" if inbetweens is None else f"{inbetweens} inbetweens"
        super().__init__(session, f"interpolate {what} ({mode})")

    def _make(self, snap):
        if len(snap.film.key_numbers) < 2:
            raise AohmError("interpolation needs at least two key-frames")
        # refused before anything is allocated when this figure's film would not fit the budget
        keys = snap.film.keys
        counts = gap_counts(current_counts(keys) if self.inbetweens is None else self.inbetweens, int(keys.sum()))
        check_memory(int(counts.sum()) + int(keys.sum()), len(snap.film.skeleton))
        # the gaps take the new spacing and mode; every inbetween is evaluated from the keys
        film, self.report = live.interpolate(snap.film, self.inbetweens, self.mode)
        film.stale = []  # evaluated whole: nothing for the edit's settle to do
        self.check = check_film(film)
        snap.film = film
        snap.current, snap.pose = _frame_and_pose(film, 1, snap.pose)
        return snap

    def summary(self) -> str:
        """What inbetweening did and what the motion lint says of it, in a line for the message
        bar: the contacts held per gap (in words), limit corrections, and the check's findings."""
        r = self.report
        if r is None:
            return ""
        parts = []
        said = list(dict.fromkeys(w for w in r.said if w not in ("nothing moves", "stage 2 off")))
        if said:
            parts.append("; ".join(said))
        if r.corrected:
            parts.append(f"{len(r.corrected)} inbetween states brought back inside joint limits")
        if self.check is not None:
            lines = check_summary(self.check)
            parts.append(
                lines[0]
                if self.check.clean
                else f"check: {len(lines)} flag{'s' if len(lines) != 1 else ''} — " + "; ".join(lines[:2])
            )
        return "; ".join(parts)

    @property
    def flagged_frames(self) -> list[int]:
        """Frames (1-based) the motion lint flagged in the result: the timeline marks them."""
        return [] if self.check is None else self.check.flagged_frames


class Bake(FilmEdit):
    """Film → Bake: every frame becomes a key holding the pose it shows (dense frames for other
    tools; nothing is evaluated any more). Reduce keys goes the other way."""

    def __init__(self, session: Session):
        super().__init__(session, "bake every frame as a key")

    def _make(self, snap):
        snap.film = live.bake(snap.film)
        snap.film.stale = []
        return snap


def standing_pose(skeleton) -> Pose:
    """The initial orientation standing at the origin: the body above x = z = 0 and its lowest
    joint or tip on the floor (y = 0). The default figure stands so already; a capture's figure
    has its rest pose where its file's root offset put it (one stood at z = -414 cm)."""
    pose = Pose.initial(skeleton)
    posed = forward_pose(skeleton, pose)
    points = np.vstack([posed.positions, posed.effectors.reshape(-1, 3)])
    hub = posed.positions[body_hub(skeleton)]
    shift = np.array([-hub[0], -points[:, 1].min(), -hub[2]])
    if np.isfinite(shift).all():
        pose.root = pose.root + shift
    return pose


class InitFilm(FilmEdit):
    """INIT-FILM: a new film of one frame in the initial orientation, standing at the origin;
    on the same figure, or on ``skeleton`` (the default figure after a capture: ``figure``
    names it)."""

    whole_film = True

    def __init__(self, session: Session, skeleton=None, figure: str | None = None):
        self.skeleton, self.figure = skeleton, figure
        super().__init__(session, "new film" if skeleton is None else f"new film on the {figure} figure")

    def _make(self, snap):
        sk = self.skeleton if self.skeleton is not None else snap.film.skeleton
        figure = self.figure if self.skeleton is not None else snap.film.figure
        film = Film.single(sk, standing_pose(sk), fps=snap.film.fps, figure=figure)
        return Snapshot(film, 1, film.load_frame(1), None, "untitled", self.after_revision)


class ReplaceFilm(FilmEdit):
    """A whole new film (loaded, imported, planned by WALK); undo brings the old one back."""

    whole_film = True

    def __init__(
        self, session: Session, film: Film, label: str, path=None, name: str | None = None, clean: bool = False
    ):
        self.film, self.path, self.clean = film, path, clean
        self.name = name or (str(getattr(path, "name", path)) if path else "untitled")
        super().__init__(session, label)

    def _make(self, snap):
        film = self.film
        n, pose = _frame_and_pose(film, 1, Pose.initial(film.skeleton))
        return Snapshot(
            film,
            n,
            pose,
            Path(self.path) if self.path else None,
            self.name,
            self.after_revision if self.clean else None,
        )


class LoadFilm(ReplaceFilm):
    """LOAD-FILM: a .film, a joint.file or a .bvh. The file is read when the command is made,
    so a bad file raises its FormatError and changes nothing. A BVH capture becomes a film on
    its own skeleton, with the import's notes (what it could not carry over exactly)
    in ``notes`` — however it was opened: LOAD-FILM, Import BVH, a drop or the command line."""

    def __init__(self, session: Session, path, progress=None):
        p = Path(path)
        film, notes = open_film(p, progress)
        native = p.suffix.lower() == ".film"
        self.imported = p.suffix.lower() == ".bvh"
        label = f"{'import' if self.imported else 'open'} {p.name}"
        # nothing is unsaved right after opening (no '*'), a capture or figure file included:
        # it stays on disk as it was; only a .film becomes the film's file (Save As for others)
        super().__init__(session, film, label, path=p if native else None, name=p.name, clean=True)
        self.notes = list(notes)


class Walk(ReplaceFilm):
    """WALK (goal-directed, thesis chapter 5): plan a walking film with these parameters."""

    def __init__(
        self,
        session: Session,
        steps: int = 4,
        step_length: float = 60.0,
        step_height: float = 10.0,
        cadence: float = 100.0,
    ):
        film = walk(
            session.skeleton,
            steps=steps,
            step_length=step_length,
            step_height=step_height,
            cadence=cadence,
            fps=session.film.fps,
            figure=session.film.figure,
        )
        super().__init__(session, film, f"walk {steps} steps")


def walk_step(session: Session, where: str = "new", **params) -> Command:
    """WALK's edit, with its frames where the animator asks (``PLACES``): a new film
    (:class:`Walk`), or appended after the last frame or inserted at the current frame
    (:class:`PlaceFilm`), where the walk starts from the pose it follows — the last frame's, or
    the frame on show's — and that pose, already in the film, is not repeated. ``params``:
    :func:`aohm.motion.walk.walk`'s steps, step_length, step_height, cadence."""
    if where == "new":
        return Walk(session, **params)
    if where not in PLACES:
        raise AohmError(f"the frames go to a new film, after the last frame or at the current frame, not {where!r}")
    start = session.film.load_frame(len(session.film)) if where == "append" and len(session.film) else session.pose
    film = walk(session.skeleton, fps=session.film.fps, start_pose=start, figure=session.film.figure, **params)
    return PlaceFilm(session, film, where, f"walk {params.get('steps', 4)} steps", skip_first=True)


class InterpolateRange(Interpolate):
    """INTER-POL on a selected range: only the key-frames from ``first`` to ``last`` are
    inbetweened; the frames before the range's first key and after its last stay as they are."""

    def __init__(self, session: Session, inbetweens: int | None, mode: str, first: int, last: int):
        self.first, self.last = int(min(first, last)), int(max(first, last))
        super().__init__(session, inbetweens, mode)
        self.label = f"{self.label} in frames {self.first}–{self.last}"

    def _make(self, snap):
        film = snap.film
        keys = [k for k in film.key_numbers if self.first <= k <= self.last]
        if len(keys) < 2:
            raise AohmError(f"interpolation needs at least two key-frames in frames {self.first}–{self.last}")
        a, b = keys[0], keys[-1]
        part = film.frames(range(a, b + 1))
        part.pins = None  # the film's pins follow the whole film's keys, below
        made, self.report = live.interpolate(part, self.inbetweens, self.mode)
        check = check_film(made)
        for g in check.gaps:  # frame numbers in the whole film
            for f in g.flags:
                f.frames = [n + a - 1 for n in f.frames]
            g.keys = (g.keys[0] + a - 1, g.keys[1] + a - 1)
        self.check = check
        out = film.joined(film.take(slice(0, a - 1)), made, film.take(slice(b, None)))
        # the range's end keys meet the film's other keys: the gaps there follow them (the
        # places just inside the range's first and last key, so no gap outside it is unbaked)
        end = a - 1 + len(made) - 1
        out.mark(a, a, unbake=False)
        out.mark(end, end, unbake=False)
        if film.pins:  # the pins' ranges follow the keys they lie between
            from aohm.interp.pins import set_pins
            from aohm.model.pins import retimed

            out.pins = None
            set_pins(out, retimed(film.pins, np.flatnonzero(film.keys), np.flatnonzero(out.keys), len(out)))
            live.settle(out)
        snap.film = out
        snap.current, snap.pose = _frame_and_pose(out, a, snap.pose)
        return snap


PLACES = ("new", "append", "insert")


def same_figure(a, b) -> bool:
    """Can frames of a film on figure ``b`` join a film on figure ``a``? The same joints in
    the same order with the same segments, limit frames and freedoms (so θ φ ψ mean the same)."""
    return a is b or (
        list(a.names) == list(b.names)
        and np.array_equal(a.parents, b.parents)
        and np.allclose(a.offsets, b.offsets)
        and np.allclose(a.limit_frames, b.limit_frames)
        and np.array_equal(a.free, b.free)
    )


class PlaceFilm(FilmEdit):
    """WALK's or an import's frames where the animator asks: as a new film (the
    film is replaced, as LOAD-FILM does), appended after the last frame, or inserted at the
    current frame (the frame on show and those after it move up). One undo step either way.
    ``skip_first``: the first frame is the pose it started from (a WALK from the current or
    last pose), already in the film."""

    def __init__(self, session: Session, film: Film, where: str, label: str, skip_first: bool = False):
        if where not in PLACES:
            raise AohmError(f"the frames go to a new film, after the last frame or at the current frame, not {where!r}")
        if where != "new" and not same_figure(session.skeleton, film.skeleton):
            raise AohmError(
                f"these frames are on another figure ({len(film.skeleton)} joints) than the film's "
                f"({len(session.skeleton)}): they can only become a new film"
            )
        self.film, self.where, self.skip_first = film, where, skip_first
        self.whole_film = where == "new"
        place = {"new": "as a new film", "append": "after the last frame", "insert": "at the current frame"}[where]
        super().__init__(session, f"{label} {place}")

    def _make(self, snap):
        add = self.film
        if self.where == "new":
            n, pose = _frame_and_pose(add, 1, Pose.initial(add.skeleton))
            return Snapshot(add, n, pose, None, "untitled", None)
        old = snap.film
        first = 1 if self.skip_first and len(add) > 1 else 0
        at = len(old) if self.where == "append" else max((snap.current or 1) - 1 + first, 0)
        film = old.joined(old.take(slice(0, at)), add.take(slice(first, None)), old.take(slice(at, None)))
        film.mark(at, at, unbake=False)  # the frames keep their inbetweens; where they meet, the gaps follow
        film.mark(at + len(add) - first, at + len(add) - first, unbake=False)
        snap.film = film
        snap.current, snap.pose = _frame_and_pose(film, at + 1, snap.pose)
        self.added = len(add) - first
        return snap
