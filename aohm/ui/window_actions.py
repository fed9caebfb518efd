"""The window's actions and menus (Appendix B): one QAction per function, shared by the menus,
the control panel's buttons and the timeline's right-click menu; the menu bar; the undo
history dock; the help texts. The actions call the window's parts (files, frames, film,
views, positioning, menu commands, recording panel)."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QActionGroup, QKeySequence
from PySide6.QtWidgets import QDockWidget, QUndoView

from aohm.ui import dialogs
from aohm.ui.panel import ControlPanel

HELP_KEYS = """<h3>Canvas</h3>
<ul><li><b>click a joint</b>: select it (its θ φ ψ appear in the Frame panel)</li>
<li><b>drag a joint</b>: joint positioning — the limb follows, within its limits; one undo step per drag</li>
<li><b>Shift-click a joint</b>: add it to the selection (or take it out); <b>Shift-drag empty space</b>: add the
joints in the box. Key (Shift+K), copy, mirror (Ctrl+Shift+M) and turn take the whole selection</li>
<li><b>drag a ring</b> of the selected joint: turn it about that axis, one ring per degree of freedom, within its
limits; <b>drag an arrow</b> of the body (select the WAIST): move it along that axis. Esc during a drag puts it back</li>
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
<tr><td>R, G</td><td>turn the selected joint / move the body with the pointer (R again: next axis; X, Y, Z: one
axis); click or Enter keeps, Esc or right click puts back</td></tr>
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


