"""The canvas's cameras and picking: which view and joint are under the pointer, the joints in
a box, orbit, pan and zoom, framing the figure or the film, and following the body.

One concept: where the views look and what lies under a pixel. The buttons that lead here are
:mod:`aohm.ui.canvas_events`'.
"""

from __future__ import annotations

import numpy as np

from aohm.render.overlays import plane_normal

PICK_RADIUS = 9.0  # pixels from a joint's centre that still grab it


class CanvasNavigation:
    """The camera half of :class:`aohm.ui.canvas.FigureCanvas`."""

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

    def joints_in_box(self, view: str, viewport, corner_a, corner_b) -> list[int]:
        """The joints drawn inside the rectangle between two pixels of one view (box select)."""
        px = self.views.cameras[view].project(self.scene.posed.positions, viewport)
        (x0, x1), (y0, y1) = sorted((corner_a[0], corner_b[0])), sorted((corner_a[1], corner_b[1]))
        inside = (px[:, 0] >= x0) & (px[:, 0] <= x1) & (px[:, 1] >= y0) & (px[:, 1] <= y1)
        return [int(j) for j in np.flatnonzero(inside)]

    def cm_per_pixel(self) -> float:
        """Centimetres one pixel spans at the figure's root, in the first view (the handles'
        size on screen)."""
        w, h = self._device_size()
        ports = [p for p in self.views.viewports(w, h) if p[1][2] > 0 and p[1][3] > 0]
        if not ports:
            return 1.0
        name, vp = ports[0]
        cam = self.views.cameras[name]
        root = self.scene.posed.positions[0]
        c = cam.project(root, vp)
        if not np.isfinite(c).all():
            return 1.0
        a = cam.unproject((c[0], c[1]), vp, through=root)
        b = cam.unproject((c[0] + 10.0, c[1]), vp, through=root)
        d = float(np.linalg.norm(b - a)) / 10.0
        return d if np.isfinite(d) and d > 0 else 1.0

    def _projector(self, view: str, viewport):
        cam = self.views.cameras[view]
        return lambda pts: cam.project(pts, viewport)

    # --- orbit, pan, zoom ------------------------------------------------------------------
    def _orbit(self, d, dx: float, dy: float) -> None:
        self.views.cameras[d["view"]].orbit(dx, dy)
        self.update()

    def _pan(self, d, dx: float, dy: float) -> None:
        self.views.cameras[d["view"]].pan(dx, dy, d["viewport"][3])
        if self.following:
            self._follow_offsets()  # the root stays where the animator pans it
        self.update()

    def _zoom_at(self, x: float, y: float, steps: float) -> bool:
        hit = self.view_at(x, y)
        if hit is None or not steps:
            return False
        self.views.cameras[hit[0]].zoom(1.15**steps)
        self.update()
        return True

    def _drag_goal(self, d, x: float, y: float) -> np.ndarray:
        """Where a dragged joint goes: moved as far as the pointer has moved since the press,
        in the view's plane through the joint. (The point under the pointer itself made the
        joint jump to it by the grab's offset first, up to PICK_RADIUS pixels.)"""
        cam = self.views.cameras[d["view"]]
        sx, sy = d["start"]
        at_press = cam.unproject((sx, sy), d["viewport"], through=d["through"])
        return d["through"] + (cam.unproject((x, y), d["viewport"], through=d["through"]) - at_press)

    def _move_cursor(self, x: float, y: float) -> None:
        d = self._drag
        cam = self.views.cameras[d["view"]]
        xyz = cam.unproject(
            (x, y), d["viewport"], through=self.scene.cursor, normal=plane_normal(self.scene.cursor_plane)
        )
        if not np.isfinite(cam.project(xyz, d["viewport"])).all():
            return  # the plane is met behind a perspective eye: no sensible cursor there
        self.scene.cursor = xyz
        self.cursorMoved.emit(xyz.copy())
        self.update()

    # --- framing ---------------------------------------------------------------------------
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
        if self._drag is not None and self._drag["kind"] in ("joint", "handle", "modal"):
            # a joint drag reads the goal through the camera: a camera that followed the body
            # it moves fed the move back (the WAIST ran 65 cm through the floor for 25 px);
            # the views stay still during the drag and follow from where it ends
            return
        root = self.scene.posed.positions[0]
        if not np.isfinite(root).all():
            return
        for n, c in self.views.cameras.items():
            c.target = root + self._offsets[n]
