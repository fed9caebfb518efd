"""The figure on screen: a widget showing the pictures of the Qt-free renderer of
``aohm.render``, drawn off screen (the shared EGL context of ``aohm.render.offscreen``).

Mouse, as a desktop 3-D editor does it: left-drag on a joint drags it (the canvas only reports
the goal, in the view's plane through the joint; the editor solves the positioning), a click
on a joint selects it, left-drag on empty space orbits the free view (ISOMETRIC in the
multi-view, or the single view) and pans the fixed ones, right or middle drag pans, the wheel
zooms. In positioning mode (a 3-D cursor is shown) a left-drag on empty space moves the cursor
in its active plane (thesis App. B, POSITION: the X-Y, Y-Z and Z-X modes).
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QCoreApplication, QEvent, QPointF, QRect, Qt, Signal
from PySide6.QtGui import QColor, QImage, QPainter, QRegion
from PySide6.QtWidgets import QWidget

from aohm.io.figure import default_skeleton
from aohm.model.pose import Pose
from aohm.render.offscreen import RenderError, standalone_context
from aohm.render.overlays import PLANES, plane_normal
from aohm.render.readback import PictureReader
from aohm.render.renderer import FigureRenderer
from aohm.render.scene import Scene
from aohm.render.views import Views

PICK_RADIUS = 9.0   # pixels from a joint's centre that still grab it
PRESENT = QEvent.Type(QEvent.registerEventType())   # "draw what changed" (posted by update())
CLICK_SLOP = 3.0    # pixels of motion below which press + release is a click


class FigureCanvas(QWidget):
    jointDragStarted = Signal(int)
    jointDragged = Signal(int, object)
    jointDragFinished = Signal(int, object)
    jointClicked = Signal(int)
    cursorMoved = Signal(object)
    #: the picture could not be drawn or read back: the message (the window says it)
    drawFailed = Signal(str)

    def __init__(self, parent=None, skeleton=None, theme: str = "dark"):
        super().__init__(parent)
        # the picture is drawn off screen (EGL) and painted as an image: a QOpenGLWidget makes
        # Qt compose the whole window through OpenGL on every frame, which on software GL
        # (llvmpipe under Xvfb) cost 20 ms at 1400×900 against 2 for this copy
        self.setAttribute(Qt.WA_OpaquePaintEvent)
        self.setAttribute(Qt.WA_NoSystemBackground)
        self._fbo = None
        self._colour = None
        self._depth = None
        self._picture = None       # (pixels, width, height) of the last picture: (H, W, 4) uint8, top row first
        self._image = None         # a QImage over those pixels (no copy)
        self._reader = None
        self._stale = True         # the scene changed since the picture was drawn
        # what changed is drawn once, after every change of the event that caused it (a pose,
        # the selection, the swivel circle) has come in: by an event posted at high priority,
        # so it is drawn before Qt's pending repaint of the other widgets (the panel, the
        # message bar) and the canvas's rectangles are painted and sent with theirs, in one go
        self._present_posted = False
        if skeleton is None:
            skeleton = default_skeleton()
        self.scene = Scene(skeleton, theme)
        self.views = Views("quad")
        self._ctx = None
        self._renderer = None
        self._framed = False
        self._drag = None          # what the left button is doing: dict
        self._last = None          # last mouse position (device pixels) for orbit/pan
        self.gl_error: str | None = None
        #: pictures painted so far, and a callable run after each (``aohm bench ui`` waits on it)
        self.paint_count = 0
        self.after_paint = None
        self.setMinimumSize(160, 120)
        self.setFocusPolicy(Qt.StrongFocus)

    # --- what to show ----------------------------------------------------------------------
    def update(self, *args) -> None:
        """Something shown changed (with no arguments; with a rectangle or region, Qt's own
        repaint of it): it is drawn once, on the next pass of the event loop."""
        if args:
            super().update(*args)
            return
        self._stale = True
        if not self._present_posted:
            self._present_posted = True
            QCoreApplication.postEvent(self, QEvent(PRESENT), Qt.HighEventPriority.value)

    def customEvent(self, event) -> None:
        if event.type() == PRESENT:
            self._present()

    def _present(self) -> None:
        """Draw what changed and have Qt paint those rectangles (the whole widget when all)."""
        self._present_posted = False
        if self._stale and self.isVisible():
            self._repaint_rects(self._render())

    def _repaint_rects(self, rects, covered=None) -> None:
        """Have Qt paint the GL rectangles ``rects`` drawn (None: all; []: nothing changed),
        but for what the paint under way (``covered``) paints anyway."""
        if covered is not None:
            if rects is None or self._picture is None:
                region = QRegion(self.rect())
            else:
                region = QRegion()
                for rect in self._widget_rects(rects):
                    region = region.united(rect)
            left = region.subtracted(covered)
            if not left.isEmpty():
                super().update(left)
            return
        if rects is None or self._picture is None:
            super().update()
            return
        if not rects:   # nothing visible changed: one pixel, so a picture still follows the change
            super().update(QRect(0, 0, 1, 1))
            return
        for rect in self._widget_rects(rects):
            super().update(rect)

    def _widget_rects(self, rects) -> list:
        """GL rectangles of the picture (rows from the bottom, device pixels) as widget ones."""
        r = self.devicePixelRatioF()
        height = self._picture[2]
        out = []
        for x, y, w, h in rects:
            top = height - y - h
            x0, y0 = int(np.floor(x / r)), int(np.floor(top / r))
            out.append(QRect(x0, y0, int(np.ceil((x + w) / r)) - x0, int(np.ceil((top + h) / r)) - y0))
        return out

    def set_skeleton(self, skeleton) -> None:
        if skeleton is not self.scene.skeleton:
            self.scene = _rebuilt(self.scene, skeleton)
            self._framed = False
        self.update()

    def set_pose(self, pose: Pose | None) -> None:
        self.scene.set_pose(pose)
        self.update()

    def set_film(self, film, current: int = 1, revision=None, pose=None) -> None:
        """Show frame ``current`` (1-based) of the film; the film also feeds the onion skin and
        motion paths. A later :meth:`set_pose` shows an edited pose in its place. The camera
        does not move: call :meth:`frame_figure` to fit a newly loaded film."""
        if film is not None and film.skeleton is not self.scene.skeleton:
            self.set_skeleton(film.skeleton)
        # the camera stays where the animator put it (undo and redo replace the film object);
        # a new figure is framed automatically, a new film by frame_figure()
        self.scene.set_film(film, current, revision, pose)
        self.update()

    def set_current(self, current: int) -> None:
        """Step to frame ``current`` (1-based) of the film shown: the film's forward kinematics
        stays cached while its arrays are unchanged, so onion skin costs its few frames per
        step, not the whole film."""
        self.scene.set_current(current)
        self.update()

    def set_layout(self, name: str) -> None:
        self.views.set_layout(name)
        self._framed = False  # a new layout needs its own fit
        self.update()

    def set_perspective(self, on: bool) -> None:
        self.views.set_perspective(on)
        self.update()

    def set_scale(self, percent: float) -> None:
        self.views.set_scale(percent)
        self.update()

    def scale_by(self, percent: float) -> None:
        """SCALE: a percentage of the present scale (ViewError outside 1 to 10000 %)."""
        self.views.scale_by(percent)
        self.update()

    def set_solid(self, on: bool) -> None:
        """Shaded solid boxes (as Blender's solid view) instead of the thesis's wire-frame."""
        self.scene.solid = bool(on)
        self.update()

    def set_balance(self, on: bool) -> None:
        """The centre of mass, its floor point and the support polygon."""
        self.scene.balance = bool(on)
        self.update()

    def set_xray(self, on: bool) -> None:
        """X-ray: the solid boxes see-through, with their edges drawn over them."""
        self.scene.xray = bool(on)
        self.update()

    def set_selected_joint(self, index) -> None:
        self.scene.selected = None if index is None else int(index)
        self.update()

    def set_onion(self, on: bool, before: int = 3, after: int = 3) -> None:
        self.scene.onion = bool(on)
        self.scene.onion_before, self.scene.onion_after = int(before), int(after)
        self.update()

    def set_path_joint(self, index) -> None:
        self.scene.path_joint = None if index is None else int(index)
        self.update()

    def set_cursor(self, xyz, plane: str = "xy") -> None:
        self.scene.set_cursor(xyz, plane)
        self.update()

    def cycle_cursor_plane(self) -> str:
        """X-Y → Y-Z → Z-X → X-Y (docs/design.md section 3); returns the new plane."""
        plane = PLANES[(PLANES.index(self.scene.cursor_plane) + 1) % len(PLANES)]
        self.scene.cursor_plane = plane
        self.update()
        return plane

    def set_swivel(self, swivel_circle) -> None:
        self.scene.swivel = swivel_circle
        self.update()

    def frame_figure(self) -> None:
        """Fit the figure in its current pose in the views (on a long walk the whole path
        would leave it tiny: :meth:`frame_film` fits that)."""
        self._frame(whole_film=False)

    def frame_film(self) -> None:
        """Fit every frame of the film: the whole motion in a still camera."""
        self._frame(whole_film=True)

    def _frame(self, whole_film: bool) -> None:
        w, h = self._device_size()
        self.views.frame(self.scene.bounds_points(whole_film=whole_film), w, h)
        self._framed = True
        self._follow_offsets()
        self.update()

    def figure_in_view(self) -> bool:
        """Is any joint of the figure on show inside any view? (Undo keeps the camera while it
        is: only a figure the animator would have lost from sight is framed again.)"""
        w, h = self._device_size()
        pts = self.scene.posed.positions
        for name, vp in self.views.viewports(w, h):
            px = self.views.cameras[name].project(pts, vp)
            x, y = px[:, 0], px[:, 1]
            if ((x >= vp[0]) & (x <= vp[0] + vp[2]) & (y >= vp[1]) & (y <= vp[1] + vp[3])).any():
                return True
        return False

    # --- follow the body -------------------------------------------------------------------
    def set_follow(self, on: bool) -> None:
        """Follow the body: every view keeps the root where it is now on the screen while the
        film plays (a walk or a capture that travels stays in view, framed on the figure)."""
        self._follow = bool(on)
        if self._follow:
            self.frame_figure()
        self._follow_offsets()
        self.update()

    @property
    def following(self) -> bool:
        return getattr(self, "_follow", False)

    def _follow_offsets(self) -> None:
        root = self.scene.posed.positions[0]
        self._offsets = {n: np.asarray(c.target, float) - root for n, c in self.views.cameras.items()}

    def _keep_following(self) -> None:
        if not self.following or not getattr(self, "_offsets", None):
            return
        if self._drag is not None and self._drag["kind"] == "joint":
            # a joint drag reads the goal through the camera: a camera that followed the body
            # it moves fed the move back (the WAIST ran 65 cm through the floor for 25 px);
            # the views stay still during the drag and follow from where it ends
            return
        root = self.scene.posed.positions[0]
        if not np.isfinite(root).all():
            return
        for n, c in self.views.cameras.items():
            c.target = root + self._offsets[n]

    def grab_image(self) -> np.ndarray:
        """The canvas as (H, W, 3) uint8, row 0 at the top (what has changed drawn now)."""
        self._repaint_rects(self._render())   # what was drawn goes to the screen too
        if self._picture is None:
            w, h = self._device_size()
            return np.zeros((h, w, 3), np.uint8)
        return self._picture[0][:, :, :3].copy()

    # --- GL --------------------------------------------------------------------------------
    def _ensure_renderer(self) -> bool:
        if self._renderer is not None:
            return True
        if self.gl_error is not None:
            return False
        try:
            self._ctx = standalone_context()
            with self._ctx:
                self._renderer = FigureRenderer(self._ctx)
        except Exception as e:  # keep the editor usable: the canvas says why it is blank
            self._ctx, self._renderer = None, None
            self.gl_error = f"OpenGL 3.3 is not available: {e}"
            return False
        return True

    def _render(self):
        """Draw what changed into the off-screen picture (at device pixels) and read it back;
        returns the GL rectangles drawn (x, y, w, h; rows from the bottom), None for all."""
        self._stale = False
        if not self._ensure_renderer():
            return None
        w, h = self._device_size()
        if not self._framed:
            # a new figure or layout: the whole film in view (a walk is not cut off)
            self.views.frame(self.scene.bounds_points(whole_film=True), w, h)
            self._framed = True
            self._follow_offsets()
        self._keep_following()
        ctx = self._ctx
        with ctx:
            fresh = self._fbo is None or self._fbo.size != (w, h) or self._picture is None
            if self._fbo is None or self._fbo.size != (w, h):
                if self._fbo is not None:
                    self._fbo.release()
                    self._colour.release()
                    self._depth.release()
                self._colour = ctx.renderbuffer((w, h), 4)
                self._depth = ctx.depth_renderbuffer((w, h))   # for the shaded solid mode
                self._fbo = ctx.framebuffer(color_attachments=[self._colour], depth_attachment=self._depth)
            if self._picture is None or self._picture[1:] != (w, h):
                pixels = np.zeros((h, w, 4), np.uint8)
                self._picture = (pixels, w, h)
                self._image = QImage(pixels.data, w, h, 4 * w, QImage.Format_RGBX8888)
            if self._reader is None:
                self._reader = PictureReader(ctx)
            self._fbo.use()
            # a framebuffer just made holds nothing yet: the first picture in it is a full one
            rects = self._renderer.draw(self.scene, self.views, w, h, self._fbo, partial=not fresh)
            try:
                self._reader.read(self._fbo, self._picture[0], rects)  # waits for the picture
            except RenderError as e:
                # a GL error in the readback: said (once), not raised into Qt's paint; the picture
                # may be half read, so the next one, after the next change, is drawn and read whole
                self._picture = self._image = None
                said, self.gl_error = self.gl_error, str(e)
                if said != self.gl_error:
                    self.drawFailed.emit(self.gl_error)
                return None
        self.gl_error = None
        return rects

    def paintEvent(self, event) -> None:
        failed = self._picture is None and self._renderer is not None and self.gl_error is not None
        if self._stale or (self._picture is None and not failed) or (
                self._picture is not None and self._picture[1:] != self._device_size()):
            # Qt asks before the change was drawn (shown, resized, repaint()): draw it now, and
            # have the part drawn that this paint does not cover painted too
            self._repaint_rects(self._render(), covered=event.region())
        p = QPainter(self)
        if self._picture is None:
            p.fillRect(self.rect(), QColor(30, 33, 38))
            p.setPen(QColor(220, 220, 220))
            p.drawText(self.rect(), Qt.AlignCenter, self.gl_error or "")
            p.end()
            return
        img = self._image
        r = self.devicePixelRatioF()
        img.setDevicePixelRatio(r)
        # only what Qt asks for: the rectangles drawn anew (the pixels are rows from the top,
        # read so by the PictureReader: no flip, no conversion but Qt's own to the screen)
        for rect in event.region():
            p.drawImage(rect, img, QRect(int(rect.x() * r), int(rect.y() * r),
                                         int(np.ceil(rect.width() * r)), int(np.ceil(rect.height() * r))))
        p.end()
        self.paint_count += 1
        if self.after_paint is not None:
            self.after_paint(self)

    def paintGL(self) -> None:
        """The picture, drawn now (kept for callers of the OpenGL-widget canvas)."""
        self._repaint_rects(self._render())

    def release(self) -> None:
        """Free the canvas's GL objects (the shared off-screen context stays)."""
        if self._ctx is None:
            return
        with self._ctx:
            for obj in (self._fbo, self._colour, self._depth):
                if obj is not None:
                    obj.release()
            if self._renderer is not None:
                self._renderer.release()
        self._fbo = self._colour = self._renderer = None
        self._picture = self._image = None
        self._stale = True

    def _device_size(self) -> tuple[int, int]:
        r = self.devicePixelRatioF()
        return max(int(round(self.width() * r)), 1), max(int(round(self.height() * r)), 1)

    def _device_pos(self, pos: QPointF) -> tuple[float, float]:
        r = self.devicePixelRatioF()
        return pos.x() * r, pos.y() * r

    # --- picking ---------------------------------------------------------------------------
    def view_at(self, x: float, y: float):
        w, h = self._device_size()
        return self.views.view_at(x, y, w, h)

    def joint_at(self, x: float, y: float):
        """(joint index, view, viewport) of the joint drawn nearest the pixel, or None."""
        hit = self.view_at(x, y)
        if hit is None:
            return None
        name, vp = hit
        px = self.views.cameras[name].project(self.scene.posed.positions, vp)
        d = np.hypot(px[:, 0] - x, px[:, 1] - y)
        d = np.where(np.isfinite(d), d, np.inf)
        i = int(np.argmin(d))
        return (i, name, vp) if d[i] <= PICK_RADIUS * self.devicePixelRatioF() else None

    # --- mouse -----------------------------------------------------------------------------
    def mousePressEvent(self, e) -> None:
        x, y = self._device_pos(e.position())
        self._last = (x, y)
        hit = self.view_at(x, y)
        if hit is None:
            return
        name, vp = hit
        if e.button() == Qt.LeftButton:
            joint = self.joint_at(x, y)
            if joint is not None:
                i = joint[0]
                self._drag = {"kind": "joint", "joint": i, "view": name, "viewport": vp, "start": (x, y),
                              "through": self.scene.posed.positions[i].copy(), "moved": False}
                self.jointDragStarted.emit(i)
            elif self.scene.cursor is not None:
                self._drag = {"kind": "cursor", "view": name, "viewport": vp}
                self._move_cursor(x, y)
            else:
                self._drag = {"kind": "orbit" if self.views.free_view(name) else "pan", "view": name, "viewport": vp}
        elif e.button() in (Qt.RightButton, Qt.MiddleButton):
            self._drag = {"kind": "pan", "view": name, "viewport": vp}
        e.accept()

    def mouseMoveEvent(self, e) -> None:
        if self._drag is None:
            return
        x, y = self._device_pos(e.position())
        dx, dy = x - self._last[0], y - self._last[1]
        self._last = (x, y)
        d = self._drag
        cam = self.views.cameras[d["view"]]
        if d["kind"] == "joint":
            sx, sy = d["start"]
            if not d["moved"] and np.hypot(x - sx, y - sy) < CLICK_SLOP:
                return
            d["moved"] = True
            self.jointDragged.emit(d["joint"], self._drag_goal(d, x, y))
        elif d["kind"] == "cursor":
            self._move_cursor(x, y)
        elif d["kind"] == "orbit":
            cam.orbit(dx, dy)
            self.update()
        elif d["kind"] == "pan":
            cam.pan(dx, dy, d["viewport"][3])
            if self.following:
                self._follow_offsets()  # the root stays where the animator pans it
            self.update()
        e.accept()

    def mouseReleaseEvent(self, e) -> None:
        d, self._drag = self._drag, None
        if d is None or d["kind"] != "joint":
            return
        x, y = self._device_pos(e.position())
        if d["moved"]:
            self.jointDragFinished.emit(d["joint"], self._drag_goal(d, x, y))
            if self.following:
                self._follow_offsets()   # the body is followed from where the drag left it
        else:
            self.jointClicked.emit(d["joint"])
        e.accept()

    def _drag_goal(self, d, x: float, y: float) -> np.ndarray:
        """Where a dragged joint goes: moved as far as the pointer has moved since the press,
        in the view's plane through the joint. (The point under the pointer itself made the
        joint jump to it by the grab's offset first, up to PICK_RADIUS pixels.)"""
        cam = self.views.cameras[d["view"]]
        sx, sy = d["start"]
        at_press = cam.unproject((sx, sy), d["viewport"], through=d["through"])
        return d["through"] + (cam.unproject((x, y), d["viewport"], through=d["through"]) - at_press)

    def wheelEvent(self, e) -> None:
        x, y = self._device_pos(e.position())
        hit = self.view_at(x, y)
        steps = e.angleDelta().y() / 120.0
        if hit is None or not steps:
            return
        self.views.cameras[hit[0]].zoom(1.15 ** steps)
        self.update()
        e.accept()

    def _move_cursor(self, x: float, y: float) -> None:
        d = self._drag
        cam = self.views.cameras[d["view"]]
        xyz = cam.unproject((x, y), d["viewport"], through=self.scene.cursor,
                            normal=plane_normal(self.scene.cursor_plane))
        if not np.isfinite(cam.project(xyz, d["viewport"])).all():
            return  # the plane is met behind a perspective eye: no sensible cursor there
        self.scene.cursor = xyz
        self.cursorMoved.emit(xyz.copy())
        self.update()


def _rebuilt(old: Scene, skeleton) -> Scene:
    """A scene for another figure that keeps the display settings of the old one."""
    new = Scene(skeleton, old.theme)
    for attr in ("onion", "onion_before", "onion_after", "cursor", "cursor_plane", "grid", "axes", "labels",
                 "solid", "xray", "markers"):
        setattr(new, attr, getattr(old, attr))
    return new
