"""Every edit as a command with do()/undo() and a label (docs/design.md section 2; glue's
core/command.py pattern). The UI wraps them in QUndoCommands; scripts and tests use
:class:`History` directly.

A command computes its result when it is made: a refused edit (a joint limit, an unreachable
goal, a bad frame number) raises its typed error there, before anything changes — the pose and
the film stay as they were and the error's message is the one to show (thesis section 2.3).

Gestures: commands made with the same ``gesture`` token (one slider drag, one joint drag) merge
into one undo step that goes from the state before the gesture to the state after it.
"""

from __future__ import annotations

import dataclasses
import itertools
from pathlib import Path

import numpy as np

from aohm.editor.dof_limits import stop_at_limit as stop
from aohm.editor.files import open_film
from aohm.editor.film_patch import FilmPatch
from aohm.editor.session import Session, Snapshot, count_of, new_revision
from aohm.errors import AohmError, Unreachable
from aohm.interp import DEFAULT_MODE, live
from aohm.interp.check import check_film
from aohm.interp.check import summary as check_summary
from aohm.interp.timing import check_memory, current_counts, gap_counts
from aohm.io.bounds import FPS_RANGE, fps_ok
from aohm.policy import MAX_ANGLE
from aohm.kinematics.fk import forward_pose
from aohm.kinematics.support import ground
from aohm.kinematics.free_limb import free_swivel_circle
from aohm.kinematics.positioning import position_joint
from aohm.kinematics.reach import limb_of, swivel_circle
from aohm.model.film import Film
from aohm.model.limits import DOF_NAMES
from aohm.model.pose import Pose, check_state
from aohm.model.skeleton import body_hub
from aohm.motion import apply_command
from aohm.motion.operations import check_place
from aohm.motion.walk import walk

DOF_WORDS = {"theta": 0, "θ": 0, "phi": 1, "φ": 1, "psi": 2, "ψ": 2, 0: 0, 1: 1, 2: 2}

_gestures = itertools.count(1)


def new_gesture(kind: str = "gesture") -> tuple[str, int]:
    """A token no other gesture has: every slider drag and joint drag takes a fresh one, so
    its commands merge with each other and never with the previous gesture's."""
    return (kind, next(_gestures))


class Command:
    label = "edit"
    gesture = None   # equal, non-None tokens on consecutive commands of one kind merge
    notes = ()       # things to tell the animator beside the label

    def do(self) -> None:
        raise NotImplementedError

    def undo(self) -> None:
        raise NotImplementedError

    def merge(self, later: "Command") -> bool:
        """Absorb ``later`` (already done) into this step; True if merged."""
        return False

    def is_noop(self) -> bool:
        """Does this step (after merging a gesture) change nothing? Then it is dropped."""
        return False


def merge_steps(earlier: Command, later: Command) -> bool | None:
    """The one merge of a gesture's steps, behind every undo stack (:class:`History` here, the
    window's QUndoStack in ``aohm.ui.undo``): ``later`` (already done) is absorbed into
    ``earlier``. None: they do not merge (``later`` is a step of its own); True: merged; False:
    merged into a step that changes nothing (a drag back where it began), already undone, so
    the stack drops it and the film is not 'modified'."""
    if not earlier.merge(later):
        return None
    if earlier.is_noop():
        earlier.undo()      # (puts back the revision)
        return False
    return True