def make_actions(w) -> None:
    """Every function of the window as a QAction in ``w.actions`` (the menus and the panel's
    buttons share them)."""
    A = w._act
    files, frames, film, views = w.files, w.frames, w.film_operations, w.view_operations
    positioning, menus = w.positioning, w.menu_commands
    # main mode
    A(
        "set_view",
        "SET-VIEW",
        views.toggle_multi_view,
        tip="switch between the multi-view (front, side, top, isometric) and a single view",
    )
    A("scale", "SCALE…", views.ask_scale, tip="scale the views by a percentage of the present scale")
    A("frame_mode", "FRAME", lambda: w.panel.set_mode(ControlPanel.FRAME), tip="frame mode: edit a frame")
    A("film_mode", "FILM", lambda: w.panel.set_mode(ControlPanel.FILM), tip="film mode: play, interpolate, save, load")
    A("start", "START", frames.init_frame, tip="bring the figure to the initial orientation (INIT-FRAME)")
    A("quit", "QUIT", w.close, "Ctrl+Q", tip="quit AOHM (asks to save unsaved changes)")
    A("return", "RETURN", lambda: w.panel.set_mode(ControlPanel.MAIN), tip="back to the main mode")
    # frame mode
    A("init_frame", "INIT-FRAME", frames.init_frame, tip="the standard initial orientation")
    A(
        "save_frame",
        "SAVE-FRAME",
        frames.save_frame,
        "Ctrl+Return",
        tip="save the pose as a new frame after the last one",
    )
    A("load_frame", "LOAD-FRAME…", frames.load_frame, "Ctrl+G", tip="go to a frame by its number")
    A("insert_frame", "INSERT…", frames.insert_frame, tip="insert the pose as a new frame at a chosen number")
    A("copy_frame", "COPY…", frames.copy_frame, tip="copy one frame onto another")
    A("delete_frame", "DELETE…", frames.delete_frames, tip="delete frames (asks for confirmation)")
    A("set_key", "KEY ◆", frames.toggle_key, "K", tip="mark or unmark this frame as a key-frame")
    A("info", "INFO…", frames.show_info, "Ctrl+I", tip="joint parameters: coordinates and degrees of freedom")
    A(
        "position",
        "POSITION…",
        positioning.position_dialog,
        "Ctrl+P",
        tip="put a joint at a 3-D goal — the 3-D cursor's, when it is shown (the angles are solved)",
    )
    A(
        "cursor",
        "3-D CURSOR",
        positioning.show_cursor,
        "C",
        checkable=True,
        tip="show the 3-D cursor at the selected joint; drag on empty canvas to move it in its plane",
    )
    A(
        "cursor_plane",
        "CURSOR PLANE",
        positioning.cycle_cursor_plane,
        "Shift+C",
        tip="the plane the cursor moves in: X-Y → Y-Z → Z-X",
    )
    A("do_com", "DO-COM…", menus.do_com, tip="apply a menu command (STEP-RIGHT, ...)")
    A("change_par", "CHANGE-PAR…", menus.change_parameters, tip="change the parameters of a menu command")
    A(
        "define_com",
        "DEFINE-COM",
        w.recording_panel.toggled,
        checkable=True,
        tip="record what you do as a new menu command (press again: DONE)",
    )
    A("del_com", "DEL-COM…", menus.delete_command, tip="remove one of your own menu commands")
    A("walk", "WALK…", film.walk, tip="plan a walking film (goal-directed)")
    A("first_frame", "First frame", lambda: frames.go(1), "Ctrl+Home")
    A("prev_frame", "Previous frame", lambda: w.session.step(-1), ["Alt+Left", "PgUp"])
    A("next_frame", "Next frame", lambda: w.session.step(1), ["Alt+Right", "PgDown"])
    A("last_frame", "Last frame", lambda: frames.go(len(w.session.film)), "Ctrl+End")
    # film mode
    A("init_film", "INIT-FILM", film.init_film, "Ctrl+N", tip="a new film of one frame in the initial orientation")
    A(
        "animate",
        "ANIMATE",
        lambda on: w.timeline.set_playing(on),
        "Space",
        checkable=True,
        tip="play / stop the film at its frame rate",
    )
    A("frame_rate", "Frame rate…", film.ask_frame_rate, tip="the film's frames per second")
    A("interpolate", "INTER-POL…", film.interpolate, tip="compute inbetweens between the key-frames")
    A(
        "flight",
        "Gap in the air",
        film.toggle_flight,
        tip="the gap at this frame in the air (the body follows gravity from take-off to landing) or on the ground",
    )
    A(
        "fly",
        "FLY",
        film.fly,
        tip="every flight follows gravity: the take-off and landing become keys, the keys "
        "in the air move onto the parabola",
    )
    A(
        "fly_keep",
        "FLY keeping keys",
        lambda: film.fly(keep_keys=True),
        tip="every flight follows gravity: the keys in the air stay, the flight's time is adjusted to them",
    )
    A(
        "reduce_keys",
        "Reduce keys…",
        film.reduce_keys,
        tip="keep as few key-frames as the inbetweens need to stay within a tolerance of every frame (a capture)",
    )
    A("bake", "Bake", film.bake, tip="make every frame a key holding the pose it shows (dense frames for other tools)")
    A(
        "key_changed",
        "Key changed joints",
        lambda on: setattr(w.session, "key_changed_only", on),
        "Alt+K",
        checkable=True,
        tip="an edit of an inbetween keys only the joints it changes, on their own timing "
        "(off: the frame becomes a whole key)",
    )
    A(
        "key_joint",
        "Key selected joints",
        film.key_selected_joint,
        "Shift+K",
        tip="key the selected joints at this frame as they are now; the other joints keep their own keys",
    )
    A(
        "turn_modal",
        "Rotate selected joint",
        lambda: w.canvas.start_modal("rotate") or w.say("select a joint to turn first (click it in a view)", "warning"),
        "R",
        tip="turn the selected joints with the pointer about the axis facing you (R again: the next axis); "
        "click or Enter keeps it, Esc puts it back",
    )
    A(
        "move_modal",
        "Move body",
        lambda: w.canvas.start_modal("move"),
        "G",
        tip="move the body with the pointer in the view's plane (X, Y, Z: along that axis only); "
        "click or Enter keeps it, Esc puts it back",
    )
    A(
        "handles",
        "Handles",
        lambda on: w.canvas.set_handles(on),
        checkable=True,
        tip="rotate rings on the selected joint, move arrows on the body",
    )
    w.actions["handles"].setChecked(True)
    A(
        "spread_edit",
        "Spread last edit…",
        film.spread_edit,
        tip="the last pose edit as a layer over the selected frames, blended in and out (no pop on a capture)",
    )
    A("save_film", "SAVE-FILM", files.save_film, "Ctrl+S", tip="save the film")
    A("save_film_as", "SAVE-FILM AS…", files.save_film_as, "Ctrl+Shift+S", tip="save the film under a new name")
    A("load_film", "LOAD-FILM…", files.load_film, "Ctrl+O", tip="open a film, a figure file or a BVH capture")
    A("import_bvh", "Import BVH…", files.import_bvh, tip="open a BVH motion capture as a film")
    A("export_bvh", "Export BVH…", files.export_bvh, tip="write the film as BVH for Blender and other tools")
    A("load_raster", "LOAD-RASTER…", files.load_raster, tip="play back a raster film (PNG folder, GIF, MP4)")
    A(
        "export_images",
        "Export images/video…",
        files.export_images,
        tip="render the film to PNG, a numbered PNG folder, GIF or MP4 (raster film)",
    )
    A("inv_pers", "INV-PERS", lambda: views.set_perspective(False), tip="parallel projection")
    A("perspect", "PERSPECT", lambda: views.set_perspective(True), tip="perspective projection")
    # view
    group = QActionGroup(w)
    for key, label, sc in (
        ("quad", "Multi-view", "Ctrl+5"),
        ("front", "Front", "Ctrl+1"),
        ("side", "Side", "Ctrl+2"),
        ("top", "Top", "Ctrl+3"),
        ("iso", "Isometric", "Ctrl+4"),
    ):
        a = A(
            f"view_{key}",
            label,
            lambda on, k=key: views.set_layout(k),
            sc,
            checkable=True,
            tip=f"{label} view" if key != "quad" else "front, side, top and isometric views at once",
        )
        group.addAction(a)
    w.actions["view_quad"].setChecked(True)
    A(
        "perspective",
        "Perspective",
        lambda on: views.set_perspective(on),
        "P",
        checkable=True,
        tip="perspective (on) or parallel (off) projection",
    )
    A(
        "onion",
        "Onion skin",
        lambda on: w.canvas.set_onion(on),
        "O",
        checkable=True,
        tip="show the neighbouring frames faintly",
    )
    A(
        "show_path",
        "Joint path",
        lambda on: w.canvas.set_path_joint(w.session.selected if on else None),
        checkable=True,
        tip="show the selected joint's path through the film",
    )
    A("frame_figure", "Frame figure", lambda: w.canvas.frame_figure(), "F", tip="fit the figure in the views")
    A(
        "frame_film",
        "Frame whole film",
        lambda: w.canvas.frame_film(),
        "Shift+F",
        tip="fit every frame of the film in the views (a walk's whole path); the framing after "
        "open, import and WALK (undo and redo keep the camera)",
    )
    A(
        "solid",
        "Shaded solid",
        lambda on: w.canvas.set_solid(on),
        checkable=True,
        tip="the figure as lit solid boxes (as Blender's solid view) instead of the wire-frame",
    )
    A(
        "xray",
        "X-ray",
        lambda on: views.xray(on),
        "Alt+Z",
        checkable=True,
        tip="see through the solid boxes, their edges drawn over them",
    )
    A(
        "follow",
        "Follow the body",
        lambda on: w.canvas.set_follow(on),
        checkable=True,
        tip="keep the body where it is in every view while the film plays (framed on the figure)",
    )
    A(
        "keep_support",
        "Keep support",
        lambda on: setattr(w.session, "keep_support", bool(on)),
        checkable=True,
        tip="posing keeps the body on what holds it up: bending a knee brings the body down instead of "
        "pushing the foot through the floor; off: a free body, moved only when you move it",
    )
    w.actions["keep_support"].setChecked(bool(getattr(w.session, "keep_support", False)))
    A(
        "balance",
        "Centre of mass",
        lambda on: w.canvas.set_balance(on),
        checkable=True,
        tip="show the centre of mass (green in balance, red out of it), its floor point and the support polygon",
    )
    A("help_keys", "Mouse and keys", lambda: dialogs.show_text(w, "Mouse and keys", HELP_KEYS), "F1")
    A("about", "About AOHM", lambda: dialogs.show_text(w, "About AOHM", ABOUT))
    # edit
    undo = w.undo_stack.createUndoAction(w, "Undo")
    undo.setShortcuts([QKeySequence("Ctrl+Z")])
    redo = w.undo_stack.createRedoAction(w, "Redo")
    redo.setShortcuts([QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")])
    w.actions["undo"], w.actions["redo"] = undo, redo
    undo.triggered.connect(lambda: w._undone_or_redone("undone", w.undo_stack.index()))
    redo.triggered.connect(lambda: w._undone_or_redone("redone", w.undo_stack.index() - 1))


def make_menus(w) -> None:
    mb = w.menuBar()

    def menu(title, names):
        m = mb.addMenu(title)
        for n in names:
            if n is None:
                m.addSeparator()
            else:
                m.addAction(w.actions[n])
        return m

    menu(
        "&File",
        [
            "init_film",
            "load_film",
            "save_film",
            "save_film_as",
            None,
            "import_bvh",
            "export_bvh",
            "export_images",
            "load_raster",
            None,
            "quit",
        ],
    )
    w.edit_menu = menu("&Edit", ["undo", "redo"])
    menu(
        "F&rame",
        [
            "init_frame",
            "save_frame",
            "load_frame",
            "insert_frame",
            "copy_frame",
            "delete_frame",
            "set_key",
            "key_changed",
            "key_joint",
            None,
            "first_frame",
            "prev_frame",
            "next_frame",
            "last_frame",
            None,
            "info",
        ],
    )
    menu(
        "&Motion",
        [
            "turn_modal",
            "move_modal",
            None,
            "position",
            "cursor",
            "cursor_plane",
            "keep_support",
            None,
            "do_com",
            "change_par",
            "define_com",
            "del_com",
            None,
            "walk",
        ],
    )
    menu(
        "F&ilm",
        [
            "animate",
            "interpolate",
            "reduce_keys",
            "bake",
            "spread_edit",
            "frame_rate",
            None,
            "flight",
            "fly",
            "fly_keep",
        ],
    )
    menu(
        "&View",
        [
            "view_quad",
            "view_front",
            "view_side",
            "view_top",
            "view_iso",
            None,
            "set_view",
            "perspective",
            "scale",
            "onion",
            "show_path",
            "frame_figure",
            "frame_film",
            "follow",
            None,
            "handles",
            "solid",
            "xray",
            "balance",
        ],
    )
    menu("&Help", ["help_keys", "about"])


def make_history_dock(w) -> None:
    """Edit → History: the undo stack as a list (hidden until asked for)."""
    dock = QDockWidget("History", w)
    dock.setObjectName("historyDock")
    dock.setWidget(QUndoView(w.undo_stack))
    w.addDockWidget(Qt.RightDockWidgetArea, dock)
    dock.hide()
    w.edit_menu.addSeparator()
    w.edit_menu.addAction(dock.toggleViewAction())
