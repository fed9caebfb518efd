"""The main window (thesis section 4.2, Appendix B): the message panel on top, the control
panel with its three modes on the left, the canvas showing the figure, and a timeline below.

Every function is a QAction shared by the menus and the panel buttons (:mod:`window_actions`);
the functions live in the window's parts, one room each: files (:mod:`file_operations`),
frames (:mod:`frame_operations`), the film (:mod:`film_operations`), the views
(:mod:`view_operations`), joint positioning (:mod:`positioning`), menu commands
(:mod:`menu_commands`) and DEFINE-COM (:mod:`recording_panel`); playback and the canvas
following the session are :mod:`playback`'s. Every edit goes through a command of
:mod:`aohm.editor.commands` on the QUndoStack (:meth:`MainWindow.push`); the window computes
no kinematics. Errors a person can cause are shown in the message bar, never as tracebacks.
Without OpenGL the canvas stays blank and the message bar says why (the canvas's
``gl_error``); the editor still works.
"""

from __future__ import annotations

import logging
from pathlib import Path

from PySide6.QtCore import QBuffer, QByteArray, QIODevice, Qt, QTimer
from PySide6.QtGui import QAction, QKeySequence, QUndoStack
from PySide6.QtWidgets import QApplication, QMainWindow, QSplitter, QVBoxLayout, QWidget

from aohm.editor import commands as C
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.io import atomic
from aohm.ui import (
    autosave,
    curves,
    dope_sheet,
    envelope_menu,
    follow,
    layers_panel,
    pins_ui,
    pose_actions,
    window_actions,
)
from aohm.ui.docks import keep_views_size
from aohm.ui.canvas import FigureCanvas
from aohm.ui.file_operations import FileOperations
from aohm.ui.film_operations import FilmOperations
from aohm.ui.frame_operations import FrameOperations
from aohm.ui.handle_drags import HandleDrags
from aohm.ui.menu_commands import MenuCommands
from aohm.ui.message_bar import MessageBar
from aohm.ui.panel import ControlPanel
from aohm.ui.positioning import Positioning
from aohm.ui.recording_panel import RecordingPanel
from aohm.ui.timeline import Timeline
from aohm.ui.undo import EditorUndoCommand, undo_keys_to_window
from aohm.ui.view_operations import ViewOperations

log = logging.getLogger(__name__)


class MainWindow(QMainWindow):
    def __init__(self, session: Session | None = None):
        super().__init__()
        self.session = session or Session()
        self.session.keep_support = True  # posing keeps the feet on the floor (Motion → Keep support)
        self.undo_stack = QUndoStack(self)
        self.actions: dict[str, QAction] = {}
        self.files = FileOperations(self)
        self.frames = FrameOperations(self)
        self.film_operations = FilmOperations(self)
        self.view_operations = ViewOperations(self)  # the View menu's handlers (canvas.views: the viewports)
        self.positioning = Positioning(self)
        self.handle_drags = HandleDrags(self)
        self.menu_commands = MenuCommands(self)
        self.recording_panel = RecordingPanel(self)
        window_actions.make_actions(self)
        self.message_bar = MessageBar(self.session)
        self.panel = ControlPanel(self.session, self.actions)
        self.canvas = FigureCanvas()
        self.canvas.drawFailed.connect(lambda text: self.say(f"the 3-D view cannot draw: {text}", "error"))
        self.timeline = Timeline(self.session)
        self.timeline.on_error = lambda text: self.say(text, "error")
        follow.follow_timeline(self)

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
        window_actions.make_menus(self)
        window_actions.make_history_dock(self)
        pose_actions.install(self)  # copy / paste / mirror pose (Edit menu)
        envelope_menu.install(self)  # reach envelope toggles (View menu)
        # the curve editor and the dope sheet: tabs of one bottom dock strip that grows the
        # window rather than the 3-D views giving way
        curve_dock, dope_dock = curves.install(self), dope_sheet.install(self)
        self.tabifyDockWidget(curve_dock, dope_dock)
        keep_views_size(self, (curve_dock, dope_dock))
        autosave.install(self)  # autosave, recovery offer, changed-on-disk check
        layers_panel.install(self)  # animation layers, the active layer
        pins_ui.install(self)  # pins: the shortcut, the marks in the views
        self.undo_keys = undo_keys_to_window(self)  # Ctrl+Z in a spin box undoes the window's edit

        self.panel.joint_editor.rotate.connect(self.frames.rotate)
        self.panel.joint_editor.gesture_started.connect(lambda: self.session.begin_gesture())
        self.panel.joint_editor.gesture_ended.connect(lambda: self._guard(self.session.settle))
        # the panel follows the active joint; choosing another joint there selects it alone
        self.panel.joint_editor.joint_chosen.connect(
            lambda j: None if j == self.session.selected else self.session.select(j)
        )
        self.panel.translate_editor.translate.connect(
            lambda xyz: self.push(lambda: C.TranslateBody(self.session, to=xyz))
        )
        ev = self.session.events
        ev.film.connect(self._title)
        ev.path.connect(self._title)
        ev.modified.connect(self._title)
        follow.follow_session(self)
        self.positioning.connect_canvas()
        self.handle_drags.connect_canvas()
        self._title()
        self.setAcceptDrops(True)
        self.frames.connect_timeline()
        self.resize(1360, 860)
        self.say("Ready. Frame mode: choose a joint and rotate it; Ctrl+Z undoes.")

    # --- what every part uses ------------------------------------------------------------------
    def _act(self, name, text, slot=None, shortcut=None, tip=None, checkable=False):
        """A QAction in ``self.actions``; its slot runs guarded (errors become messages)."""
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
            panel = getattr(self, "layers_panel", None)
            if panel is not None:  # with a layer active, a pose edit keys that layer
                command = panel.route(command)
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
        if self.recording_panel.active and isinstance(command, C.PoseEdit):
            self.recording_panel.record(command)
        return command

    def _undone_or_redone(self, what: str, index: int) -> None:
        """After an undo or redo the camera stays where the animator put it (framing the whole
        film after every undo of a film edit made all four views jump); only a figure that is
        now out of every view — the film before an import far away — is framed again."""
        self.say(what)
        self._guard(self._keep_in_sight)

    def _keep_in_sight(self) -> None:
        if not self.canvas.figure_in_view():
            self.canvas.frame_film()

    # --- what scripts and the command line call ------------------------------------------------
    def open_path(self, path) -> bool:
        """LOAD-FILM of ``path``: :meth:`FileOperations.open_path`."""
        return self.files.open_path(path)

    def import_path(self, path, where: str | None = None):
        """Import BVH of ``path`` (``where``: new, append, insert; None asks)."""
        return self.files.import_path(path, where)

    def rotate(self, joint: int, dof: int, value: float, gesture=None):
        """The panel's rotation of one degree of freedom: :meth:`FrameOperations.rotate`."""
        return self.frames.rotate(joint, dof, value, gesture)

    # --- the window itself ------------------------------------------------------------------------
    def _title(self, *_):
        self.setWindowTitle(f"AOHM — {self.session.name}{' *' if self.session.modified else ''}")

    def closeEvent(self, event):
        self.timeline.set_playing(False)
        if self.files.may_discard():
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
        if paths and self.files.may_discard():
            self.open_path(paths[0])
            e.acceptProposedAction()

    # --- for --screenshot ------------------------------------------------------------------------
    def save_screenshot(self, path) -> None:
        """The window as a picture, encoded by the file's suffix (PNG by default) and written
        atomically: a failed write leaves no half picture and the old file whole."""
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
        atomic.write_atomic(path, bytes(data.data()))