# --- pose edits: the frame under consideration ------------------------------------------------
class PoseEdit(Command):
    """Replace the pose of the frame under consideration (which becomes a key-frame)."""

    def __init__(self, session: Session, after: Pose, label: str, gesture=None):
        self.session = session
        self.frame = session.current
        self.before = session.pose.copy()
        self.before_key = session.film.is_key(self.frame) if self.frame else None
        if after.shifts is None and self.before.shifts is not None:
            # kinematics turns joints and moves the body; how a capture's joints slide stays
            after = Pose(after.root, after.angles, self.before.shifts.copy())
        self.after = after
        #: "Key changed joints" (or a frame that already holds joints' own keys): on a frame
        #: that is not a whole key, only the joints this edit changes get keys of their own
        #: (the root's move keys the root joint); None: the frame becomes a whole key
        #: (SAVE-FRAME's way, the thesis's)
        self.joints = None
        if self.frame is not None and not self.before_key and (
                session.key_changed_only or session.film.joint_keys[self.frame - 1].any()):
            # a frame that holds joints' own keys stays one: the edit keys what it changes
            self.joints = after.changed_joints(self.before)
        self.label = label
        self.gesture = gesture
        self.before_revision = session.revision
        self.after_revision = new_revision()
        self.notes: list[str] = []
        self._rows = None        # the frames the edit changed, as they were (set by the first do)

    def do(self) -> None:
        rows = self.session._put_pose(self.frame, self.after, True if self.frame else None, self.after_revision,
                                      joints=self.joints)
        if self._rows is None:
            self._rows = rows

    def undo(self) -> None:
        self.session._put_pose(self.frame, self.before, self.before_key, self.before_revision, rows=self._rows)

    def merge(self, later: Command) -> bool:
        if (self.gesture is None or type(later) is not type(self) or later.gesture != self.gesture
                or later.frame != self.frame or getattr(later, "merge_part", None) != getattr(self, "merge_part", None)):
            return False
        self.after = later.after
        self.after_revision = later.after_revision
        if self.joints is not None:
            self.joints = later.after.changed_joints(self.before)
        self.label = later.label
        self.notes = later.notes
        return True

    def is_noop(self) -> bool:
        return self.after == self.before and (self.frame is None or self.before_key)


class RotateJoint(PoseEdit):
    """ROTATE (Appendix B, Fig. B.6): set one degree of freedom θ, φ or ψ of one joint."""

    def __init__(self, session: Session, joint, dof, value: float, gesture=None, stop_at_limit: bool = False):
        """``stop_at_limit`` (the panel's sliders and boxes): a value outside the limits stops
        at the nearest allowed one along this degree of freedom, the other two held, with a
        note saying so and what is allowed there (``stopped`` holds the details); without it
        the edit is refused (menu commands, scripts)."""
        sk = session.skeleton
        j = session._joint(joint)
        if dof not in DOF_WORDS:
            raise AohmError(f"unknown degree of freedom {dof!r}: expected θ, φ or ψ")
        k = DOF_WORDS[dof]
        value = float(value)
        if not abs(value) <= MAX_ANGLE:  # NaN too; a bigger angle overflows interpolation's sums
            raise AohmError(f"{sk.names[j]}: {DOF_NAMES[k]} = {value:g}° is not a number within ±{MAX_ANGLE:g}°")
        pose = session.pose.copy()
        state = pose.angles[j].copy()
        self.stopped = None
        if stop_at_limit and sk.free[j, k]:
            self.stopped = stop(sk, j, state, k, value)
            if self.stopped is not None:
                value = self.stopped.value
        state[k] = value
        check_state(sk, j, state)  # LimitViolation: refused, nothing changed
        if not sk.free[j, k]:  # within check_state's tolerance of the fixed value: that value
            state[k] = sk.rest_state[j, k]
        pose.angles[j] = state
        if getattr(session, "keep_support", False):
            # posing keeps the body on what held it up: a bent knee brings the body down, not the foot under
            pose = ground(sk, session.pose, pose)
        self.joint, self.dof = j, k
        self.merge_part = (j, k)
        super().__init__(session, pose, f"rotate {sk.names[j]} {DOF_NAMES[k]} to {value:.4g}°", gesture)
        if self.stopped is not None:
            self.notes.append(self.stopped.message)


class TranslateBody(PoseEdit):
    """TRANSLATE (Fig. B.7): move the whole body by (x, y, z) cm, or to ``to``."""

    def __init__(self, session: Session, by=None, to=None, gesture=None):
        if (by is None) == (to is None):
            raise AohmError("translate: give either a displacement or a target position")
        pose = session.pose.copy()
        vec = np.asarray(by if by is not None else to, float).reshape(3)
        if not np.isfinite(vec).all():
            raise AohmError("translate: the coordinates must be numbers")
        with np.errstate(over="ignore", invalid="ignore"):
            root = pose.root + vec if by is not None else vec.copy()
        pose.root = check_place(root, "translate: the body (root)")  # an overflow is refused
        self.merge_part = "root"
        x, y, z = pose.root
        super().__init__(session, pose, f"translate the body to ({x:.4g}, {y:.4g}, {z:.4g})", gesture)


