"""The main window (thesis section 4.2, Appendix B): the message panel on top, the control
panel with its three modes on the left, the canvas showing the figure, and a timeline below.

Every function is a QAction shared by the menus and the panel buttons. Every edit goes through
a command of :mod:`aohm.editor.commands` on the QUndoStack; the window computes no kinematics.
Errors a person can cause are shown in the message bar, never as tracebacks. Without OpenGL
the canvas stays blank and the message bar says why (the canvas's ``gl_error``); the editor
still works.
"""

from __future__ import annotations

import logging
from pathlib import Path

from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QAction, QActionGroup, QKeySequence, QUndoStack
from PySide6.QtWidgets import (QApplication, QDockWidget, QMainWindow, QProgressDialog, QSplitter,
                               QUndoView, QVBoxLayout, QWidget)

from aohm.editor import commands as C
from aohm.editor.files import export_message
from aohm.editor.session import Session, count_of
from aohm.errors import AohmError
from aohm.ui import dialogs, playback, staples
from aohm.ui.canvas import FigureCanvas
from aohm.ui.message_bar import MessageBar
from aohm.ui.panel import ControlPanel
from aohm.ui.timeline import Timeline
from aohm.ui.undo import EditorUndoCommand

log = logging.getLogger(__name__)

HELP_KEYS = """<h3>Canvas</h3>
<ul><li><b>click a joint</b>: select it (its θ φ ψ appear in the Frame panel)</li>
<li><b>drag a joint</b>: joint positioning — the limb follows, within its limits; one undo step per drag</li>
<li><b>drag empty space</b>: orbit the isometric view, pan the others; right or middle drag pans; wheel zooms</li>
<li>with the <b>3-D cursor</b> shown (C): dragging empty space moves it in its plane (Shift+C: X-Y → Y-Z → Z-X);
Ctrl+P positions a joint at it</li></ul>
<h3>Keys</h3>
<table>
<tr><td>Ctrl+Z / Ctrl+Shift+Z</td><td>undo / redo</td></tr>
<tr><td>Space</td><td>play / stop (ANIMATE)</td></tr>
<tr><td>Alt+Left / Alt+Right, PgUp / PgDown</td><td>previous / next frame</td></tr>
<tr><td>Ctrl+Home / Ctrl+End</td><td>first / last frame</td></tr>
<tr><td>Ctrl+Return</td><td>SAVE-FRAME (append the pose)</td></tr>
<tr><td>K</td><td>mark / unmark the frame as a key-frame</td></tr>
<tr><td>Ctrl+G</td><td>LOAD-FRAME by number</td></tr>
<tr><td>Ctrl+I</td><td>INFO: joint parameters</td></tr>
<tr><td>Ctrl+1 … Ctrl+5</td><td>front, side, top, isometric, multi-view</td></tr>
<tr><td>P, O, F</td><td>perspective, onion skin, frame the figure</td></tr>
<tr><td>Ctrl+N, Ctrl+O, Ctrl+S, Ctrl+Shift+S</td><td>new film, open, save, save as</td></tr>
</table>"""

ABOUT = """<h3>AOHM — Animation Of Human Motion</h3>
<p>A key-frame editor for human figures, rebuilt from M. Mahmud's 1991 Bilkent University thesis:
joint parameter modification, joint positioning, menu commands and the goal-directed WALK, with
inbetweens in two stages.</p>"""


