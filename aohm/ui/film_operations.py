"""The window's FILM-mode edits (Appendix B, Fig. B.11): INIT-FILM, INTER-POL, the frame
rate, WALK, and the capture edits Reduce keys and Spread last edit. Each is a
command of :mod:`aohm.editor` pushed as one undo step; this module asks and says."""

from __future__ import annotations

from aohm.editor import commands as C
from aohm.editor.capture_edits import ReduceKeys, SpreadEdit
from aohm.editor.flight_edits import Fly, SetFlight, gap_at
from aohm.editor.session import count_of
from aohm.errors import AohmError
from aohm.interp import MODES
from aohm.io.figure import default_skeleton
from aohm.ui import dialogs


class FilmOperations:
    def __init__(self, window):
        self.window = window

    @property
    def session(self):
        return self.window.session

    def init_film(self):
        """INIT-FILM: a new film standing at the origin. On a film of another figure than the
        default (an imported capture) it asks which figure the new film is on — it began on
        the capture's figure, where its file put it, with no choice."""
        w, s = self.window, self.session
        choice = "this"
        if s.film.figure != "default":
            choice = dialogs.ask_figure(w, f"this film's figure ({count_of(len(s.skeleton), 'joint')}, {s.name})")
            if choice is None:
                return None
        if not w.files.may_discard():
            return None
        if choice == "default":
            cmd = w.push(lambda: C.InitFilm(s, default_skeleton(), "default"))
        else:
            cmd = w.push(lambda: C.InitFilm(s))
        if cmd is not None:
            w._guard(w.canvas.frame_figure)
        return cmd

    def interpolate(self):
        w = self.window
        answer = dialogs.ask_interpolation(w, list(MODES))
        sel = w.timeline.selection
        if answer and sel is not None and sel[1] > sel[0]:
            cmd = w.push(lambda: C.InterpolateRange(self.session, answer[0], answer[1], *sel), quiet=True)
        elif answer:
            cmd = w.push(lambda: C.Interpolate(self.session, answer[0], answer[1]), quiet=True)
        if answer:
            if cmd is not None:
                w.timeline.strip.set_flagged(cmd.flagged_frames)
                extra = cmd.summary()
                w.say(
                    f"{count_of(len(self.session.film), 'frame')} after interpolation"
                    + (f" — {extra}" if extra else ""),
                    "warning" if extra else "info",
                )

    def bake(self):
        """Film → Bake: every frame a key (one undo step)."""
        cmd = self.window.push(lambda: C.Bake(self.session), quiet=True)
        if cmd is not None:
            self.window.say(f"{count_of(len(self.session.film), 'frame')}, every one a key-frame")
        return cmd

    def toggle_flight(self):
        """Film → Gap in the air: the gap at this frame in the air (ballistic) or on the ground."""
        w, s = self.window, self.session
        try:
            on = not bool(s.film.flight[gap_at(s.film, s.current or 1)])
        except AohmError as e:  # not in a gap: said, nothing changed
            w.say(str(e), "warning")
            return None
        cmd = w.push(lambda: SetFlight(s, s.current or 1, on), quiet=True)
        if cmd is not None:
            w.say(
                f"the gap at frame {s.current} is {'in the air: the body follows gravity' if on else 'on the ground'}"
            )
        return cmd

    def fly(self, keep_keys: bool = False):
        """Film → FLY: the film's flights follow gravity (one undo step)."""
        cmd = self.window.push(lambda: Fly(self.session, keep_keys), quiet=True)
        if cmd is not None:
            self.window.say(cmd.summary())
        return cmd

    def key_selected_joint(self):
        """Frame → Key selected joints: the selected joints (Shift-click, box select) keyed
        together at this frame, each on its own timing; one undo step."""
        w, s = self.window, self.session
        if s.selected is None or s.current is None:
            w.say("select a joint (click it in a view) to key it on its own", "warning")
            return None
        joints = s.selection or [s.selected]
        return w.push(lambda: C.KeyJoints(s, s.current, joints))

    def reduce_keys(self, tolerance: float | None = None):
        """Film → Reduce keys: the fewest key-frames from which the default
        inbetweens stay within the tolerance of every frame; one undo step."""
        w = self.window
        tol = tolerance or dialogs.ask_float(w, "Reduce keys", "largest error of any joint (cm):", 1.0, 0.01, 100.0, 2)
        if not tol:
            return None
        cmd = w.push(lambda: ReduceKeys(self.session, tol), quiet=True)
        if cmd is not None:
            w.say(cmd.summary())
        return cmd

    def spread_edit(self, falloff: int | None = None):
        """Film → Spread last edit: the last pose edit of a frame as a layer over the timeline's
        selection (or the whole film), blended in and out over frames either side."""
        w = self.window
        edit = None
        if w.undo_stack.index() > 0:
            edit = getattr(w.undo_stack.command(w.undo_stack.index() - 1), "command", None)
        if not isinstance(edit, C.PoseEdit) or edit.frame is None:
            return w.say("spread last edit: edit a frame's pose first (the last step is not a pose edit)", "error")
        sel = w.timeline.selection or (1, len(self.session.film))
        if falloff is None:
            falloff = dialogs.ask_int(
                w,
                "Spread last edit",
                f"over frames {sel[0]}-{sel[1]}; blend in and out over this many frames either side:",
                10,
                0,
                100000,
            )
            if falloff is None:
                return None
        cmd = w.push(lambda: SpreadEdit(self.session, edit, sel[0], sel[1], falloff))
        return cmd

    def ask_frame_rate(self):
        fps = dialogs.ask_float(self.window, "Frame rate", "frames per second:", self.session.film.fps, 0.1, 1000.0, 2)
        if fps:
            self.window.push(lambda: C.SetFrameRate(self.session, fps))

    def walk(self):
        """WALK: plan the walk, then ask where it goes (a new film, after the last frame or at
        the current frame); appended or inserted, it starts from the pose it follows."""
        w = self.window
        params = dialogs.ask_walk(w)
        if not params:
            return
        where = dialogs.ask_destination(w, "WALK", "the walk's frames")
        if where is None or (where == "new" and not w.files.may_discard()):
            return
        self.place_walk(where, **params)

    def place_walk(self, where: str, **params):
        w = self.window
        cmd = w.push(lambda: C.walk_step(self.session, where, **params))  # the plan is the editor's
        if cmd is not None:
            w._guard(w.canvas.frame_film)
        return cmd