class InitFrame(PoseEdit):
    """INIT-FRAME: the standard initial orientation."""

    def __init__(self, session: Session):
        super().__init__(session, Pose.initial(session.skeleton), "initial orientation")


class PositionJoint(PoseEdit):
    """POSITION: put a joint at a 3-D goal; the reach solver finds the angles (thesis 3.2.1)."""

    def __init__(self, session: Session, joint, goal, swivel="closest", best_effort: bool = False,
                 keep=(), gesture=None, show_swivel: bool = False, quick: bool = False):
        """``show_swivel``: also work out the elbow/knee circle of a hand or foot at the goal
        (thesis Figs. 3.8–3.11) in ``circle``, for a drag to draw; None for other joints or
        an unreachable goal. ``quick``: a drag's live preview (see ``position_joint``).
        The label names where the joint ends up (the goal when it is reached)."""
        sk = session.skeleton
        j = session._joint(joint)
        goal = check_place(np.asarray(goal, float).reshape(3), f"the goal of {sk.names[j]}")
        result = position_joint(sk, session.pose, sk.names[j], goal, swivel=swivel,
                                best_effort=best_effort, keep=keep, quick=quick and best_effort)
        self.result = result
        self.goal = goal
        self.joint = j
        self.circle = None
        if show_swivel and limb_of(sk, sk.names[j]) is not None:
            try:
                self.circle = swivel_circle(sk, result.pose, sk.names[j], goal)
            except AohmError:
                pass  # an unreachable goal has no circle; the message says why
        elif show_swivel:  # an imported capture's free limb: its circle, all of it feasible

            self.circle = free_swivel_circle(sk, result.pose, j)
        if result.status != "reached" and not best_effort:
            raise Unreachable(f"{sk.names[j]}: {result.reason or 'the goal cannot be reached'}", result.distance)
        self.merge_part = j
        at = goal if result.status == "reached" else np.asarray(result.achieved, float)
        super().__init__(session, result.pose, f"position {sk.names[j]} at "
                                               f"({at[0]:.4g}, {at[1]:.4g}, {at[2]:.4g})", gesture)
        if result.status != "reached":
            self.notes.append(f"{sk.names[j]}: {result.reason}; it stops at the nearest reachable point, "
                              f"{result.distance:.3g} cm from the goal")


class ApplyMenuCommand(PoseEdit):
    """MENU-COM → DO-COM: apply a named menu command to the pose (thesis section 3.3)."""

    def __init__(self, session: Session, name: str, library):
        command = library.get(name)
        result = apply_command(session.skeleton, session.pose, command, library)
        refused = [str(r) for r in result.refused]
        if refused and result.pose == session.pose:  # nothing could be done: a refusal, not an edit
            raise AohmError(f"{command.name} refused: " + "; ".join(refused))
        self.name = command.name
        super().__init__(session, result.pose, f"menu command {command.name}")
        self.notes.extend(f"{command.name}: {r}" for r in refused)


# --- film edits --------------------------------------------------------------------------------
class FilmEdit(Command):
    """An edit of the film as a whole; undo puts back the film, frame and pose before it.

    The step keeps only the frames the edit changed (``FilmPatch``), not the film before and
    after it: a long film's history stays small. A film that changed more than its frames
    (another figure, frame rate or figure mode), or a whole film replaced, is kept whole."""

    whole_film = False   # True: replaces the film, with its file and saved state (open, import, new)

    def __init__(self, session: Session, label: str):
        self.session = session
        self.label = label
        session.settle()                  # a gesture's key edits are evaluated before a film edit
        before = session._snapshot(copy_film=False)   # _make edits its own copy, not this film
        self.before_revision = session.revision
        self.after_revision = new_revision()
        after = self._make(session._snapshot())  # errors here: nothing has changed
        self.patch = None if self.whole_film else FilmPatch.between(before.film, after.film)
        if self.patch is not None:
            # the inbetweens follow the keys the edit changed: the frames it marked, or the run
            # of frames it changed when it built a new film without marks
            if after.film.stale is None and (len(self.patch.before) or len(self.patch.after)):
                after.film.mark(self.patch.start, self.patch.start + len(self.patch.after))
            if live.settle(after.film) is not None:
                self.patch = FilmPatch.between(before.film, after.film)
                if after.current:
                    after.pose = after.film.load_frame(min(after.current, len(after.film)))
        self._made = None
        if self.patch is None:
            before = dataclasses.replace(before, film=before.film.copy())  # the live film changes later
        else:
            self._made = after.film    # the first do() hands it to the session; then only the patch stays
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
        self.session._put_snapshot(self.before, self.before_revision, self.whole_film,
                                   film=self.patch.backward(self.session.film))


