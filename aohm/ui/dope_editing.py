"""What the dope sheet (``aohm.ui.dope_sheet``) does with the mouse and the keys: select keys,
move, scale and copy them (each one undo step: ``RetimeSelectedKeys``), scrub in the header,
scroll the rows, zoom and pan the frames."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, Qt

from aohm.editor.key_edits import RetimeSelectedKeys
from aohm.errors import AohmError

GRAB = 6.0  # pixels from a mark that still take it


class DopeEditing:
    """A mixin of :class:`aohm.ui.dope_sheet.DopeSheet`: its input, on its geometry."""

    def key_at(self, pos: QPointF):
        """The key (1-based frame, joint or None) whose mark is under ``pos``, or None."""
        row = self.row_at(pos.y())
        if row is None or not len(self.session.film):
            return None
        frames, rows, _ = self.keys_in_view()
        mine = frames[rows == row]
        if not len(mine):
            return None
        d = np.abs(self.x_of(mine + 1) - pos.x())
        k = int(np.argmin(d))
        if d[k] > GRAB:
            return None
        return int(mine[k]) + 1, None if row == 0 else row - 1

    def keys_in_box(self, a: QPointF, b: QPointF) -> set:
        x0, x1 = sorted((a.x(), b.x()))
        y0, y1 = sorted((a.y(), b.y()))
        frames, rows, _ = self.keys_in_view()
        xs, ys = self.x_of(frames + 1), self.y_of(rows)
        m = (xs >= x0 - GRAB) & (xs <= x1 + GRAB) & (ys >= y0 - 4) & (ys <= y1 + 4)
        return {(int(f) + 1, None if r == 0 else int(r) - 1) for f, r in zip(frames[m], rows[m])}

    # --- the edits -----------------------------------------------------------------------------
    def _retime(self, **how) -> bool:
        keys = sorted(self.selection, key=lambda k: (k[0], -1 if k[1] is None else k[1]))
        if not keys:
            self.session.say("select keys first: click a ◆, Shift+click for more, or drag a box", "error")
            return False
        cmd = self.push(lambda: RetimeSelectedKeys(self.session, keys, **how))
        if cmd is None:
            return False
        self.selection = set(cmd.landed())
        self.invalidate()
        return True

    def move_selected(self, delta: int, copy: bool = False) -> bool:
        return self._retime(delta=int(delta), copy=copy)

    def scale_selected(self, factor: float, pivot: int | None = None) -> bool:
        pivot = pivot if pivot is not None else (self.session.current or 1)
        return self._retime(pivot=int(pivot), factor=float(factor))

    # --- a move, scale or copy being made --------------------------------------------------------
    def _preview_key(self):
        d = self._drag
        if not d or "mode" not in d:
            return None
        return d["mode"], d.get("delta", 0), round(d.get("factor", 1.0), 6)

    def _preview_frames(self, frames: np.ndarray) -> np.ndarray:
        """0-based frames where the selected keys at ``frames`` go in the move being made."""
        d = self._drag
        if d["mode"] == "scale":
            p = d["pivot"] - 1
            return p + np.rint((frames - p) * d["factor"]).astype(int)
        return frames + d["delta"]

    def _begin(self, mode: str, pos: QPointF) -> None:
        if not self.selection:
            self.session.say("select keys first: click a ◆, Shift+click for more, or drag a box", "error")
            return
        self._drag = {
            "mode": mode,
            "from": pos,
            "delta": 0,
            "factor": 1.0,
            "pivot": self.session.current or 1,
            "button": False,
        }
        self.setMouseTracking(True)
        self._follow(pos)

    def _follow(self, pos: QPointF) -> None:
        d = self._drag
        if d["mode"] == "scale":
            pivot_x = float(self.x_of(d["pivot"]))
            start = d["from"].x() - pivot_x
            d["factor"] = max(abs(pos.x() - pivot_x) / start, 0.01) if abs(start) > 2 else 1.0
            self.readout = f"scale ×{d['factor']:.2f} about frame {d['pivot']}"
        else:
            d["delta"] = int(round(self.frame_at(pos.x()) - self.frame_at(d["from"].x())))
            what = "copy" if d["mode"] == "copy" else "move"
            self.readout = f"{what} {len(self.selection)} key(s) by {d['delta']:+d} frames"
        self.invalidate()

    def _finish(self, commit: bool) -> None:
        d, self._drag = self._drag, None
        self.setMouseTracking(False)
        self.readout = ""
        if commit and d is not None:
            if d["mode"] == "scale" and abs(d["factor"] - 1.0) > 1e-9:
                self.scale_selected(d["factor"], d["pivot"])
            elif d["mode"] != "scale" and d["delta"]:
                self.move_selected(d["delta"], copy=d["mode"] == "copy")
        self.invalidate()

    # --- mouse ------------------------------------------------------------------------------------
    def mousePressEvent(self, e) -> None:
        pos = e.position()
        d = self._drag
        if d is not None and "mode" in d:  # G / S / Shift+D: a click puts the keys down
            self._finish(e.button() == Qt.LeftButton)
            return
        if e.button() == Qt.MiddleButton:
            self._drag = {"pan": pos, "view": self._view()}
            return
        if e.button() != Qt.LeftButton or not len(self.session.film):
            return
        if pos.y() < 18:  # the frame numbers: scrub
            self._drag = {"scrub": True}
            self._scrub(pos.x())
            return
        key = self.key_at(pos)
        shift = bool(e.modifiers() & Qt.ShiftModifier)
        if key is None:
            if not shift:
                self.selection = set()
            self._drag = {"box": (pos, pos), "add": shift}
        else:
            if shift:
                self.selection ^= {key}
            elif key not in self.selection:
                self.selection = {key}
            if key in self.selection:
                self._begin("copy" if e.modifiers() & Qt.ControlModifier else "move", pos)
                if self._drag is not None:
                    self._drag["button"] = True
        self.invalidate()

    def _scrub(self, x: float) -> None:
        n = len(self.session.film)
        f = min(max(int(round(self.frame_at(x))), 1), n)
        if f != self.session.current:
            try:
                self.session.go_to(f)
            except AohmError as err:
                self.session.say(str(err), "error")

    def mouseMoveEvent(self, e) -> None:
        d = self._drag
        if d is None:
            return
        pos = e.position()
        if "mode" in d:
            self._follow(pos)
        elif "pan" in d:
            f0, f1 = d["view"]
            df = (pos.x() - d["pan"].x()) / max(self.width() - 116, 1) * (f1 - f0)
            self.view = (f0 - df, f1 - df)
            self.invalidate()
        elif d.get("scrub"):
            self._scrub(pos.x())
        elif "box" in d:
            d["box"] = (d["box"][0], pos)
            self.update()

    def mouseReleaseEvent(self, e) -> None:
        d = self._drag
        if d is None:
            return
        if "mode" in d:
            if d.get("button"):  # a drag with the button held: put down on release
                self._finish(True)
            return
        if "box" in d:
            got = self.keys_in_box(*d["box"])
            self.selection = (self.selection | got) if d["add"] else got
        self._drag = None
        self.invalidate()

    def wheelEvent(self, e) -> None:
        steps = e.angleDelta().y() / 120.0
        if not steps:
            return
        if e.modifiers() & Qt.ControlModifier:  # zoom the frames about the pointer
            f0, f1 = self._view()
            f = self.frame_at(e.position().x())
            k = 0.8**steps
            self.view = (f + (f0 - f) * k, f + (f1 - f) * k)
            self.invalidate()
        elif e.modifiers() & Qt.ShiftModifier:  # pan the frames
            f0, f1 = self._view()
            df = -steps * 0.1 * (f1 - f0)
            self.view = (f0 + df, f1 + df)
            self.invalidate()
        else:
            self.scroll_to(self.top_row - int(round(steps * 3)))

    def keyPressEvent(self, e) -> None:
        k, mods = e.key(), e.modifiers()
        d = self._drag
        if d is not None and "mode" in d:
            if k in (Qt.Key_Escape,):
                self._finish(False)
                return
            if k in (Qt.Key_Return, Qt.Key_Enter):
                self._finish(True)
                return
        pos = self.mapFromGlobal(self.cursor().pos()).toPointF()
        if k == Qt.Key_Home:
            self.fit_all()
        elif k == Qt.Key_G:
            self._begin("move", pos)
        elif k == Qt.Key_S:
            self._begin("scale", pos)
        elif k == Qt.Key_D and mods & Qt.ShiftModifier:
            self._begin("copy", pos)
        elif k == Qt.Key_A:
            frames, rows, _ = self.all_keys()
            self.selection = {(int(f) + 1, None if r == 0 else int(r) - 1) for f, r in zip(frames, rows)}
            self.invalidate()
        else:
            super().keyPressEvent(e)

    def all_keys(self):
        """(frames, rows) of every key in the film (not only those in view)."""
        film = self.session.film
        at = np.flatnonzero(film.keys)
        f, j = np.nonzero(film.joint_keys)
        return np.r_[at, f], np.r_[np.zeros(len(at), int), j + 1], None
