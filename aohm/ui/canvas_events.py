"""The canvas's mouse and keys, as a desktop 3-D editor does it: left-drag on a joint drags it
(the canvas only reports the goal, in the view's plane through the joint; the editor solves
the positioning), a click selects it, Shift-click adds it to the selection or takes it out,
Shift-drag on empty space selects the joints in a box; left-drag on a handle turns the joint
(a ring) or moves the body (an arrow); left-drag on empty space orbits the free view
(ISOMETRIC in the multi-view, or the single view) and pans the fixed ones, right or middle drag
pans, the wheel zooms. In positioning mode (a 3-D cursor is shown) a left-drag on empty space
moves the cursor in its active plane (thesis App. B, POSITION: the X-Y, Y-Z and Z-X modes).
Esc during any drag stops it and puts back what it changed; during R or G a click or Enter
confirms, Esc or a right click puts back.

One concept: which drag a press starts, and feeding it. The cameras are
:mod:`aohm.ui.canvas_navigation`'s, the handles :mod:`aohm.ui.canvas_handles`'.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QEvent, QRectF, Qt
from PySide6.QtGui import QColor, QPen
from PySide6.QtWidgets import QWidget

CLICK_SLOP = 3.0  # pixels of motion below which press + release is a click
MODAL_KEYS = {Qt.Key_Escape, Qt.Key_Return, Qt.Key_Enter, Qt.Key_R, Qt.Key_X, Qt.Key_Y, Qt.Key_Z}


class CanvasEvents:
    """The event half of :class:`aohm.ui.canvas.FigureCanvas`."""

    def mousePressEvent(self, e) -> None:
        x, y = self._device_pos(e.position())
        self._last = (x, y)
        d = self._drag
        if d is not None and d["kind"] == "modal":
            if e.button() == Qt.LeftButton:
                if (x, y) != d.get("last_pointer", d["start"]):
                    self._modal_move(d, x, y)  # kept where the click is
                self._modal_confirm()
            else:
                self.cancel_drag()
            e.accept()
            return
        hit = self.view_at(x, y)
        if hit is None:
            return
        name, vp = hit
        shift = bool(e.modifiers() & Qt.ShiftModifier)
        if e.button() == Qt.LeftButton:
            joint = self.joint_at(x, y)
            handle = None if shift else self.handle_at(x, y)
            if handle is not None and (joint is None or joint[0] != self.scene.selected):
                self._press_handle(handle, x, y)
            elif joint is not None and shift:
                self._drag = {"kind": "shift_click", "joint": joint[0]}
            elif joint is not None:
                i = joint[0]
                self._drag = {
                    "kind": "joint",
                    "joint": i,
                    "view": name,
                    "viewport": vp,
                    "start": (x, y),
                    "through": self.scene.posed.positions[i].copy(),
                    "moved": False,
                }
                self.jointDragStarted.emit(i)
            elif shift:
                self._drag = {"kind": "box", "view": name, "viewport": vp, "start": (x, y), "end": (x, y)}
            elif self.scene.cursor is not None:
                self._drag = {"kind": "cursor", "view": name, "viewport": vp}
                self._move_cursor(x, y)
            else:
                self._drag = {"kind": "orbit" if self.views.free_view(name) else "pan", "view": name, "viewport": vp}
        elif e.button() in (Qt.RightButton, Qt.MiddleButton):
            self._drag = {"kind": "pan", "view": name, "viewport": vp}
        e.accept()

    def mouseMoveEvent(self, e) -> None:
        x, y = self._device_pos(e.position())
        self._pointer_at = (x, y)  # where R and G start from (the canvas tracks the mouse)
        d = self._drag
        if d is None:
            if e.buttons() == Qt.NoButton:
                self._hover(x, y)
            return
        last = self._last if self._last is not None else (x, y)
        dx, dy = x - last[0], y - last[1]
        self._last = (x, y)
        kind = d["kind"]
        if kind == "modal":
            self._modal_move(d, x, y)
        elif kind == "joint":
            sx, sy = d["start"]
            if not d["moved"] and np.hypot(x - sx, y - sy) < CLICK_SLOP:
                return
            d["moved"] = True
            self.jointDragged.emit(d["joint"], self._drag_goal(d, x, y))
        elif kind == "handle":
            self._drag_handle(d, x, y)
        elif kind == "box":
            d["end"] = (x, y)
            QWidget.update(self)  # the picture is unchanged: only the box painted over it
        elif kind == "cursor":
            self._move_cursor(x, y)
        elif kind == "orbit":
            self._orbit(d, dx, dy)
        elif kind == "pan":
            self._pan(d, dx, dy)
        e.accept()

    def mouseReleaseEvent(self, e) -> None:
        d = self._drag
        if d is None or d["kind"] == "modal":
            return
        self._drag = None
        x, y = self._device_pos(e.position())
        kind = d["kind"]
        if kind == "joint":
            if d["moved"]:
                self.jointDragFinished.emit(d["joint"], self._drag_goal(d, x, y))
                if self.following:
                    self._follow_offsets()  # the body is followed from where the drag left it
            else:
                self.jointClicked.emit(d["joint"])
        elif kind == "handle":
            self._hot = None
            self._release_handle(d, x, y)
            if self.following:
                self._follow_offsets()
            self.update()
        elif kind == "shift_click":
            self.jointShiftClicked.emit(d["joint"])
        elif kind == "box":
            QWidget.update(self)
            self.jointsBoxed.emit(self.joints_in_box(d["view"], d["viewport"], d["start"], (x, y)))
        e.accept()

    def leaveEvent(self, e) -> None:
        self._pointer_at = None
        if self._hot is not None and self._drag is None:
            self._hot = None
            self.update()
        QWidget.leaveEvent(self, e)

    def wheelEvent(self, e) -> None:
        x, y = self._device_pos(e.position())
        if self._zoom_at(x, y, e.angleDelta().y() / 120.0):
            e.accept()

    # --- keys -------------------------------------------------------------------------------
    def event(self, e) -> bool:
        # during a drag Esc, and during R or G their keys, are the canvas's, not the window's
        # shortcuts' (R again would start another turn)
        if (
            e.type() == QEvent.ShortcutOverride
            and self._drag is not None
            and (e.key() == Qt.Key_Escape or (self._drag["kind"] == "modal" and e.key() in MODAL_KEYS))
        ):
            e.accept()
            return True
        return QWidget.event(self, e)

    def keyPressEvent(self, e) -> None:
        d = self._drag
        if d is not None and e.key() == Qt.Key_Escape:
            self.cancel_drag()
            e.accept()
            return
        if d is not None and d["kind"] == "modal":
            if e.key() in (Qt.Key_Return, Qt.Key_Enter):
                self._modal_confirm()
            elif e.text().upper() in ("R", "X", "Y", "Z"):
                self._modal_key(e.text().upper())
            e.accept()
            return
        QWidget.keyPressEvent(self, e)

    # --- painted over the picture ----------------------------------------------------------
    def _paint_over(self, painter) -> None:
        """The box of a box select, as the pointer draws it."""
        d = self._drag
        if d is None or d["kind"] != "box":
            return
        r = self.devicePixelRatioF()
        (x0, y0), (x1, y1) = d["start"], d["end"]
        painter.setPen(QPen(QColor(255, 215, 90), 1, Qt.DashLine))
        painter.setBrush(QColor(255, 215, 90, 28))
        painter.drawRect(QRectF(min(x0, x1) / r, min(y0, y1) / r, abs(x1 - x0) / r, abs(y1 - y0) / r))
