"""The window's side of the view handles and of multi-select: a ring (or R) turns the selected
joints' degree of freedom, an arrow (or G) moves the body, Esc puts a drag back; Shift-click and
box select build the selection. Every drag is one undo step (its commands share a gesture token
and merge, :mod:`aohm.ui.undo`), and the live film settles when it ends, as a joint drag's
does. The turning is :class:`aohm.editor.commands.RotateJoint`'s for one joint (the panel's
sliders' own command: the same stop at the limit, the same message) and
:class:`aohm.editor.selection_edits.TurnJoints`' for several.
"""

from __future__ import annotations

import numpy as np

from aohm.editor import commands as C
from aohm.editor.selection_edits import TurnJoints
from aohm.model.limits import DOF_NAMES


class HandleDrags:
    def __init__(self, window):
        self.window = window
        self.gesture = None
        self.start = None  # the pose when the drag began
        self.last = None  # the drag's last command pushed

    @property
    def session(self):
        return self.window.session

    def connect_canvas(self) -> None:
        c, w = self.window.canvas, self.window
        c.ringDragStarted.connect(lambda j, k: w._guard(self.started))
        c.ringDragged.connect(lambda j, k, deg: w._guard(self.turned, j, k, deg))
        c.ringDragFinished.connect(lambda j, k, deg: w._guard(self.turn_finished, j, k, deg))
        c.bodyDragStarted.connect(lambda: w._guard(self.started))
        c.bodyDragged.connect(lambda xyz: w._guard(self.moved, xyz))
        c.bodyDragFinished.connect(lambda xyz: w._guard(self.move_finished, xyz))
        c.dragCancelled.connect(lambda: w._guard(self.cancelled))
        c.jointShiftClicked.connect(lambda j: w._guard(self.session.toggle_selected, j))
        c.jointsBoxed.connect(lambda js: w._guard(self.boxed, js))

    # --- selection ----------------------------------------------------------------------------
    def boxed(self, joints) -> None:
        """Box select adds the joints in the box to the selection (the last one active)."""
        s = self.session
        if not joints:
            return self.window.say("no joint in the box")
        s.select_many([*s.selection, *joints], s.selected if s.selected is not None else joints[-1])
        self.window.say(f"{len(s.selection)} joints selected: " + ", ".join(s.skeleton.names[j] for j in s.selection))

    def turning(self, joint: int, dof: int) -> list[int]:
        """The joints a turn of ``joint``'s ``dof`` takes: the selection's joints with that
        degree of freedom (the active one first), or the joint alone."""
        s = self.session
        sk = s.skeleton
        many = [j for j in s.selection if sk.free[j, dof]]
        return [joint] + [j for j in many if j != joint] if joint in s.selection else [joint]

    # --- a drag -------------------------------------------------------------------------------
    def started(self) -> None:
        self.gesture = C.new_gesture("handle")
        self.start = self.session.pose.copy()
        self.last = None
        self.session.begin_gesture()

    def turned(self, joint: int, dof: int, degrees: float):
        if self.gesture is None:
            return None
        w, s = self.window, self.session
        joints = self.turning(joint, dof)
        if len(joints) == 1:
            cmd = w.frames.rotate(joint, dof, float(self.start.angles[joint, dof]) + degrees, self.gesture)
        else:
            values = {j: float(self.start.angles[j, dof]) + degrees for j in joints}
            cmd = w.push(lambda: TurnJoints(s, values, dof, gesture=self.gesture, turned=degrees), quiet=True)
        if cmd is not None:
            self.last = cmd
            if not cmd.notes:
                w.message_bar.show_message(self._turn_words(joints, dof, degrees))
        return cmd

    def _turn_words(self, joints, dof: int, degrees: float) -> str:
        s = self.session
        sk = s.skeleton
        head = ", ".join(f"{sk.names[j]} {DOF_NAMES[dof]} {s.pose.angles[j, dof]:.1f}°" for j in joints[:4])
        more = f" and {len(joints) - 4} more" if len(joints) > 4 else ""
        return f"{head}{more} ({degrees:+.1f}°)"

    def moved(self, xyz):
        if self.gesture is None:
            return None
        w, s = self.window, self.session
        to = self.start.root + np.asarray(xyz, float)
        cmd = w.push(lambda: C.TranslateBody(s, to=[float(v) for v in to], gesture=self.gesture), quiet=True)
        if cmd is not None:
            self.last = cmd
            x, y, z = s.pose.root
            w.message_bar.show_message(f"body at ({x:.1f}, {y:.1f}, {z:.1f}) cm")
        return cmd

    def turn_finished(self, joint: int, dof: int, degrees: float) -> None:
        if self.gesture is None:
            return
        if degrees and self.last is None:
            self.turned(joint, dof, degrees)
        self._finish()

    def move_finished(self, xyz) -> None:
        if self.gesture is None:
            return
        if np.any(np.asarray(xyz, float)) and self.last is None:
            self.moved(xyz)
        self._finish()

    def _finish(self) -> None:
        w = self.window
        last, self.last = self.last, None
        self.gesture = None
        w._guard(self.session.settle)  # the inbetweens follow the turned key
        if last is not None:
            if last.notes:
                w.say("; ".join(last.notes), "warning")  # where it stopped, and why
            else:
                w.say(last.label)

    def cancelled(self) -> None:
        """Esc: the drag's one undo step is undone and dropped (no redo of a cancelled drag);
        a joint drag's swivel circle goes too."""
        w = self.window
        gestures = {g for g in (self.gesture, w.positioning.drag_gesture) if g is not None}
        self.gesture, self.last = None, None
        w.positioning.drag_gesture, w.positioning.drag_last = None, None
        w._guard(lambda: w.canvas.set_swivel(None))
        top = w.undo_stack.command(w.undo_stack.index() - 1) if w.undo_stack.index() > 0 else None
        if top is not None and getattr(top.command, "gesture", None) in gestures:
            top.cancel()
            w.undo_stack.undo()
        self.session.settle()
        w.say("drag cancelled: put back as it was")
