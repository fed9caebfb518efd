"""Joint positioning in the window (thesis section 4.2): dragging a joint on the canvas (live
inverse kinematics, one undo step per drag), POSITION with its dialog, and the 3-D cursor
moved in one plane at a time. The solving is :class:`aohm.editor.commands.PositionJoint`'s."""

from __future__ import annotations

from aohm.editor import commands as C
from aohm.ui import dialogs


class Positioning:
    def __init__(self, window):
        self.window = window
        self.drag_gesture = None
        self.drag_last = None

    @property
    def session(self):
        return self.window.session

    def connect_canvas(self) -> None:
        w = self.window
        c, s = w.canvas, w.session
        c.jointClicked.connect(lambda j: w._guard(s.select, j))
        c.jointDragStarted.connect(self.drag_started)
        c.jointDragged.connect(self.dragged)
        c.jointDragFinished.connect(self.drag_finished)
        c.cursorMoved.connect(self.cursor_moved)

    # --- POSITION and the 3-D cursor -------------------------------------------------------
    def position_dialog(self):
        w = self.window
        sk = self.session.skeleton
        j = self.session.selected if self.session.selected is not None else 0
        cursor = w.canvas.scene.cursor
        start = list(cursor) if cursor is not None else self.session.joint_info(j)["position"]
        answer = dialogs.ask_position(w, list(sk.names), j, start)
        if answer:
            joint, goal, swivel = answer
            w.push(lambda: C.PositionJoint(self.session, joint, goal, swivel=swivel))

    def show_cursor(self, on: bool):
        """POSITION's 3-D cursor (thesis 4.2): moved in one plane at a time, shown in every view."""
        w = self.window
        plane = w.canvas.scene.cursor_plane
        if not on:
            w.canvas.set_cursor(None, plane)
            return w.say("3-D cursor hidden")
        j = self.session.selected if self.session.selected is not None else 0
        w.canvas.set_cursor(self.session.joint_info(j)["position"], plane)
        x, y, z = w.canvas.scene.cursor
        w.say(
            f"3-D cursor at ({x:.1f}, {y:.1f}, {z:.1f}) in the {self.plane_words()} plane: drag on empty "
            f"canvas to move it, Shift+C changes the plane, Ctrl+P positions a joint there"
        )

    def cycle_cursor_plane(self):
        self.window.canvas.cycle_cursor_plane()
        self.window.say(f"cursor moves in the {self.plane_words()} plane")

    def plane_words(self) -> str:
        return "-".join(self.window.canvas.scene.cursor_plane.upper())

    def cursor_moved(self, xyz):
        x, y, z = (float(v) for v in xyz)
        self.window.message_bar.show_message(f"cursor ({x:.1f}, {y:.1f}, {z:.1f}) cm")

    # --- dragging a joint -------------------------------------------------------------------
    def drag_started(self, j):
        self.drag_gesture = C.new_gesture("drag")
        self.drag_last = None
        self.session.begin_gesture()
        self.window._guard(self.session.select, j)

    def dragged(self, j, xyz):
        """Live IK preview: each step is pushed with one gesture token, merged into one undo
        step; a hand or foot shows its elbow/knee circle and the feasible arcs. An unreachable
        goal gets the quick near pose while the mouse moves (the full one on release)."""
        w = self.window
        goal = [float(v) for v in xyz]
        cmd = w.push(
            lambda: C.PositionJoint(
                self.session, j, goal, best_effort=True, gesture=self.drag_gesture, show_swivel=True, quick=True
            ),
            quiet=True,
        )
        self.drag_last = cmd
        w._guard(w.canvas.set_swivel, cmd.circle if cmd is not None else None)

    def drag_finished(self, j, xyz):
        w = self.window
        last, self.drag_last = self.drag_last, None
        if last is not None and not last.result.reached:
            # the goal the drag ended on was out of reach: solve it in full (the nearest pose),
            # still inside the gesture's one undo step, and keep saying why it stops there
            goal = [float(v) for v in last.goal]
            final = w.push(
                lambda: C.PositionJoint(self.session, j, goal, best_effort=True, gesture=self.drag_gesture), quiet=True
            )
            last = final or last
        self.drag_gesture = None
        w._guard(self.session.settle)  # the inbetweens follow the dragged key
        w._guard(lambda: w.canvas.set_swivel(None))
        info = self.session.joint_info(j)
        x, y, z = info["position"]
        if last is not None and not last.result.reached:
            w.say(
                f"{info['name']} stops at ({x:.1f}, {y:.1f}, {z:.1f}), {last.result.distance:.3g} cm from the "
                f"goal: {last.result.reason}",
                "warning",
            )
        else:
            w.say(f"{info['name']} at ({x:.1f}, {y:.1f}, {z:.1f})")
