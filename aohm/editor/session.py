"""The editing session: the film on the bench, the frame under consideration, the pose on
show and the selected joint (thesis section 4.2 and Appendix B: the message panel shows "film
name, frame number under consideration and total frames in the film").

Qt-free. Views subscribe to :class:`~aohm.editor.events.SessionEvents`; every change a person
makes goes through a command of :mod:`aohm.editor.commands`, which calls the ``_put_*``
methods below — so undo/redo restores exactly what the command changed.

The pose edits of frame mode (ROTATE, TRANSLATE, POSITION, MENU-COM, INIT-FRAME) change the
frame under consideration directly, and an edited frame becomes a key-frame; SAVE-FRAME stores
the pose as a new frame after the last one (or as a chosen frame). When the film has no frames
(after deleting them all) the pose is a free working pose until SAVE-FRAME stores it.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path


from aohm.editor.events import SessionEvents
from aohm.editor.files import save_film_as
from aohm.errors import AohmError
from aohm.interp import live
from aohm.io.figure import default_skeleton
from aohm.kinematics.fk import Posed, forward_pose
from aohm.model.film import Film
from aohm.model.pose import Pose
from aohm.model.skeleton import Skeleton

_revisions = itertools.count(1)


def new_revision() -> int:
    """A fresh identity for a state of the film; 'modified' = the state on show is not the saved one."""
    return next(_revisions)


@dataclass
class Snapshot:
    """Everything a film-level command may replace, so undo can put it back."""

    film: Film | None  # None in a film edit's own steps, which keep a patch instead (FilmEdit)
    current: int | None
    pose: Pose
    path: Path | None
    name: str
    saved_revision: int | None


class Session:
    def __init__(self, film: Film | None = None, path=None, name: str | None = None, skeleton: Skeleton | None = None):
        if film is None:
            if skeleton is None:
                skeleton = default_skeleton()
            film = Film.single(skeleton)
        self.events = SessionEvents()
        self.film = film
        self.path = Path(path) if path is not None else None
        self.name = name or (self.path.name if self.path else "untitled")
        self.current: int | None = 1 if len(film) else None
        self.pose = film.load_frame(1) if len(film) else Pose.initial(film.skeleton)
        self.selected: int | None = None
        #: every selected joint, the active one (``selected``, whose handles the views show)
        #: among them: Shift-click and box select add to it; key, copy, mirror and turn take it all
        self.selection: list[int] = []
        #: "Key changed joints": a pose edit of an inbetween keys only the joints it changes
        #: (off: the frame becomes a whole key, SAVE-FRAME's way)
        self.key_changed_only = False
        #: True while a gesture (a joint drag, a slider or curve drag) is under way: its pose
        #: edits show the key at once and the inbetweens they reach follow when it ends
        #: (:meth:`settle`), so the drag keeps pace with the mouse
        self.gesture_open = False
        self._posed_cache: tuple[Pose, Posed] | None = None
        self.revision = new_revision()
        self.saved_revision: int | None = self.revision if self.path else None
        if self.path is None and name is None:
            self.saved_revision = self.revision  # a new, untouched film has nothing to lose

    # --- what the views read ------------------------------------------------------------------
    @property
    def skeleton(self) -> Skeleton:
        return self.film.skeleton

    @property
    def modified(self) -> bool:
        return self.revision != self.saved_revision

    def posed(self):
        """World placement of the pose (cached until the pose changes)."""
        pose = self.pose
        if self._posed_cache is None or self._posed_cache[0] is not pose:
            self._posed_cache = (pose, forward_pose(self.skeleton, pose))
        return self._posed_cache[1]

    def joint_info(self, joint) -> dict:
        """INFO → JOINT-PARAMETERS (Appendix B, Fig. B.14): coordinates and degrees of freedom."""
        sk = self.skeleton
        j = self._joint(joint)
        posed = self.posed()
        return {
            "name": sk.names[j],
            "display_name": sk.display_names[j],
            "motions": list(sk.motions[j]),
            "position": [float(x) for x in posed.positions[j]],
            "state": [float(x) for x in self.pose.angles[j]],
            "free": [bool(x) for x in sk.free[j]],
            "limits": limit_text(sk, j),
        }

    def status(self) -> dict:
        """The message panel's items: film name, frame under consideration, total frames."""
        return {
            "name": self.name,
            "current": self.current,
            "frames": len(self.film),
            "keys": int(self.film.keys.sum()),
            "fps": self.film.fps,
            "modified": self.modified,
            "is_key": self.film.is_key(self.current) if self.current else False,
            # the joints keyed on their own at this frame, and whether it is kept as saved
            "own_keys": [self.skeleton.names[j] for j in self.film.joint_keys[self.current - 1].nonzero()[0]]
            if self.current
            else [],
            "baked": bool(self.film.baked[self.current - 1]) if self.current else False,
        }

    # --- the inbetweens follow the keys -------------------------------------------------------
    def begin_gesture(self) -> None:
        """A drag begins: its key edits evaluate their inbetweens when it ends."""
        self.gesture_open = True

    def settle(self) -> None:
        """End of a gesture (and before anything reads other frames): evaluate what the key
        edits reached, and tell the views."""
        self.gesture_open = False
        if live.settle(self.film) is not None:
            if self.current is not None and not self.film.keys[self.current - 1]:
                self.pose = self.film.load_frame(self.current)
                self.events.pose.emit(self.pose)
            self.events.film.emit(self.film)

    # --- navigation and selection (not edits: they do not enter the undo history) --------------
    def go_to(self, number: int) -> None:
        """LOAD-FRAME: frame ``number`` becomes the frame under consideration."""
        if self.film.stale is not None:
            self.settle()
        pose = self.film.load_frame(number)  # FrameNumberError for a bad number, nothing changes
        self.current = int(number)
        self.pose = pose
        self.events.frame.emit(self.current)
        self.events.pose.emit(self.pose)

    def step(self, delta: int, wrap: bool = False) -> None:
        n = len(self.film)
        if not n:
            return
        cur = self.current or 1
        target = cur + delta
        target = (target - 1) % n + 1 if wrap else min(max(target, 1), n)
        if target != self.current:
            self.go_to(target)

    def select(self, joint) -> None:
        """Select one joint (None: nothing); the others leave the selection."""
        j = None if joint is None else self._joint(joint)
        if j != self.selected or self.selection != ([] if j is None else [j]):
            self.selected = j
            self.selection = [] if j is None else [j]
            self.events.selection.emit(j)

    def select_many(self, joints, active=None) -> None:
        """Select ``joints`` (in that order); ``active`` (one of them, default the last) is the
        one the panel edits and the views put handles on."""
        js = list(dict.fromkeys(self._joint(j) for j in joints))
        a = None if not js else (self._joint(active) if active is not None else js[-1])
        if a is not None and a not in js:
            js.append(a)
        if js != self.selection or a != self.selected:
            self.selection, self.selected = js, a
            self.events.selection.emit(a)

    def toggle_selected(self, joint) -> None:
        """Shift-click: the joint joins the selection (and becomes the active one), or leaves it."""
        j = self._joint(joint)
        if j in self.selection:
            rest = [k for k in self.selection if k != j]
            self.select_many(rest, rest[-1] if rest else None)
        else:
            self.select_many([*self.selection, j], j)

    def say(self, text: str, level: str = "info") -> None:
        self.events.message.emit(text, level)

    # --- files -------------------------------------------------------------------------------
    def mark_saved(self) -> None:
        """The state on show is the one to keep: nothing unsaved (after a save, or when
        quitting loses nothing, as after a --screenshot)."""
        was = self.modified
        self.saved_revision = self.revision
        if was:
            self.events.modified.emit(False)

    def save(self, path=None, progress=None) -> list[str]:
        """SAVE-FILM: write the film atomically (the old file stays whole if anything fails).

        Returns what the format dropped (BVH has no joint limits, ...), for the message.
        """
        self.settle()  # a file holds the frames its keys give
        target = Path(path) if path is not None else self.path
        if target is None:
            raise AohmError("the film has no file yet: choose a name to save it as")
        dropped = save_film_as(self.film, target, progress=progress)
        if target.suffix.lower() == ".film":  # only the lossless format becomes the film's file
            self.path = target
            self.name = target.name
            self.saved_revision = self.revision
            self.events.path.emit(self.path)
            self.events.modified.emit(self.modified)
        return dropped

    # --- used by commands only ----------------------------------------------------------------
    def _joint(self, joint) -> int:
        if isinstance(joint, str):
            return self.skeleton.joint_index(joint)
        j = int(joint)
        if not 0 <= j < len(self.skeleton):
            raise AohmError(f"joint number {j} does not exist (the figure has {len(self.skeleton)} joints)")
        return j

    def _set_revision(self, revision: int) -> None:
        was = self.modified
        self.revision = revision
        if self.modified != was:
            self.events.modified.emit(self.modified)

    def _put_pose(
        self,
        frame: int | None,
        pose: Pose,
        key: bool | None,
        revision: int,
        joints=None,
        rows: tuple[int, Film] | None = None,
    ) -> tuple[int, Film] | None:
        """Show ``pose`` at ``frame`` (None: the free working pose) and store it there: as a
        whole key (``key`` True), keeping the frame's key marks (None), or keying only
        ``joints``; the inbetweens its keys reach follow at once (``aohm.interp.live``).

        Returns (start, frames) — the frames the edit may change, as they were — for the undo
        step; ``rows`` given (an undo) puts those frames back as they were, to the bit, instead
        of evaluating them again."""
        before = None
        if frame is not None and rows is not None:
            self.film.put_rows(*rows)
            # those frames are the settled state before the edit, to the bit: nothing is stale
            self.film.stale = None
            self.gesture_open = False
        elif frame is not None:
            i = frame - 1
            old = self.film.take([i])
            if joints is not None and not self.film.keys[i]:
                self.film.key_joints(frame, joints, pose)
            else:
                self.film.save_frame(pose, frame, key=self.film.is_key(frame) if key is None else key)
            if self.film.pins:
                # the frame holds its pins at once, a drag's every step included: the pinned
                # feet stay on the floor while the body moves (aohm.interp.pins)
                from aohm.interp import pins

                pins.hold(self.film, [i], keys=bool(self.film.keys[i]))
                pose = self.film.load_frame(frame)
            span = live.reach(self.film)
            assert span is not None  # the frame just saved is marked stale
            a, b = span
            before = (a, self.film.take(slice(a, b)))
            before[1].put_rows(i - a, old)
            if not self.gesture_open:
                # the joints the edit changed: an arm's stage 1 alone when stage 2 cannot see it
                changed = self.film.load_frame(frame).changed_joints(old.load_frame(1))
                live.settle(self.film, changed, old)
        moved = frame != self.current
        self.current = frame
        self.pose = pose.copy()
        self._set_revision(revision)
        if moved:
            self.events.frame.emit(self.current)
        else:
            self.events.film.emit(self.film)  # the key marks and the inbetweens changed
        self.events.pose.emit(self.pose)
        return before

    def _snapshot(self, copy_film: bool = True) -> Snapshot:
        """The state a film edit may replace; ``copy_film=False`` takes the live film itself
        (for a command that reads it and edits its own copy)."""
        return Snapshot(
            self.film.copy() if copy_film else self.film,
            self.current,
            self.pose.copy(),
            self.path,
            self.name,
            self.saved_revision,
        )

    def _put_snapshot(self, snap: Snapshot, revision: int, whole_film: bool = False, film: Film | None = None) -> None:
        """Put back a film state: ``film`` when given (a film no one else holds, taken as it
        is), else a copy of the snapshot's. Only a command that replaces the whole film (open,
        import, new film) also puts back the file, the name and which state is the saved one;
        any other film edit keeps them, so undo after 'save as' still saves to the new file."""
        if film is None:
            assert snap.film is not None  # a snapshot without its film comes with the film it stands for
            film = snap.film.copy()
        skeleton_changed = film.skeleton is not self.film.skeleton
        self.film = film
        self.current = snap.current
        self.pose = snap.pose.copy()
        path_changed = False
        if whole_film:
            path_changed = snap.path != self.path
            self.path, self.name = snap.path, snap.name
            self.saved_revision = snap.saved_revision
        if skeleton_changed:
            self.selected = None
            self.selection = []
        self.revision = revision
        self.events.film.emit(self.film)
        if skeleton_changed:
            self.events.selection.emit(None)
        if path_changed:
            self.events.path.emit(self.path)
        self.events.modified.emit(self.modified)
        self.events.frame.emit(self.current)
        self.events.pose.emit(self.pose)


def count_of(n: int, noun: str) -> str:
    """'1 frame', '5 frames', '1 key-frame' (the message bar never says '1 frames')."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def limit_text(skeleton: Skeleton, j: int) -> str:
    """The joint's limits in words, as the thesis's refusal messages quote them."""
    lim = skeleton.limits[j]
    parts = [f"{n} {r}" for n, r in zip(("θ", "φ", "ψ"), lim.ranges) if r is not None]
    if lim.polygon is not None:
        parts.append(str(lim.polygon))
    return "; ".join(parts) or "none"
