"""The view handles on the canvas: the rotate rings of the selected joint and the move arrows
of the body (:mod:`aohm.render.handles` builds and measures them), dragging them, and the
keyboard drags of Blender's pose mode — R turns the selected joint, G moves the body, the
pointer driving them until a click or Enter confirms or Esc (or a right click) puts back.

One concept: turning and moving with handles. The canvas only reports what the pointer asks
for (degrees turned, centimetres moved since the press); the window's
:mod:`aohm.ui.handle_drags` makes the edits, one undo step per drag.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtGui import QCursor

from aohm.render import handles as H

RING_PIXELS = 46.0  # a ring's radius on screen
ARROW_PIXELS = 80.0  # an arrow's length on screen
GRAB_PIXELS = 6.0  # how near a handle's line the pointer grabs it


class CanvasHandles:
    """The handle half of :class:`aohm.ui.canvas.FigureCanvas`."""

    def _init_handles(self) -> None:
        self.handles_on = True
        self.handles: list[H.Handle] = []
        self._hot = None  # key of the handle under the pointer or being dragged

    def set_handles(self, on: bool) -> None:
        """View → Handles: the rings and arrows shown on the selected joint (or hidden)."""
        self.handles_on = bool(on)
        self.update()

    def _joint_state(self, j: int) -> np.ndarray:
        sc = self.scene
        if sc.pose is not None:
            return sc.pose.angles[j]
        i = min(max(sc.current - 1, 0), len(sc.film) - 1)
        return sc.film.angles[i, j]

    def _refresh_handles(self) -> None:
        """The handles of the selection as the pose is now, sized for the views' scale."""
        sc = self.scene
        j = sc.selected
        out: list[H.Handle] = []
        if self.handles_on and j is not None and 0 <= j < len(sc.skeleton) and (sc.pose is not None or sc.film):
            cm = self.cm_per_pixel() * self.devicePixelRatioF()
            out = H.joint_rings(sc.skeleton, sc.posed, self._joint_state(j), j, RING_PIXELS * cm)
            if sc.skeleton.parents[j] < 0:  # the body: its arrows too
                out += H.body_arrows(sc.posed, ARROW_PIXELS * cm)
        self.handles = out
        sc.handles = H.handle_lines(out, self._hot) if out else None

    def handle_at(self, x: float, y: float):
        """(handle, view, viewport) of the handle line nearest the pixel, or None."""
        if not self.handles:
            return None
        hit = self.view_at(x, y)
        if hit is None:
            return None
        name, vp = hit
        h = H.nearest(self.handles, self._projector(name, vp), (x, y), GRAB_PIXELS * self.devicePixelRatioF())
        return None if h is None else (h, name, vp)

    def _hover(self, x: float, y: float) -> None:
        hit = self.handle_at(x, y)
        key = None if hit is None else hit[0].key
        if key != self._hot:
            self._hot = key
            if key is None:
                self.unsetCursor()
            else:  # the hand says "this can be dragged"
                self.setCursor(Qt.OpenHandCursor)
            self.update()

    # --- dragging a handle -------------------------------------------------------------------
    def _press_handle(self, hit, x: float, y: float) -> None:
        h, name, vp = hit
        proj = self._projector(name, vp)
        grabbed = H.grab_point(h, proj, (x, y)) if h.kind == "ring" else h.centre
        self._drag = {
            "kind": "handle",
            "handle": h,
            "view": name,
            "viewport": vp,
            "start": (x, y),
            "grabbed": grabbed,
            "moved": False,
        }
        self._hot = h.key
        if h.kind == "ring":
            self.ringDragStarted.emit(h.joint, h.index)
        else:
            self.bodyDragStarted.emit()
        self.update()

    def _handle_amount(self, d, x: float, y: float):
        h = d["handle"]
        proj = self._projector(d["view"], d["viewport"])
        motion = (x - d["start"][0], y - d["start"][1])
        if h.kind == "ring":
            return H.ring_turn(h, proj, d["grabbed"], motion)
        return H.arrow_move(h, proj, motion)

    def _drag_handle(self, d, x: float, y: float) -> None:
        d["moved"] = True
        amount = self._handle_amount(d, x, y)
        h = d["handle"]
        if h.kind == "ring":
            self.ringDragged.emit(h.joint, h.index, float(amount))
        else:
            self.bodyDragged.emit(amount)

    def _release_handle(self, d, x: float, y: float) -> None:
        h = d["handle"]
        amount = self._handle_amount(d, x, y) if d["moved"] else (0.0 if h.kind == "ring" else np.zeros(3))
        if h.kind == "ring":
            self.ringDragFinished.emit(h.joint, h.index, float(amount))
        else:
            self.bodyDragFinished.emit(amount)

    # --- R and G: the keyboard drags ----------------------------------------------------------
    def start_modal(self, mode: str, at=None, dof: int | None = None) -> bool:
        """R (``mode`` "rotate") turns the selected joint about its axis that faces the view
        under the pointer (R again: its next axis); G ("move") moves the body in that view's
        plane (X, Y or Z then: along that world axis only). ``at``: the pointer, device pixels;
        ``dof``: the degree of freedom to turn instead of the one facing the view. False when there is nothing to turn or the pointer is in no view."""
        sc = self.scene
        j = sc.selected
        if self._drag is not None and self._drag["kind"] not in ("orbit", "pan"):
            return True  # a drag is under way (a joint, a ring, R itself): it goes on
        if mode == "rotate" and (j is None or not sc.skeleton.free[j].any()):
            return False
        if at is None:
            at = self._pointer()
        hit = self.view_at(*at)
        if hit is None:
            w, h = self._device_size()
            ports = list(self.views.viewports(w, h))
            if not ports:
                return False
            hit = ports[0]
            vp = hit[1]
            at = (vp[0] + vp[2] / 2, vp[1] + vp[3] / 2)
        name, vp = hit
        cam = self.views.cameras[name]
        d = {
            "kind": "modal",
            "mode": mode,
            "view": name,
            "viewport": vp,
            "start": tuple(at),
            "moved": False,
            "axis": None,
        }
        if mode == "rotate":
            free = [int(k) for k in np.flatnonzero(sc.skeleton.free[j])]
            axes, rates = H.dof_axes(sc.skeleton, sc.posed, self._joint_state(j), j)
            eye = _toward_eye(cam, sc.posed.positions[j])
            facing = dof if dof in free else max(free, key=lambda k: abs(float(axes[k] @ eye)))
            d.update(
                joint=j,
                free=free,
                dof=facing,
                rate=max(float(rates[facing]), H.WEAK_AXIS),
                sign=1.0 if float(axes[facing] @ eye) >= 0 else -1.0,
                centre=cam.project(sc.posed.positions[j], vp),
            )
            self._drag = d
            self._hot = ("ring", j, facing)
            self.ringDragStarted.emit(j, facing)
        else:
            d.update(through=sc.posed.positions[0].copy())
            self._drag = d
            self.bodyDragStarted.emit()
        self.setFocus()
        self.update()
        return True

    def _pointer(self):
        """Where the pointer is over the canvas (the last mouse move it saw), device pixels."""
        at = getattr(self, "_pointer_at", None)
        if at is not None:
            return at
        p = self.mapFromGlobal(QCursor.pos())
        r = self.devicePixelRatioF()
        return (p.x() * r, p.y() * r)

    def _modal_amount(self, d, x: float, y: float):
        if d["mode"] == "rotate":
            cx, cy = d["centre"]
            sx, sy = d["start"]
            # the pointer's turn about the joint on screen (y runs down): counter-clockwise as
            # seen is a turn about the axis toward the eye
            a0 = np.arctan2(-(sy - cy), sx - cx)
            a1 = np.arctan2(-(y - cy), x - cx)
            turn = float(np.degrees((a1 - a0 + np.pi) % (2 * np.pi) - np.pi))
            return d["sign"] * _unwrapped(d, turn) / d["rate"]
        cam = self.views.cameras[d["view"]]
        at_press = cam.unproject(d["start"], d["viewport"], through=d["through"])
        move = cam.unproject((x, y), d["viewport"], through=d["through"]) - at_press
        if d["axis"] is not None:
            a = np.eye(3)[d["axis"]]
            arrow = H.Handle("arrow", 0, d["axis"], d["through"], a, 1.0)
            move = H.arrow_move(
                arrow, self._projector(d["view"], d["viewport"]), (x - d["start"][0], y - d["start"][1])
            )
        return move

    def _modal_move(self, d, x: float, y: float) -> None:
        d["moved"] = True
        d["last_pointer"] = (x, y)
        amount = self._modal_amount(d, x, y)
        if d["mode"] == "rotate":
            self.ringDragged.emit(d["joint"], d["dof"], float(amount))
        else:
            self.bodyDragged.emit(amount)

    def _modal_confirm(self) -> None:
        d, self._drag = self._drag, None
        self._hot = None
        x, y = d.get("last_pointer", d["start"])
        amount = self._modal_amount(d, x, y) if d["moved"] else None
        if d["mode"] == "rotate":
            self.ringDragFinished.emit(d["joint"], d["dof"], 0.0 if amount is None else float(amount))
        else:
            self.bodyDragFinished.emit(np.zeros(3) if amount is None else amount)
        self.update()

    def _modal_key(self, key: str) -> bool:
        """A key during R or G: R again turns about the joint's next axis (the turn so far put
        back); X, Y, Z hold a move to that world axis (again: free in the view's plane)."""
        d = self._drag
        if d["mode"] == "rotate" and key == "R" and len(d["free"]) > 1:
            at = d.get("last_pointer", d["start"])
            nxt = d["free"][(d["free"].index(d["dof"]) + 1) % len(d["free"])]
            self.cancel_drag()
            self.start_modal("rotate", at, dof=nxt)
            return True
        if d["mode"] == "move" and key in "XYZ":
            k = "XYZ".index(key)
            d["axis"] = None if d["axis"] == k else k
            if d["moved"]:
                self._modal_move(d, *d["last_pointer"])
            return True
        return False

    def cancel_drag(self) -> bool:
        """Esc: the drag under way (a joint, a handle, R or G) stops and what it changed is put
        back (the window undoes its edit, which leaves no undo step)."""
        d = self._drag
        if d is None or d["kind"] not in ("joint", "handle", "modal"):
            return False
        self._drag = None
        self._hot = None
        self.dragCancelled.emit()
        self.update()
        return True


def _toward_eye(cam, point) -> np.ndarray:
    """Unit vector from ``point`` toward the camera's eye."""
    v = np.asarray(cam.eye(), float) - np.asarray(point, float)
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-9 else np.array([0.0, 0.0, 1.0])


def _unwrapped(d, turn: float) -> float:
    """The pointer's turn about the joint counted on past ±180° (several turns round)."""
    last = d.get("unwrap")
    if last is None:
        d["unwrap"] = (turn, turn)
        return turn
    prev, total = last
    step = (turn - prev + 180.0) % 360.0 - 180.0
    total += step
    d["unwrap"] = (turn, total)
    return total