class MainWindow(QMainWindow):
    def __init__(self, session: Session | None = None):
        super().__init__()
        self.session = session or Session()
        self.undo_stack = QUndoStack(self)
        self.actions: dict[str, QAction] = {}
        self.library = None
        self._drag_gesture = None
        self._recorder = None
        self._pending_record = None
        self._library_skeleton = None
        self._make_actions()
        self.message_bar = MessageBar(self.session)
        self.panel = ControlPanel(self.session, self.actions)
        self.canvas = FigureCanvas()
        self.timeline = Timeline(self.session)
        self.timeline.on_error = lambda text: self.say(text, "error")
        playback.follow_timeline(self)

        split = QSplitter(Qt.Horizontal)
        split.addWidget(self.panel)
        split.addWidget(self.canvas)
        split.setStretchFactor(1, 1)
        split.setSizes([380, 900])
        central = QWidget()
        v = QVBoxLayout(central)
        v.setContentsMargins(2, 2, 2, 2)
        v.setSpacing(2)
        v.addWidget(self.message_bar)
        v.addWidget(split, 1)
        v.addWidget(self.timeline)
        self.setCentralWidget(central)
        self._make_menus()
        self._make_history_dock()
        staples.install(self)  # issue 15: copy/paste/mirror pose, reach envelopes, curve view
        from aohm.ui import autosave  # issue 13: autosave, recovery offer, changed-on-disk check

        autosave.install(self)

        self.panel.joint_editor.rotate.connect(self.rotate)
        self.panel.joint_editor.joint_chosen.connect(self.session.select)
        self.panel.translate_editor.translate.connect(lambda xyz: self.push(lambda: C.TranslateBody(self.session, to=xyz)))
        ev = self.session.events
        ev.film.connect(self._title)
        ev.path.connect(self._title)
        ev.modified.connect(self._title)
        self._wire_canvas()
        self._title()
        self.setAcceptDrops(True)
        self.timeline.strip.setContextMenuPolicy(Qt.CustomContextMenu)
        self.timeline.strip.customContextMenuRequested.connect(self._timeline_menu)
        self.timeline.strip.keys_moved.connect(self.retime_keys)
        self.timeline.strip.selection_changed.connect(self._selection_said)
        self.resize(1360, 860)
        self.say("Ready. Frame mode: choose a joint and rotate it; Ctrl+Z undoes.")

    # --- actions ---------------------------------------------------------------------------
    def _act(self, name, text, slot=None, shortcut=None, tip=None, checkable=False):
        a = QAction(text, self)
        if shortcut:
            a.setShortcuts([QKeySequence(s) for s in ([shortcut] if isinstance(shortcut, str) else shortcut)])
        a.setCheckable(checkable)
        a.setToolTip(tip or text.replace("&", "").replace("…", ""))
        a.setStatusTip(a.toolTip())
        a.setData(a.toolTip())
        if slot is not None:
            a.triggered.connect(lambda checked=False, s=slot: self._guard(s, checked) if checkable else self._guard(s))
        self.actions[name] = a
        return a

    def _make_actions(self):
        A = self._act
        # main mode
        A("set_view", "SET-VIEW", self.toggle_multi_view, tip="switch between the multi-view (front, side, top, "
                                                             "isometric) and a single view")
        A("scale", "SCALE…", self.ask_scale, tip="scale the views by a percentage of the present scale")
        A("frame_mode", "FRAME", lambda: self.panel.set_mode(ControlPanel.FRAME), tip="frame mode: edit a frame")
        A("film_mode", "FILM", lambda: self.panel.set_mode(ControlPanel.FILM), tip="film mode: play, interpolate, "
                                                                                  "save, load")
        A("start", "START", self.init_frame, tip="bring the figure to the initial orientation (INIT-FRAME)")
        A("quit", "QUIT", self.close, "Ctrl+Q", tip="quit AOHM (asks to save unsaved changes)")
        A("return", "RETURN", lambda: self.panel.set_mode(ControlPanel.MAIN), tip="back to the main mode")
        # frame mode
        A("init_frame", "INIT-FRAME", self.init_frame, tip="the standard initial orientation")
        A("save_frame", "SAVE-FRAME", self.save_frame, "Ctrl+Return",
          tip="save the pose as a new frame after the last one")
        A("load_frame", "LOAD-FRAME…", self.load_frame, "Ctrl+G", tip="go to a frame by its number")
        A("insert_frame", "INSERT…", self.insert_frame, tip="insert the pose as a new frame at a chosen number")
        A("copy_frame", "COPY…", self.copy_frame, tip="copy one frame onto another")
        A("delete_frame", "DELETE…", self.delete_frames, tip="delete frames (asks for confirmation)")
        A("set_key", "KEY ◆", self.toggle_key, "K", tip="mark or unmark this frame as a key-frame")
        A("info", "INFO…", self.show_info, "Ctrl+I", tip="joint parameters: coordinates and degrees of freedom")
        A("position", "POSITION…", self.position_dialog, "Ctrl+P",
          tip="put a joint at a 3-D goal — the 3-D cursor's, when it is shown (the angles are solved)")
        A("cursor", "3-D CURSOR", self.show_cursor, "C", checkable=True,
          tip="show the 3-D cursor at the selected joint; drag on empty canvas to move it in its plane")
        A("cursor_plane", "CURSOR PLANE", self.cycle_cursor_plane, "Shift+C",
          tip="the plane the cursor moves in: X-Y → Y-Z → Z-X")
        A("do_com", "DO-COM…", self.do_menu_command, tip="apply a menu command (STEP-RIGHT, ...)")
        A("change_par", "CHANGE-PAR…", self.change_parameter, tip="change the parameters of a menu command")
        A("define_com", "DEFINE-COM", self.define_command, checkable=True,
          tip="record what you do as a new menu command (press again: DONE)")
        A("del_com", "DEL-COM…", self.delete_command, tip="remove one of your own menu commands")
        A("walk", "WALK…", self.walk, tip="plan a walking film (goal-directed)")
        A("first_frame", "First frame", lambda: self.go(1), "Ctrl+Home")
        A("prev_frame", "Previous frame", lambda: self.session.step(-1), ["Alt+Left", "PgUp"])
        A("next_frame", "Next frame", lambda: self.session.step(1), ["Alt+Right", "PgDown"])
        A("last_frame", "Last frame", lambda: self.go(len(self.session.film)), "Ctrl+End")
        # film mode
        A("init_film", "INIT-FILM", self.init_film, "Ctrl+N", tip="a new film of one frame in the initial orientation")
        A("animate", "ANIMATE", lambda on: self.timeline.set_playing(on), "Space", checkable=True,
          tip="play / stop the film at its frame rate")
        A("frame_rate", "Frame rate…", self.ask_frame_rate, tip="the film's frames per second")
        A("interpolate", "INTER-POL…", self.interpolate, tip="compute inbetweens between the key-frames")
        A("reduce_keys", "Reduce keys…", self.reduce_keys,
          tip="keep as few key-frames as the inbetweens need to stay within a tolerance of every frame (a capture)")
        A("spread_edit", "Spread last edit…", self.spread_edit,
          tip="the last pose edit as a layer over the selected frames, blended in and out (no pop on a capture)")
        A("save_film", "SAVE-FILM", self.save_film, "Ctrl+S", tip="save the film")
        A("save_film_as", "SAVE-FILM AS…", self.save_film_as, "Ctrl+Shift+S", tip="save the film under a new name")
        A("load_film", "LOAD-FILM…", self.load_film, "Ctrl+O", tip="open a film, a figure file or a BVH capture")
        A("import_bvh", "Import BVH…", self.import_bvh, tip="open a BVH motion capture as a film")
        A("export_bvh", "Export BVH…", self.export_bvh, tip="write the film as BVH for Blender and other tools")
        A("load_raster", "LOAD-RASTER…", self.load_raster, tip="play back a raster film (PNG folder, GIF, MP4)")
        A("export_images", "Export images/video…", self.export_images,
          tip="render the film to PNG, a numbered PNG folder, GIF or MP4 (raster film)")
        A("inv_pers", "INV-PERS", lambda: self.set_perspective(False), tip="parallel projection")
        A("perspect", "PERSPECT", lambda: self.set_perspective(True), tip="perspective projection")
        # view
        group = QActionGroup(self)
        for key, label, sc in (("quad", "Multi-view", "Ctrl+5"), ("front", "Front", "Ctrl+1"),
                               ("side", "Side", "Ctrl+2"), ("top", "Top", "Ctrl+3"), ("iso", "Isometric", "Ctrl+4")):
            a = A(f"view_{key}", label, lambda on, k=key: self.set_layout(k), sc, checkable=True,
                  tip=f"{label} view" if key != "quad" else "front, side, top and isometric views at once")
            group.addAction(a)
        self.actions["view_quad"].setChecked(True)
        A("perspective", "Perspective", lambda on: self.set_perspective(on), "P", checkable=True,
          tip="perspective (on) or parallel (off) projection")
        A("onion", "Onion skin", lambda on: self.canvas.set_onion(on), "O", checkable=True,
          tip="show the neighbouring frames faintly")
        A("show_path", "Joint path", lambda on: self.canvas.set_path_joint(self.session.selected if on else None),
          checkable=True, tip="show the selected joint's path through the film")
        A("frame_figure", "Frame figure", lambda: self.canvas.frame_figure(), "F", tip="fit the figure in the views")
        A("frame_film", "Frame whole film", lambda: self.canvas.frame_film(), "Shift+F",
          tip="fit every frame of the film in the views (a walk's whole path); the framing after "
              "open, import, WALK and undo or redo of film edits")
        A("solid", "Shaded solid", lambda on: self.canvas.set_solid(on), checkable=True,
          tip="the figure as lit solid boxes (as Blender's solid view) instead of the wire-frame")
        A("xray", "X-ray", lambda on: self._xray(on), "Alt+Z", checkable=True,
          tip="see through the solid boxes, their edges drawn over them")
        A("follow", "Follow the body", lambda on: self.canvas.set_follow(on), checkable=True,
          tip="keep the body where it is in every view while the film plays (framed on the figure)")
        A("help_keys", "Mouse and keys", lambda: dialogs.show_text(self, "Mouse and keys", HELP_KEYS), "F1")
        A("about", "About AOHM", lambda: dialogs.show_text(self, "About AOHM", ABOUT))
        # edit
        undo = self.undo_stack.createUndoAction(self, "Undo")
        undo.setShortcuts([QKeySequence("Ctrl+Z")])
        redo = self.undo_stack.createRedoAction(self, "Redo")
        redo.setShortcuts([QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")])
        self.actions["undo"], self.actions["redo"] = undo, redo
        undo.triggered.connect(lambda: self._undone_or_redone("undone", self.undo_stack.index()))
        redo.triggered.connect(lambda: self._undone_or_redone("redone", self.undo_stack.index() - 1))

    def _make_menus(self):
        mb = self.menuBar()

        def menu(title, names):
            m = mb.addMenu(title)
            for n in names:
                if n is None:
                    m.addSeparator()
                else:
                    m.addAction(self.actions[n])
            return m

        menu("&File", ["init_film", "load_film", "save_film", "save_film_as", None, "import_bvh", "export_bvh",
                       "export_images", "load_raster", None, "quit"])
        self.edit_menu = menu("&Edit", ["undo", "redo"])
        menu("F&rame", ["init_frame", "save_frame", "load_frame", "insert_frame", "copy_frame", "delete_frame",
                        "set_key", None, "first_frame", "prev_frame", "next_frame", "last_frame", None, "info"])
        menu("&Motion", ["position", "cursor", "cursor_plane", None, "do_com", "change_par", "define_com", "del_com", None, "walk"])
        menu("F&ilm", ["animate", "interpolate", "reduce_keys", "spread_edit", "frame_rate"])
        menu("&View", ["view_quad", "view_front", "view_side", "view_top", "view_iso", None, "set_view",
                       "perspective", "scale", "onion", "show_path", "frame_figure", "frame_film", "follow", None, "solid", "xray"])
        menu("&Help", ["help_keys", "about"])

    def _make_history_dock(self):
        dock = QDockWidget("History", self)
        dock.setObjectName("historyDock")
        dock.setWidget(QUndoView(self.undo_stack))
        self.addDockWidget(Qt.RightDockWidgetArea, dock)
        dock.hide()
        self.edit_menu.addSeparator()
        self.edit_menu.addAction(dock.toggleViewAction())

    # --- doing things ----------------------------------------------------------------------
    def say(self, text: str, level: str = "info") -> None:
        self.session.say(text, level)

    def _guard(self, slot, *args):
        """Run a UI slot; user errors become messages, bugs are logged and shown, never raised into Qt."""
        try:
            return slot(*args)
        except AohmError as e:
            self.say(str(e), "error")
        except Exception as e:
            log.exception("internal error")
            self.say(f"internal error: {type(e).__name__}: {e}", "error")
        return None

    def push(self, make, quiet: bool = False):
        """Make a command (which may refuse) and push it; returns the command or None."""
        try:
            command = make()
        except AohmError as e:
            self.say(str(e), "error")
            self.session.events.pose.emit(self.session.pose)  # editors show the unchanged pose
            return None
        except Exception as e:
            log.exception("internal error")
            self.say(f"internal error: {type(e).__name__}: {e}", "error")
            return None
        self.undo_stack.push(EditorUndoCommand(command))
        if command.notes:
            self.say("; ".join(command.notes), "warning")
        elif not quiet:
            self.say(command.label)
        if self._recorder is not None and isinstance(command, C.PoseEdit):
            self._record(command)
        return command

    #: film edits after whose undo or redo the views frame the whole film again
    REFRAMING = (C.ReplaceFilm, C.InitFilm, C.Interpolate, C.DeleteFrames, C.InsertFrame, C.SaveFrame, C.CopyFrame,
                 C.PlaceFilm, C.RetimeKeys, C.CopyFrames)

    def _undone_or_redone(self, what: str, index: int) -> None:
        self.say(what)
        undo = self.undo_stack.command(index) if 0 <= index < self.undo_stack.count() else None
        if isinstance(getattr(undo, "command", None), self.REFRAMING):
            self._guard(self.canvas.frame_film)

    def rotate(self, joint: int, dof: int, value: float, gesture=None):
        """The panel's sliders and boxes: a value outside the limits stops at the boundary
        along that degree of freedom (the message says what is allowed there); one that
        changes nothing (typed again at the boundary) leaves no undo step."""
        try:
            cmd = C.RotateJoint(self.session, joint, dof, value, gesture=gesture, stop_at_limit=True)
        except AohmError as e:
            self.say(str(e), "error")
            self.session.events.pose.emit(self.session.pose)  # the editors show the unchanged pose
            return None
        if gesture is None and cmd.after == self.session.pose:
            self.session.events.pose.emit(self.session.pose)  # the box shows the value kept
            if cmd.notes:
                self.say("; ".join(cmd.notes), "warning")
            return None
        return self.push(lambda: cmd)

    def go(self, number: int):
        if len(self.session.film):
            self._guard(self.session.go_to, int(number))

    def init_frame(self):
        self.push(lambda: C.InitFrame(self.session))

    def save_frame(self):
        self.push(lambda: C.SaveFrame(self.session))

    def load_frame(self):
        n = len(self.session.film)
        if not n:
            return self.say("the film has no frames to load", "warning")
        num = dialogs.ask_int(self, "LOAD-FRAME", f"frame number (1 to {n}):", self.session.current or 1, 1, n)
        if num is not None:
            self.go(num)

    def insert_frame(self):
        n = len(self.session.film)
        num = dialogs.ask_int(self, "INSERT", f"the pose becomes frame (1 to {n + 1}):",
                              self.session.current or n + 1, 1, n + 1)
        if num is not None:
            self.push(lambda: C.InsertFrame(self.session, num))

    def copy_frame(self):
        n = len(self.session.film)
        if not n:
            return self.say("the film has no frames to copy", "warning")
        cur = self.session.current or 1
        sel = self.timeline.selection
        if sel is not None and sel[1] > sel[0]:
            # a selected range: its copies go in at a chosen frame (after the range by default)
            to = dialogs.ask_int(self, "COPY", f"copies of frames {sel[0]}–{sel[1]} start at frame (1 to {n + 1}):",
                                 min(sel[1] + 1, n + 1), 1, n + 1)
            if to is not None:
                self.push(lambda: C.CopyFrames(self.session, sel[0], sel[1], to))
            return
        answer = dialogs.ask_two_frames(self, "COPY", "source frame", "destination frame", cur, min(cur + 1, n + 1),
                                        1, n, n + 1)
        if answer:
            self.push(lambda: C.CopyFrame(self.session, *answer))

    def delete_frames(self):
        n = len(self.session.film)
        if not n:
            return self.say("the film has no frames to delete", "warning")
        cur = self.session.current or 1
        a, b = self.timeline.selection or (cur, cur)
        answer = dialogs.ask_two_frames(self, "DELETE", "first frame", "last frame", a, b, 1, n, n)
        if answer and dialogs.confirm(self, "DELETE", f"Delete frame{'s' if answer[1] > answer[0] else ''} "
                                                      f"{answer[0]}{f' to {answer[1]}' if answer[1] > answer[0] else ''}?"):
            self.push(lambda: C.DeleteFrames(self.session, *answer))

    def retime_keys(self, keys, delta: int):
        """The timeline's key drag: the keys move by ``delta`` frames, their gaps re-timed, one undo step."""
        cmd = self.push(lambda: C.RetimeKeys(self.session, keys, delta))
        sel = self.timeline.selection
        if cmd is not None and sel is not None and sel[0] <= keys[0] <= sel[1]:
            self.timeline.strip.set_selection(sel[0] + cmd.delta, sel[1] + cmd.delta)
        return cmd

    def _selection_said(self, sel):
        if sel is not None and sel[1] > sel[0]:
            keys = [k for k in self.session.film.key_numbers if sel[0] <= k <= sel[1]]
            self.message_bar.show_message(f"frames {sel[0]}–{sel[1]} selected ({count_of(len(keys), 'key-frame')}): "
                                          f"drag a key in it to move them together; DELETE, COPY and INTER-POL "
                                          f"work on the range")

    def toggle_key(self):
        cur = self.session.current
        if cur is None:
            return self.say("no frame under consideration: SAVE-FRAME first", "warning")
        self.push(lambda: C.SetKey(self.session, cur, not self.session.film.is_key(cur)))

    def show_info(self):
        dlg = dialogs.JointInfoDialog(self.session, self)
        dlg.setModal(False)
        dlg.show()
        self._info_dialog = dlg

    def init_film(self):
        if self._may_discard():
            self.push(lambda: C.InitFilm(self.session))

    def interpolate(self):
        from aohm.interp import MODES

        answer = dialogs.ask_interpolation(self, list(MODES))
        sel = self.timeline.selection
        if answer and sel is not None and sel[1] > sel[0]:
            cmd = self.push(lambda: C.InterpolateRange(self.session, answer[0], answer[1], *sel), quiet=True)
        elif answer:
            cmd = self.push(lambda: C.Interpolate(self.session, answer[0], answer[1]), quiet=True)
        if answer:
            if cmd is not None:
                self.timeline.strip.set_flagged(cmd.flagged_frames)
                extra = cmd.summary()
                self.say(f"{count_of(len(self.session.film), 'frame')} after interpolation" + (f" — {extra}" if extra else ""),
                         "warning" if extra else "info")

    def reduce_keys(self, tolerance: float | None = None):
        """Film → Reduce keys (issue 12): the fewest key-frames from which the default
        inbetweens stay within the tolerance of every frame; one undo step."""
        from aohm.editor.capture_edits import ReduceKeys

        tol = tolerance or dialogs.ask_float(self, "Reduce keys", "largest error of any joint (cm):", 1.0, 0.01, 100.0, 2)
        if not tol:
            return None
        cmd = self.push(lambda: ReduceKeys(self.session, tol), quiet=True)
        if cmd is not None:
            self.say(cmd.summary())
        return cmd

    def spread_edit(self, falloff: int | None = None):
        """Film → Spread last edit: the last pose edit of a frame as a layer over the timeline's
        selection (or the whole film), blended in and out over frames either side (issue 12)."""
        from aohm.editor.capture_edits import SpreadEdit

        edit = None
        if self.undo_stack.index() > 0:
            edit = getattr(self.undo_stack.command(self.undo_stack.index() - 1), "command", None)
        if not isinstance(edit, C.PoseEdit) or edit.frame is None:
            return self.say("spread last edit: edit a frame's pose first (the last step is not a pose edit)", "error")
        sel = self.timeline.selection or (1, len(self.session.film))
        if falloff is None:
            falloff = dialogs.ask_int(self, "Spread last edit", f"over frames {sel[0]}-{sel[1]}; blend in and out "
                                      "over this many frames either side:", 10, 0, 100000)
            if falloff is None:
                return None
        cmd = self.push(lambda: SpreadEdit(self.session, edit, sel[0], sel[1], falloff))
        return cmd

    def ask_frame_rate(self):
        fps = dialogs.ask_float(self, "Frame rate", "frames per second:", self.session.film.fps, 0.1, 1000.0, 2)
        if fps:
            self.push(lambda: C.SetFrameRate(self.session, fps))

    def walk(self):
        """WALK: plan the walk, then ask where it goes (a new film, after the last frame or at
        the current frame); appended or inserted, it starts from the pose it follows."""
        params = dialogs.ask_walk(self)
        if not params:
            return
        where = dialogs.ask_destination(self, "WALK", "the walk's frames")
        if where is None or (where == "new" and not self._may_discard()):
            return
        self.place_walk(where, **params)

    def place_walk(self, where: str, **params):
        from aohm.motion.walk import walk

        s = self.session
        if where == "new":
            cmd = self.push(lambda: C.Walk(s, **params))
        else:
            start = s.film.load_frame(len(s.film)) if where == "append" and len(s.film) else s.pose

            def make():
                film = walk(s.skeleton, fps=s.film.fps, start_pose=start, figure=s.film.figure, **params)
                return C.PlaceFilm(s, film, where, f"walk {params.get('steps', 4)} steps", skip_first=True)

            cmd = self.push(make)
        if cmd is not None:
            self._guard(self.canvas.frame_film)
        return cmd

    # --- files -----------------------------------------------------------------------------
    def _progress(self, title):
        dlg = QProgressDialog(title, None, 0, 1000, self)
        dlg.setWindowModality(Qt.WindowModal)
        dlg.setMinimumDuration(300)
        dlg.setValue(0)

        def report(*args):
            if len(args) >= 2 and args[1]:
                frac = float(args[0]) / float(args[1])
            elif args:
                frac = float(args[0])
            else:
                return
            dlg.setValue(int(1000 * min(max(frac, 0.0), 1.0)))
            QApplication.processEvents()

        return dlg, report

    def open_path(self, path) -> bool:
        """LOAD-FILM of ``path`` (a .film, a joint.file or a .bvh); True if it was opened. The
        menus, a drop on the window and the command line all open through here, so a BVH
        import's notes are shown however it was opened."""
        name = Path(path).name
        self._opened_from = Path(path).resolve().parent
        dlg, report = self._progress(f"Reading {name}…")
        try:
            cmd = self.push(lambda: C.LoadFilm(self.session, path, progress=report), quiet=True)
        finally:
            dlg.close()
        if cmd is None:
            return False
        film = self.session.film
        if cmd.imported:
            msg = (f"imported {name}: {count_of(len(film), 'frame')}, {count_of(len(self.session.skeleton), 'joint')}, "
                   f"{film.fps:g} fps")
        else:
            msg = f"opened {name}: {count_of(len(film), 'frame')}"
        self.say(msg + (" — " + "; ".join(cmd.notes) if cmd.notes else ""), "warning" if cmd.notes else "info")
        self._guard(self.canvas.frame_film)
        return True

    def load_film(self):
        if not self._may_discard():
            return
        path = dialogs.ask_open_path(self, directory=str(self._directory()))
        if path:
            self.open_path(path)

    def import_bvh(self):
        """Import BVH: the capture as a new film, or its frames after the last frame or at the
        current frame when it is on the film's figure (asked after reading it)."""
        path = dialogs.ask_open_path(self, "Import BVH", "BVH motion capture (*.bvh);;All files (*)",
                                     str(self._directory()))
        if path:
            self.import_path(path)

    def import_path(self, path, where: str | None = None):
        from aohm.editor.files import open_film

        self._opened_from = Path(path).resolve().parent
        try:
            film, notes = open_film(Path(path))
        except AohmError as e:
            return self.say(str(e), "error")
        film, unit = self._capture_units(path, film, notes)
        if film is None:
            return None
        s = self.session
        can = C.same_figure(s.skeleton, film.skeleton)
        if where is None:
            where = dialogs.ask_destination(self, "Import BVH", f"the {len(film)} frames of {Path(path).name}", can,
                                            "" if can else f"{Path(path).name} is on another figure "
                                                           f"({len(film.skeleton)} joints): only a new film")
        if where is None:
            return None
        if where == "new" and unit != "cm":  # scaled: the film read here, not the file again
            if not self._may_discard():
                return None
            cmd = self.push(lambda: C.ReplaceFilm(s, film, f"import {Path(path).name} in {unit}",
                                                  name=Path(path).name, clean=True), quiet=True)
            if cmd is not None:
                self.say(f"imported {Path(path).name}: " + "; ".join(notes), "info")
                self._guard(self.canvas.frame_film)
            return cmd
        if where == "new":
            return self.open_path(path) if self._may_discard() else None
        cmd = self.push(lambda: C.PlaceFilm(s, film, where, f"import {Path(path).name}"), quiet=True)
        if cmd is not None:
            self.say(f"imported {Path(path).name}: {count_of(cmd.added, 'frame')} "
                     f"{'after the last frame' if where == 'append' else 'at the current frame'}"
                     + (" — " + "; ".join(notes) if notes else ""), "warning" if notes else "info")
            self._guard(self.canvas.frame_film)
        return cmd

    def _capture_units(self, path, film, notes):
        """(film in cm, its unit) for an import; a capture whose height reads as another unit
        (``aohm.io.units.guess_unit``) asks which unit it is in. (None, None) when cancelled."""
        from aohm.io.units import UNITS, UNIT_WORDS, guess_unit, scaled_film

        if Path(path).suffix.lower() != ".bvh":
            return film, "cm"
        guess, why = guess_unit(film.skeleton.height)
        if guess == "cm":
            return film, "cm"
        unit = dialogs.ask_units(self, Path(path).name, why, guess, list(UNITS))
        if unit is None:
            return None, None
        if unit != "cm":
            film = scaled_film(film, UNITS[unit])
            notes.insert(0, f"read in {UNIT_WORDS[unit]} (× {UNITS[unit]:g}): {why}")
        return film, unit

    def save_film(self) -> bool:
        if self.session.path is None:
            return self.save_film_as()
        return self._save(self.session.path)

    def save_film_as(self) -> bool:
        path = dialogs.ask_save_path(self, directory=self._proposed(".film"))
        return bool(path) and self._save(path)

    def export_bvh(self) -> bool:
        path = dialogs.ask_save_path(self, "Export BVH", "BVH motion capture (*.bvh)", self._proposed(".bvh"),
                                     suffix=".bvh")
        return bool(path) and self._save(path)

    def _save(self, path) -> bool:
        dlg, report = self._progress(f"Writing {Path(path).name}…")
        try:
            dropped = self.session.save(path, progress=report if str(path).lower().endswith(".bvh") else None)
        except AohmError as e:
            self.say(str(e), "error")
            return False
        except OSError as e:
            self.say(f"{path}: could not save: {e}", "error")
            return False
        finally:
            dlg.close()
        if str(path).lower().endswith(".film"):
            self.undo_stack.setClean()
        self.say(export_message(path, self.session.film, dropped), "warning" if dropped else "info")
        return True

    def export_images(self) -> bool:
        """SAVE-FILM as a raster film: pictures of every frame, drawn off screen with this window's view."""
        from aohm.render.offscreen import export

        path = dialogs.ask_save_path(self, "Export images or video", dialogs.RASTER_FILTER, self._proposed(".mp4"),
                                     suffix="")
        if not path:
            return False
        dlg, report = self._progress(f"Rendering {Path(path).name}…")
        try:
            views = self.canvas.views
            n = export(self.session.film, path, 640, 480, layout=views.layout,
                       perspective=views.perspective, scale_percent=views.scale_percent,
                       onion=self.actions["onion"].isChecked(),
                       path_joint=self.session.selected if self.actions["show_path"].isChecked() else None,
                       progress=report)
        except AohmError as e:
            self.say(str(e), "error")
            return False
        finally:
            dlg.close()
        self.say(f"wrote {n} picture{'s' if n != 1 else ''} to {path}")
        return True

    def load_raster(self):
        """LOAD-RASTER: raster films are pictures, played back in their own window, not edited."""
        from aohm.io.raster import load_raster

        path = dialogs.ask_open_path(self, "Load raster film", dialogs.RASTER_FILTER, str(self._directory()))
        if not path:
            return
        raster = load_raster(path)
        self._raster_player = dialogs.RasterPlayer(raster, Path(path).name, self)
        self._raster_player.show()
        self.say(f"raster film {Path(path).name}: {len(raster)} pictures at {raster.fps:g} fps")

    def _directory(self) -> Path:
        """Where file dialogs start: the film's folder, else the folder of the file last opened."""
        if self.session.path:
            return self.session.path.parent
        return getattr(self, "_opened_from", None) or Path.cwd()

    def _proposed(self, suffix: str) -> str:
        """A file name for Save As and the exports: the film's name with this suffix, in
        _directory() (an imported walk.bvh proposes walk.film beside it)."""
        stem = Path(self.session.name or "untitled").stem or "untitled"
        return str(self._directory() / f"{stem}{suffix}")

    def _may_discard(self) -> bool:
        """Before replacing the film: offer to save unsaved changes (undo would also bring them back)."""
        if not self.session.modified:
            return True
        answer = dialogs.ask_save_changes(self, self.session.name)
        if answer == "save":
            return self.save_film()
        return answer == "discard"

    def closeEvent(self, event):
        self.timeline.set_playing(False)
        if self._may_discard():
            event.accept()
        else:
            event.ignore()

    def showEvent(self, e):
        super().showEvent(e)
        QTimer.singleShot(300, self._check_canvas)

    def _check_canvas(self):
        """A canvas without OpenGL stays blank; say why (the editor still works)."""
        if self.canvas.gl_error:
            self.say(f"the 3-D view cannot draw: {self.canvas.gl_error}", "error")

    def dragEnterEvent(self, e):
        if e.mimeData().hasUrls() and any(u.isLocalFile() for u in e.mimeData().urls()):
            e.acceptProposedAction()

    def dropEvent(self, e):
        """A film, figure file or BVH dropped on the window is opened (asking about unsaved changes)."""
        paths = [u.toLocalFile() for u in e.mimeData().urls() if u.isLocalFile()]
        if paths and self._may_discard():
            self.open_path(paths[0])
            e.acceptProposedAction()

    def _timeline_menu(self, pos):
        """Right-click on the timeline: the frame operations for the frame under the pointer."""
        from PySide6.QtWidgets import QMenu

        n = self.timeline.strip.frame_at(pos.x())
        if n is None:
            return
        self.go(n)
        menu = QMenu(self)
        menu.addSection(f"frame {n}")
        for name in ("set_key", "save_frame", "insert_frame", "copy_frame", "delete_frame", "interpolate"):
            menu.addAction(self.actions[name])
        menu.popup(self.timeline.strip.mapToGlobal(pos))
        self._timeline_popup = menu

    def _title(self, *_):
        self.setWindowTitle(f"AOHM — {self.session.name}{' *' if self.session.modified else ''}")

    # --- positioning and menu commands ------------------------------------------------------
    def position_dialog(self):
        sk = self.session.skeleton
        j = self.session.selected if self.session.selected is not None else 0
        cursor = self.canvas.scene.cursor
        start = list(cursor) if cursor is not None else self.session.joint_info(j)["position"]
        answer = dialogs.ask_position(self, list(sk.names), j, start)
        if answer:
            joint, goal, swivel = answer
            self.push(lambda: C.PositionJoint(self.session, joint, goal, swivel=swivel))

    def show_cursor(self, on: bool):
        """POSITION's 3-D cursor (thesis 4.2): moved in one plane at a time, shown in every view."""
        plane = self.canvas.scene.cursor_plane
        if not on:
            self.canvas.set_cursor(None, plane)
            return self.say("3-D cursor hidden")
        j = self.session.selected if self.session.selected is not None else 0
        self.canvas.set_cursor(self.session.joint_info(j)["position"], plane)
        x, y, z = self.canvas.scene.cursor
        self.say(f"3-D cursor at ({x:.1f}, {y:.1f}, {z:.1f}) in the {self._plane_words()} plane: drag on empty "
                 f"canvas to move it, Shift+C changes the plane, Ctrl+P positions a joint there")

    def cycle_cursor_plane(self):
        self.canvas.cycle_cursor_plane()
        self.say(f"cursor moves in the {self._plane_words()} plane")

    def _plane_words(self) -> str:
        return "-".join(self.canvas.scene.cursor_plane.upper())

    def _library(self):
        if self.library is not None and self._library_skeleton is not self.session.skeleton:
            self.library = None  # another figure: its joint names decide which commands apply
        if self.library is None:
            self._library_skeleton = self.session.skeleton
            from aohm.motion import load_library

            self.library, errors = load_library(skeleton=self.session.skeleton)
            for e in errors or []:
                self.say(str(e), "warning")
        return self.library

    def do_menu_command(self):
        lib = self._library()
        name = dialogs.ask_item(self, "DO-COM", "menu command:", list(lib.names()))
        if name:
            self.push(lambda: C.ApplyMenuCommand(self.session, name, lib))

    def change_parameter(self):
        from aohm.ui.menu_commands import change_parameters

        change_parameters(self, self._library())

    def define_command(self, on: bool):
        from aohm.ui.menu_commands import define_command

        define_command(self, on)

    def _record(self, command):
        from aohm.ui.menu_commands import record

        record(self, command)

    def delete_command(self):
        from aohm.ui.menu_commands import delete_command

        delete_command(self, self._library())

    # --- views -------------------------------------------------------------------------------
    def set_layout(self, layout: str):
        self.canvas.set_layout(layout)
        self.actions[f"view_{layout}"].setChecked(True)

    def toggle_multi_view(self):
        """SET-VIEW: multi-view ↔ the last single view (front by default)."""
        layout = self.canvas.views.layout
        if layout == "quad":
            self.set_layout(getattr(self, "_single", "front"))
        else:
            self._single = layout
            self.set_layout("quad")

    def _xray(self, on: bool):
        """X-ray needs the solid boxes: turning it on shows them."""
        if on and not self.actions["solid"].isChecked():
            self.actions["solid"].setChecked(True)
            self.canvas.set_solid(True)
        self.canvas.set_xray(on)

    def set_perspective(self, on: bool):
        self.canvas.set_perspective(bool(on))
        self.actions["perspective"].setChecked(bool(on))
        self.say("perspective projection" if on else "parallel projection")

    def ask_scale(self):
        """SCALE (Fig. B.4): a percentage of the present scale; out of 1 to 10000 % is refused."""
        present = self.canvas.views.scale_percent
        pct = dialogs.ask_float(self, "SCALE", f"scale by a percentage of the present scale ({present:g}%):",
                                100.0, 1.0, 1000.0)
        if pct:
            self.canvas.scale_by(pct)
            self.say(f"scale {self.canvas.views.scale_percent:.4g}%")

    def _wire_canvas(self):
        c, s = self.canvas, self.session
        playback.follow_session(self)
        c.jointClicked.connect(lambda j: self._guard(s.select, j))
        c.jointDragStarted.connect(self._drag_started)
        c.jointDragged.connect(self._dragged)
        c.jointDragFinished.connect(self._drag_finished)
        c.cursorMoved.connect(self._cursor_moved)

    def _drag_started(self, j):
        self._drag_gesture = C.new_gesture("drag")
        self._drag_last = None
        self._guard(self.session.select, j)

    def _dragged(self, j, xyz):
        """Live IK preview: each step is pushed with one gesture token, merged into one undo
        step; a hand or foot shows its elbow/knee circle and the feasible arcs. An unreachable
        goal gets the quick near pose while the mouse moves (the full one on release)."""
        goal = [float(v) for v in xyz]
        cmd = self.push(lambda: C.PositionJoint(self.session, j, goal, best_effort=True, gesture=self._drag_gesture,
                                                show_swivel=True, quick=True), quiet=True)
        self._drag_last = cmd
        self._guard(self.canvas.set_swivel, cmd.circle if cmd is not None else None)

    def _drag_finished(self, j, xyz):
        last, self._drag_last = getattr(self, "_drag_last", None), None
        if last is not None and not last.result.reached:
            # the goal the drag ended on was out of reach: solve it in full (the nearest pose),
            # still inside the gesture's one undo step, and keep saying why it stops there
            goal = [float(v) for v in last.goal]
            final = self.push(lambda: C.PositionJoint(self.session, j, goal, best_effort=True,
                                                      gesture=self._drag_gesture), quiet=True)
            last = final or last
        self._drag_gesture = None
        self._guard(lambda: self.canvas.set_swivel(None))
        info = self.session.joint_info(j)
        x, y, z = info["position"]
        if last is not None and not last.result.reached:
            self.say(f"{info['name']} stops at ({x:.1f}, {y:.1f}, {z:.1f}), {last.result.distance:.3g} cm from the "
                     f"goal: {last.result.reason}", "warning")
        else:
            self.say(f"{info['name']} at ({x:.1f}, {y:.1f}, {z:.1f})")

    def _cursor_moved(self, xyz):
        x, y, z = (float(v) for v in xyz)
        self.message_bar.show_message(f"cursor ({x:.1f}, {y:.1f}, {z:.1f}) cm")

    # --- for --screenshot ------------------------------------------------------------------------
    def save_screenshot(self, path) -> None:
        """The window as a picture, encoded by the file's suffix (PNG by default) and written
        atomically: a failed write leaves no half picture and the old file whole."""
        from PySide6.QtCore import QBuffer, QByteArray, QIODevice

        from aohm.io.atomic import write_atomic

        QApplication.processEvents()
        img = self.grab()
        data = QByteArray()
        buf = QBuffer(data)
        buf.open(QIODevice.WriteOnly)
        fmt = Path(path).suffix.lstrip(".").upper() or "PNG"
        ok = img.save(buf, fmt)
        buf.close()
        if not ok:
            raise AohmError(f"{path}: could not encode the screenshot as {fmt}")
        write_atomic(path, bytes(data.data()))

