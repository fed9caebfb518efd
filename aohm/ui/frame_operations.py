"""The window's FRAME-mode functions (Appendix B, Figs. B.5–B.7): the panel's rotations,
INIT-FRAME, SAVE-FRAME, LOAD-FRAME, INSERT, COPY, DELETE, the key mark, INFO, and the
timeline's frame functions (its right-click menu, key drags, the selected range). Each edit
is a command of :mod:`aohm.editor.commands` pushed on the window's undo stack."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QMenu

from aohm.editor import commands as C
from aohm.editor.anatomical_edit import RotateAnatomical
from aohm.editor.session import count_of
from aohm.errors import AohmError
from aohm.ui import dialogs


class FrameOperations:
    def __init__(self, window):
        self.window = window
        self.info_dialog = None
        self.timeline_popup = None

    @property
    def session(self):
        return self.window.session

    def rotate(self, joint: int, dof, value: float, gesture=None):
        """The panel's sliders and boxes: ``dof`` an anatomical axis ("flexion") or 0 1 2 for
        θ φ ψ. A value outside the limits stops at the boundary along that axis (the message
        says what is allowed there); one that changes nothing (typed again at the boundary)
        leaves no undo step."""
        w = self.window
        try:
            if isinstance(dof, str):
                cmd = RotateAnatomical(self.session, joint, dof, value, gesture=gesture, stop_at_limit=True)
            else:
                cmd = C.RotateJoint(self.session, joint, dof, value, gesture=gesture, stop_at_limit=True)
        except AohmError as e:
            w.say(str(e), "error")
            self.session.events.pose.emit(self.session.pose)  # the editors show the unchanged pose
            return None
        if gesture is None and cmd.after == self.session.pose:
            self.session.events.pose.emit(self.session.pose)  # the box shows the value kept
            if cmd.notes:
                w.say("; ".join(cmd.notes), "warning")
            return None
        return w.push(lambda: cmd)

    def go(self, number: int):
        if len(self.session.film):
            self.window._guard(self.session.go_to, int(number))

    def init_frame(self):
        self.window.push(lambda: C.InitFrame(self.session))

    def save_frame(self):
        self.window.push(lambda: C.SaveFrame(self.session))

    def load_frame(self):
        n = len(self.session.film)
        if not n:
            return self.window.say("the film has no frames to load", "warning")
        num = dialogs.ask_int(self.window, "LOAD-FRAME", f"frame number (1 to {n}):", self.session.current or 1, 1, n)
        if num is not None:
            self.go(num)

    def insert_frame(self):
        n = len(self.session.film)
        num = dialogs.ask_int(
            self.window, "INSERT", f"the pose becomes frame (1 to {n + 1}):", self.session.current or n + 1, 1, n + 1
        )
        if num is not None:
            self.window.push(lambda: C.InsertFrame(self.session, num))

    def copy_frame(self):
        w = self.window
        n = len(self.session.film)
        if not n:
            return w.say("the film has no frames to copy", "warning")
        cur = self.session.current or 1
        sel = w.timeline.selection
        if sel is not None and sel[1] > sel[0]:
            # a selected range: its copies go in at a chosen frame (after the range by default)
            to = dialogs.ask_int(
                w,
                "COPY",
                f"copies of frames {sel[0]}–{sel[1]} start at frame (1 to {n + 1}):",
                min(sel[1] + 1, n + 1),
                1,
                n + 1,
            )
            if to is not None:
                w.push(lambda: C.CopyFrames(self.session, sel[0], sel[1], to))
            return
        answer = dialogs.ask_two_frames(
            w, "COPY", "source frame", "destination frame", cur, min(cur + 1, n + 1), 1, n, n + 1
        )
        if answer:
            w.push(lambda: C.CopyFrame(self.session, *answer))

    def delete_frames(self):
        w = self.window
        n = len(self.session.film)
        if not n:
            return w.say("the film has no frames to delete", "warning")
        cur = self.session.current or 1
        a, b = w.timeline.selection or (cur, cur)
        answer = dialogs.ask_two_frames(w, "DELETE", "first frame", "last frame", a, b, 1, n, n)
        if answer and dialogs.confirm(
            w,
            "DELETE",
            f"Delete frame{'s' if answer[1] > answer[0] else ''} "
            f"{answer[0]}{f' to {answer[1]}' if answer[1] > answer[0] else ''}?",
        ):
            w.push(lambda: C.DeleteFrames(self.session, *answer))

    def toggle_key(self):
        cur = self.session.current
        if cur is None:
            return self.window.say("no frame under consideration: SAVE-FRAME first", "warning")
        self.window.push(lambda: C.SetKey(self.session, cur, not self.session.film.is_key(cur)))

    def show_info(self):
        dlg = dialogs.JointInfoDialog(self.session, self.window)
        dlg.setModal(False)
        dlg.show()
        self.info_dialog = dlg

    # --- the timeline ------------------------------------------------------------------------
    def connect_timeline(self) -> None:
        strip = self.window.timeline.strip
        strip.setContextMenuPolicy(Qt.CustomContextMenu)
        strip.customContextMenuRequested.connect(self.timeline_menu)
        strip.keys_moved.connect(self.retime_keys)
        strip.selection_changed.connect(self.selection_said)

    def retime_keys(self, keys, delta: int):
        """The timeline's key drag: the keys move by ``delta`` frames, their gaps re-timed, one undo step."""
        w = self.window
        cmd = w.push(lambda: C.RetimeKeys(self.session, keys, delta))
        sel = w.timeline.selection
        if cmd is not None and sel is not None and sel[0] <= keys[0] <= sel[1]:
            w.timeline.strip.set_selection(sel[0] + cmd.delta, sel[1] + cmd.delta)
        return cmd

    def selection_said(self, sel):
        if sel is not None and sel[1] > sel[0]:
            keys = [k for k in self.session.film.key_numbers if sel[0] <= k <= sel[1]]
            self.window.message_bar.show_message(
                f"frames {sel[0]}–{sel[1]} selected ({count_of(len(keys), 'key-frame')}): drag a key in it to move "
                f"them together; DELETE, COPY and INTER-POL work on the range"
            )

    def timeline_menu(self, pos):
        """Right-click on the timeline: the frame operations for the frame under the pointer."""
        w = self.window
        n = w.timeline.strip.frame_at(pos.x())
        if n is None:
            return
        self.go(n)
        menu = QMenu(w)
        menu.addSection(f"frame {n}")
        for name in ("set_key", "save_frame", "insert_frame", "copy_frame", "delete_frame", "interpolate"):
            menu.addAction(w.actions[name])
        menu.popup(w.timeline.strip.mapToGlobal(pos))
        self.timeline_popup = menu