def _frame_and_pose(film: Film, number: int | None, fallback: Pose):
    if not len(film):
        return None, fallback
    n = min(max(number or 1, 1), len(film))
    return n, film.load_frame(n)


class SaveFrame(FilmEdit):
    """SAVE-FRAME: store the pose as a new frame after the last one, or as frame ``number``."""

    def __init__(self, session: Session, number: int | None = None, key: bool = True):
        self.number, self.key = number, key
        where = f"frame {number}" if number else f"frame {len(session.film) + 1}"
        super().__init__(session, f"save frame as {where}")

    def _make(self, snap):
        n = snap.film.save_frame(snap.pose, self.number, self.key)
        snap.current = n
        return snap


class InsertFrame(FilmEdit):
    """INSERT: the pose becomes frame ``number``; later frames move up by one."""

    def __init__(self, session: Session, number: int, key: bool = True):
        self.number, self.key = number, key
        super().__init__(session, f"insert frame {number}")

    def _make(self, snap):
        snap.current = snap.film.insert_frame(snap.pose, self.number, self.key)
        return snap


class CopyFrame(FilmEdit):
    """COPY: frame ``target`` becomes a copy of frame ``source``."""

    def __init__(self, session: Session, source: int, target: int):
        self.source, self.target = source, target
        super().__init__(session, f"copy frame {source} to {target}")

    def _make(self, snap):
        snap.film.copy_frame(self.source, self.target)
        snap.current, snap.pose = self.target, snap.film.load_frame(self.target)
        return snap


class DeleteFrames(FilmEdit):
    """DELETE: remove frames ``first`` to ``last``."""

    def __init__(self, session: Session, first: int, last: int | None = None):
        self.first, self.last = first, last
        what = f"frames {first} to {last}" if last is not None and last != first else f"frame {first}"
        super().__init__(session, f"delete {what}")

    def _make(self, snap):
        snap.film.delete_frames(self.first, self.last)
        snap.current, snap.pose = _frame_and_pose(snap.film, self.first, snap.pose)
        return snap


class SetKey(FilmEdit):
    """Mark frame ``number`` as a key-frame or as an inbetween."""

    def __init__(self, session: Session, number: int, key: bool = True):
        self.number, self.key = number, key
        super().__init__(session, f"{'mark' if key else 'unmark'} frame {number} as key-frame")

    def _make(self, snap):
        snap.film.set_key(self.number, self.key)
        return snap


class Interpolate(FilmEdit):
    """INTER-POL: ``inbetweens`` frames between consecutive key-frames (thesis section 3.2.2)."""

    def __init__(self, session: Session, inbetweens: int | None, mode: str = DEFAULT_MODE):
        """``inbetweens`` None keeps the present number of frames between the keys."""
        if inbetweens is not None and (isinstance(inbetweens, bool) or int(inbetweens) != inbetweens
                                       or inbetweens < 0):
            raise AohmError(f"inbetweens must be a whole number ≥ 0, not {inbetweens!r}")
        self.inbetweens, self.mode = (None if inbetweens is None else int(inbetweens)), mode
        self.report = None
        self.check = None       # the motion lint of the result (aohm.interp.check), as ``aohm check``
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
        film.stale = []           # evaluated whole: nothing for the edit's settle to do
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
            parts.append(lines[0] if self.check.clean else
                         f"check: {len(lines)} flag{'s' if len(lines) != 1 else ''} — " + "; ".join(lines[:2]))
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


class KeyJoints(FilmEdit):
    """Key only some joints at frame ``number``, as they are now (or take their keys away with
    ``remove``): they follow their own keys, the others theirs."""

    def __init__(self, session: Session, number: int, joints, remove: bool = False):
        film = session.film
        film.load_frame(number)                 # FrameNumberError first
        self.number, self.joints, self.remove = int(number), [session._joint(j) for j in joints], remove
        if not remove and film.keys[number - 1]:
            raise AohmError(f"frame {number} is a whole key already: every joint is keyed there")
        names = ", ".join(session.skeleton.names[j] for j in self.joints)
        super().__init__(session, f"{'unkey' if remove else 'key'} {names} at frame {number}")

    def _make(self, snap):
        if self.remove:
            snap.film.unkey(self.number, self.joints)
        else:
            snap.film.key_joints(self.number, self.joints)
        return snap


class SetFrameRate(FilmEdit):
    """The film's frames per second (playback, export, BVH Frame Time)."""

    def __init__(self, session: Session, fps: float):
        fps = float(fps)
        if not fps_ok(fps):   # what the film's readers take (aohm.io.bounds)
            raise AohmError(f"the frame rate must be {FPS_RANGE}, not {fps:g}")
        self.fps = fps
        super().__init__(session, f"frame rate {fps:g} fps")

    def _make(self, snap):
        snap.film.fps = self.fps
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

    def __init__(self, session: Session, film: Film, label: str, path=None, name: str | None = None,
                 clean: bool = False):
        self.film, self.path, self.clean = film, path, clean
        self.name = name or (str(getattr(path, "name", path)) if path else "untitled")
        super().__init__(session, label)

    def _make(self, snap):
        film = self.film
        n, pose = _frame_and_pose(film, 1, Pose.initial(film.skeleton))
        return Snapshot(film, n, pose, Path(self.path) if self.path else None, self.name,
                        self.after_revision if self.clean else None)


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

    def __init__(self, session: Session, steps: int = 4, step_length: float = 60.0, step_height: float = 10.0,
                 cadence: float = 100.0):
        film = walk(session.skeleton, steps=steps, step_length=step_length, step_height=step_height,
                    cadence=cadence, fps=session.film.fps, figure=session.film.figure)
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
        made, self.report = live.interpolate(part, self.inbetweens, self.mode)
        check = check_film(made)
        for g in check.gaps:            # frame numbers in the whole film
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
        snap.film = out
        snap.current, snap.pose = _frame_and_pose(out, a, snap.pose)
        return snap


class CopyFrames(FilmEdit):
    """COPY of a selected range: copies of frames ``first`` to ``last`` (keys stay keys) are
    inserted so that the first copy becomes frame ``to``."""

    def __init__(self, session: Session, first: int, last: int, to: int):
        self.first, self.last, self.to = int(min(first, last)), int(max(first, last)), int(to)
        n = len(session.film)
        if not (1 <= self.first <= self.last <= n) or not 1 <= self.to <= n + 1:
            raise AohmError(f"copy frames {self.first}–{self.last} to {self.to}: the film has frames 1 to {n}")
        super().__init__(session, f"copy frames {self.first}–{self.last} to {self.to}")

    def _make(self, snap):
        f = snap.film
        sl, at = slice(self.first - 1, self.last), self.to - 1
        snap.film = f.joined(f.take(slice(0, at)), f.take(sl), f.take(slice(at, None)))
        # the copies keep their own inbetweens; the gaps where they meet the film follow
        snap.film.mark(at, at, unbake=False)
        snap.film.mark(at + self.last - self.first + 1, at + self.last - self.first + 1, unbake=False)
        snap.current, snap.pose = _frame_and_pose(snap.film, self.to, snap.pose)
        return snap


PLACES = ("new", "append", "insert")


def same_figure(a, b) -> bool:
    """Can frames of a film on figure ``b`` join a film on figure ``a``? The same joints in
    the same order with the same segments, limit frames and freedoms (so θ φ ψ mean the same)."""
    return a is b or (list(a.names) == list(b.names) and np.array_equal(a.parents, b.parents)
                      and np.allclose(a.offsets, b.offsets) and np.allclose(a.limit_frames, b.limit_frames)
                      and np.array_equal(a.free, b.free))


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
            raise AohmError(f"these frames are on another figure ({len(film.skeleton)} joints) than the film's "
                            f"({len(session.skeleton)}): they can only become a new film")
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
        film.mark(at, at, unbake=False)    # the frames keep their inbetweens; where they meet, the gaps follow
        film.mark(at + len(add) - first, at + len(add) - first, unbake=False)
        snap.film = film
        snap.current, snap.pose = _frame_and_pose(film, at + 1, snap.pose)
        self.added = len(add) - first
        return snap


class RetimeKeys(FilmEdit):
    """Move key-frames in time (the timeline's key drag): the run of consecutive keys ``keys``
    (one or more, with the frames between them) shifts by ``delta`` frames. The gaps on either
    side are re-timed: their inbetweens follow the keys at the new count (and the gaps the keys'
    tangents reach), as every key edit's do.
    Before the first key the lead-in holds its pose (moved later) or is cut (moved earlier);
    after the last key the tail follows it. A key cannot pass its neighbour: the shift stops
    one frame short of it."""

    def __init__(self, session: Session, keys, delta: int):
        film = session.film
        ks = sorted({int(k) for k in keys})
        if not ks or any(not (1 <= k <= len(film)) or not film.is_key(k) for k in ks):
            raise AohmError("drag a key-frame (◆) to retime it")
        all_keys = film.key_numbers
        i0, i1 = all_keys.index(ks[0]), all_keys.index(ks[-1])
        if all_keys[i0:i1 + 1] != ks:
            raise AohmError("the keys to move must be consecutive key-frames")
        self.prev = all_keys[i0 - 1] if i0 > 0 else None
        self.next = all_keys[i1 + 1] if i1 + 1 < len(all_keys) else None
        delta = int(delta)
        delta = max(delta, (self.prev + 1 if self.prev else 1) - ks[0])
        if self.next is not None:
            delta = min(delta, self.next - 1 - ks[-1])
        if delta == 0:
            raise AohmError("the key-frame cannot move there: it would pass its neighbour")
        self.keys, self.delta = ks, delta
        what = f"key-frame {ks[0]}" if len(ks) == 1 else f"key-frames {ks[0]}–{ks[-1]}"
        super().__init__(session, f"move {what} {'later' if delta > 0 else 'earlier'} by "
                                  f"{count_of(abs(delta), 'frame')}")

    @staticmethod
    def _gap(film: Film, a: int, b: int, n: int):
        """n inbetweens between 0-based frames a and b (keys), to be evaluated: until the edit
        settles they hold key a's pose."""
        return film.take([a] * max(n, 0), keys=False)

    def _make(self, snap):
        f, d = snap.film, self.delta
        a, b = self.keys[0] - 1, self.keys[-1] - 1          # 0-based: the moved run
        parts = []
        if self.prev is None:
            parts.append(f.take(slice(0, max(a + min(d, 0), 0))))
            if d > 0:  # the lead-in holds the first key's pose until it comes
                parts.append(f.take([a] * d, keys=False))
        else:
            p = self.prev - 1
            parts.append(f.take(slice(0, p + 1)))
            parts.append(self._gap(f, p, a, a - p - 1 + d))
        parts.append(f.take(slice(a, b + 1)))
        if self.next is None:
            parts.append(f.take(slice(b + 1, None)))
        else:
            q = self.next - 1
            parts.append(self._gap(f, b, q, q - b - 1 - d))
            parts.append(f.take(slice(q, None)))
        film = f.joined(*parts)
        # the retimed gaps follow their keys at the new spacing (and the gaps their tangents reach)
        if self.prev is not None:
            film.mark(self.prev, a + d)
        if self.next is not None:
            film.mark(b + d + 1, self.next - 1)
        snap.film = film
        cur = snap.current
        if cur is not None and self.keys[0] <= cur <= self.keys[-1]:
            cur += d
        snap.current, snap.pose = _frame_and_pose(film, cur, snap.pose)
        return snap


# --- a plain history for scripts and tests (the UI uses QUndoStack) -------------------------------
class History:
    def __init__(self):
        self.done: list[Command] = []
        self.undone: list[Command] = []

    def push(self, command: Command) -> Command:
        command.do()
        self.undone.clear()
        merged = merge_steps(self.done[-1], command) if self.done else None
        if merged is not None:
            step = self.done[-1]
            if merged is False:   # a gesture back where it began leaves no step
                self.done.pop()
            return step
        self.done.append(command)
        return command

    def undo(self) -> Command | None:
        if not self.done:
            return None
        c = self.done.pop()
        c.undo()
        self.undone.append(c)
        return c

    def redo(self) -> Command | None:
        if not self.undone:
            return None
        c = self.undone.pop()
        c.do()
        self.done.append(c)
        return c
