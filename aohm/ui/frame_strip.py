"""The frame strip: the film's frames along a line, key-frames marked, the current frame; click
or drag to scrub (LOAD-FRAME by pointing); zoom and pan, Ctrl+drag keys to retime them, select
a range, see flagged frames. The timeline (:mod:`aohm.ui.timeline`) puts it between its
transport buttons and the frame number."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QLineF, QPointF, QRectF, QSize, Qt, Signal
from PySide6.QtGui import QColor, QPainter, QPen, QPixmap
from PySide6.QtWidgets import QSizePolicy, QWidget


MARGIN = 6  # pixels left and right of the frames
KEY_GRAB = 5.0  # pixels from a key mark that still grab it
DIAMOND_CELL = 4.0  # a frame wider than this gets diamonds; narrower, the density strip
MIN_SPAN = 8.0  # fewest frames the strip zooms in to


class FrameStrip(QWidget):
    """Frames as cells along a line; key-frames as diamonds (or, too dense for diamonds, a
    density strip: one mark per pixel column, brighter where more keys fall); the current frame
    highlighted; flagged frames (the motion lint's) as red ticks under the line; a selected
    range shaded.

    Mouse: click or drag to go to a frame — wherever the press is, on a key too; Ctrl+drag a
    key (◆) to retime it — a key inside the selected range moves the range's keys together —
    released as one edit (``keys_moved``); Shift+drag selects a range; the wheel zooms about
    the pointer, Shift+wheel or a middle drag pans; a double click shows the whole film. (A
    plain drag that started on a key used to move it: scrubbing from a key's frame, the usual
    start, retimed the key — "move key-frame 1 later by 9 frames".)"""

    scrubbed = Signal(int)  # 1-based frame number under the pointer
    keys_moved = Signal(object, int)  # (key numbers, frames to move by)
    selection_changed = Signal(object)  # (first, last) or None

    def __init__(self, parent=None):
        super().__init__(parent)
        self.frames = 0
        self.keys: set[int] = set()
        self._key_tuple: tuple = ()
        self._key_array = np.zeros(0, int)
        #: frames with keys of single joints (between whole keys), and the selected joint's own
        self.joint_keys = np.zeros(0, int)
        self.selected_keys = np.zeros(0, int)
        self._strip = None
        self._strip_key = None
        self.current: int | None = None
        self.flagged = np.zeros(0, int)
        self.selection: tuple[int, int] | None = None
        self.view = (0.0, 0.0)  # frames shown: [v0, v1) in frame units (0 = start of frame 1)
        self._press = None
        self.marks_drawn = 0  # key marks the last strip drew (a test reads it)
        self.setMinimumHeight(34)
        self.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Fixed)
        self.setMouseTracking(False)
        self.setToolTip(
            "click or drag: go to a frame · Ctrl+drag ◆: retime the key · Shift+drag: select frames · "
            "wheel: zoom · Shift+wheel or middle drag: pan · double click: whole film"
        )

    def sizeHint(self) -> QSize:
        return QSize(600, 34)

    # --- what is shown -----------------------------------------------------------------------
    def set_state(self, frames: int, keys, current: int | None, joint_keys=(), selected_keys=()) -> None:
        """The film's frame count and key-frame numbers (whole-pose keys), the frames holding
        keys of single joints and those of the selected joint, and the current frame."""
        keys = tuple(int(k) for k in keys)
        joint_keys, selected_keys = np.asarray(joint_keys, int), np.asarray(selected_keys, int)
        if (
            (frames, keys) != (self.frames, self._key_tuple)
            or not np.array_equal(joint_keys, self.joint_keys)
            or not np.array_equal(selected_keys, self.selected_keys)
        ):
            self._strip = None  # ticks and key marks change only with the film
        self.joint_keys, self.selected_keys = joint_keys, selected_keys
        if frames != self.frames:
            self.view = (0.0, float(max(frames, 1)))
            if self.selection and self.selection[1] > frames:
                self.selection = None
        self.frames, self._key_tuple, self.keys, self.current = frames, keys, set(keys), current
        self._key_array = np.asarray(keys, int)
        self.update()

    def set_current(self, current: int | None) -> None:
        """Only the current frame moved (playback, scrubbing): nothing of the film is read, and
        only the old and the new marks are repainted (playing, a whole strip a frame was 60 %
        of what the window sent to the screen besides the figure)."""
        if current != self.current:
            old, view = self.current, self.view
            self.current = current
            if current and self.frames:
                self._keep_in_view(current)
            if self.view != view:
                return  # the view moved: set_view repaints everything
            for n in (old, current):
                r = self._current_rect(n)
                if r is not None:
                    self.update(r)

    def _current_rect(self, number):
        """The pixels the current-frame mark of frame ``number`` covers (None: not shown)."""
        if not number or not self.frames:
            return None
        x = float(self.x_of(number))
        half = min(max(self.cell() / 2, 2), 8)
        return QRectF(x - half - 2, 0, 2 * half + 4, self.height()).toAlignedRect()

    def set_bars(self, bars) -> None:
        """Ranges drawn as thin bars along the top, ``[(first, last, colour, row)]`` (1-based
        frames, a QColor, row 0 or 1): the pins, releases and the inbetweener's contacts."""
        bars = list(bars or ())
        if bars != getattr(self, "bars", []):
            self.bars = bars
            self._strip = None
            self.update()

    def set_flagged(self, frames) -> None:
        """Mark these frames (1-based), e.g. what ``aohm check`` flags: red ticks under the line."""
        self.flagged = np.unique(np.asarray(list(frames), int)) if frames is not None else np.zeros(0, int)
        self._strip = None
        self.update()

    def set_selection(self, first: int | None, last: int | None = None) -> None:
        sel = None if first is None else (min(first, last or first), max(first, last or first))
        if sel != self.selection:
            self.selection = sel
            self._strip = None
            self.update()
            self.selection_changed.emit(sel)

    def set_view(self, v0: float, v1: float) -> None:
        """Show frames [v0, v1) (frame units), kept inside the film and at least MIN_SPAN wide."""
        n = float(max(self.frames, 1))
        span = min(max(v1 - v0, min(MIN_SPAN, n)), n)
        v0 = min(max(v0, 0.0), n - span)
        view = (v0, v0 + span)
        if view != self.view:
            self.view = view
            self._strip = None
            self.update()

    def zoom(self, factor: float, about_x: float | None = None) -> None:
        """factor > 1 zooms in, about the pixel ``about_x`` (default the middle)."""
        v0, v1 = self.view
        x = self.width() / 2 if about_x is None else about_x
        f = self._frame_float(x)
        span = (v1 - v0) / factor
        t = (f - v0) / max(v1 - v0, 1e-9)
        self.set_view(f - t * span, f - t * span + span)

    def pan(self, frames: float) -> None:
        v0, v1 = self.view
        self.set_view(v0 + frames, v1 + frames)

    def _keep_in_view(self, current: int) -> None:
        v0, v1 = self.view
        if not (v0 <= current - 1 and current <= v1):
            span = v1 - v0
            self.set_view(current - 1 - span / 2, current - 1 + span / 2)

    # --- frames and pixels -------------------------------------------------------------------
    def _width(self) -> float:
        return max(self.width() - 2 * MARGIN, 1)

    def _frame_float(self, x: float) -> float:
        v0, v1 = self.view
        return v0 + (x - MARGIN) / self._width() * (v1 - v0)

    def frame_at(self, x: float) -> int | None:
        if self.frames <= 0:
            return None
        n = int(np.floor(self._frame_float(x))) + 1
        return min(max(n, 1), self.frames)

    def x_of(self, number) -> float:
        v0, v1 = self.view
        span = max(v1 - v0, 1e-9)
        return MARGIN + (np.asarray(number, float) - 0.5 - v0) / span * self._width()

    def cell(self) -> float:
        v0, v1 = self.view
        return self._width() / max(v1 - v0, 1e-9)

    def key_at(self, x: float) -> int | None:
        """The key-frame whose mark is under the pixel (diamonds only: in the density strip
        a pixel holds several keys)."""
        if not len(self._key_array) or self.cell() < DIAMOND_CELL:
            return None
        xs = self.x_of(self._key_array)
        i = int(np.argmin(np.abs(xs - x)))
        return int(self._key_array[i]) if abs(xs[i] - x) <= max(KEY_GRAB, min(self.cell() / 2, 8)) else None

    def resizeEvent(self, e) -> None:
        self._strip = None
        super().resizeEvent(e)

    # --- drawing -----------------------------------------------------------------------------
    def _draw_strip(self) -> QPixmap:
        """Ticks, key marks, flags and the selection, drawn once per change of the film or of
        the frames shown (a long capture has thousands: at most one mark per pixel column)."""
        pm = QPixmap(self.size())
        pm.fill(QColor("#23272e"))
        p = QPainter(pm)
        mid = self.height() / 2
        w = self.width()
        v0, v1 = self.view
        cell = self.cell()
        if self.selection:
            a, b = self.selection
            xa, xb = float(self.x_of(a)) - cell / 2, float(self.x_of(b)) + cell / 2
            p.fillRect(QRectF(xa, 1, max(xb - xa, 2), self.height() - 2), QColor(240, 192, 64, 45))
        p.setPen(QPen(QColor("#596270"), 1))
        p.drawLine(MARGIN, int(mid), w - MARGIN, int(mid))
        first, last = max(int(np.floor(v0)) + 1, 1), min(int(np.ceil(v1)), self.frames)
        step = max(1, int(6 / max(cell, 1e-9)) + 1)  # thin out ticks of long films
        p.setPen(QPen(QColor("#7d8796"), 1))
        xs = self.x_of(np.arange(first - (first - 1) % step, last + 1, step)).astype(int)
        p.drawLines([QLineF(x, mid - 4, x, mid + 4) for x in np.unique(xs)])
        keys = self._key_array[(self._key_array >= first) & (self._key_array <= last)]
        self.marks_drawn = 0
        if len(keys):
            if cell >= DIAMOND_CELL:  # diamonds where there is room
                p.setRenderHint(QPainter.Antialiasing)
                r = min(6.0, cell / 2)
                p.setPen(Qt.NoPen)
                p.setBrush(QColor("#f0c040"))
                for x in self.x_of(keys):
                    p.drawPolygon([QPointF(x, mid - r), QPointF(x + r, mid), QPointF(x, mid + r), QPointF(x - r, mid)])
                self.marks_drawn = len(keys)
                p.setRenderHint(QPainter.Antialiasing, False)
            else:  # the density strip: keys per pixel column, in four strengths
                cols = np.clip(self.x_of(keys).astype(int), 0, w - 1)
                count = np.bincount(cols, minlength=w)
                full = max(1.0, 1.0 / cell)  # keys a column holds when every frame is a key
                where = np.flatnonzero(count)
                level = np.minimum((count[where] / full * 4).astype(int), 3)
                for lv in range(4):
                    sel = where[level == lv]
                    if len(sel):
                        p.setPen(QPen(QColor(240, 192, 64, 90 + 55 * lv), 1))
                        p.drawLines([QLineF(x, mid - 6, x, mid + 6) for x in sel.tolist()])
                self.marks_drawn = len(where)
        # keys of single joints: small dots above the line (the selected joint's: bigger, teal)
        for frames, colour, r in (
            (self.joint_keys, QColor("#8fb7c9"), 2.0),
            (self.selected_keys, QColor("#3fd0c0"), 3.5),
        ):
            shown = frames[(frames >= first) & (frames <= last)]
            if len(shown):
                p.setRenderHint(QPainter.Antialiasing)
                p.setPen(Qt.NoPen)
                p.setBrush(colour)
                for x in np.unique(self.x_of(shown).astype(int)).tolist():
                    p.drawEllipse(QPointF(x, mid - 10), r, r)
                p.setRenderHint(QPainter.Antialiasing, False)
        bars = [bar for bar in getattr(self, "bars", ()) if not (bar[1] < first or bar[0] > last)]
        if bars:  # pins and contacts (aohm.ui.pins_ui)
            ends = np.array([(a, b) for a, b, _, _ in bars], float)
            xa, xb = self.x_of(ends[:, 0]) - cell / 2, self.x_of(ends[:, 1]) + cell / 2  # one pass
            for (colour, row), x0, x1 in _merged_runs(bars, xa, np.maximum(xb, xa + 2)):
                p.fillRect(QRectF(x0, 3 + 4 * row, x1 - x0, 3), colour)
        flagged = self.flagged[(self.flagged >= first) & (self.flagged <= last)]
        if len(flagged):
            p.setPen(QPen(QColor("#ff5050"), 2))
            fx = np.unique(self.x_of(flagged).astype(int))
            p.drawLines([QLineF(x, self.height() - 7, x, self.height() - 2) for x in fx.tolist()])
        if v1 - v0 < self.frames - 1e-9:  # zoomed in: where the view is in the whole film
            n = float(self.frames)
            p.fillRect(
                QRectF(MARGIN + v0 / n * self._width(), 0, max((v1 - v0) / n * self._width(), 3), 2), QColor("#4da3ff")
            )
        p.end()
        return pm

    def paintEvent(self, _event) -> None:
        p = QPainter(self)
        if self.frames <= 0:
            p.fillRect(self.rect(), QColor("#23272e"))
            p.setPen(QColor("#aaaaaa"))
            p.drawText(self.rect(), Qt.AlignCenter, "the film has no frames")
            return
        if self._strip is None or self._strip.size() != self.size():
            self._strip = self._draw_strip()
        p.drawPixmap(0, 0, self._strip)
        h = self.height()
        drag = self._press if self._press and self._press.get("kind") == "key" else None
        if drag and drag.get("delta"):
            p.setPen(Qt.NoPen)
            p.setBrush(QColor(240, 192, 64, 150))
            r = min(6.0, self.cell() / 2)
            for k in drag["keys"]:
                x = float(self.x_of(k + drag["delta"]))
                p.drawPolygon(
                    [
                        QPointF(x, h / 2 - r - 3),
                        QPointF(x + r, h / 2 - 3),
                        QPointF(x, h / 2 + r - 3),
                        QPointF(x - r, h / 2 - 3),
                    ]
                )
        if self.current:
            x = float(self.x_of(self.current))
            if -8 <= x <= self.width() + 8:
                half = min(max(self.cell() / 2, 2), 8)
                p.fillRect(QRectF(x - half, 2, 2 * half, h - 4), QColor(80, 160, 255, 90))
                p.setPen(QPen(QColor("#4da3ff"), 2))
                p.drawLine(int(x), 1, int(x), h - 1)

    # --- mouse -------------------------------------------------------------------------------
    def mousePressEvent(self, e) -> None:
        x = e.position().x()
        if e.button() == Qt.MiddleButton:
            self._press = {"kind": "pan", "x": x, "view": self.view}
            return
        if e.button() != Qt.LeftButton:
            return
        n = self.frame_at(x)
        if e.modifiers() & Qt.ShiftModifier and n is not None:
            self._press = {"kind": "select", "from": n}
            self.set_selection(n, n)
            return
        k = self.key_at(x) if e.modifiers() & Qt.ControlModifier else None
        if k is not None:
            sel = self.selection
            keys = (
                [q for q in self._key_tuple if sel and sel[0] <= q <= sel[1]] if sel and sel[0] <= k <= sel[1] else [k]
            )
            self._press = {"kind": "key", "keys": keys, "from": n, "x": x, "delta": 0}
            return
        self._press = {"kind": "scrub"}
        self._scrub(x)

    def mouseMoveEvent(self, e) -> None:
        x = e.position().x()
        d = self._press
        if d is None:
            return
        if d["kind"] == "pan":
            v0, v1 = d["view"]
            df = (d["x"] - x) / self._width() * (v1 - v0)
            self.set_view(v0 + df, v1 + df)
        elif d["kind"] == "select":
            n = self.frame_at(x)
            if n is not None:
                self.set_selection(d["from"], n)
        elif d["kind"] == "key":
            n = self.frame_at(x)
            if n is not None and abs(x - d["x"]) >= 3:
                d["delta"] = n - d["from"]
                self.update()
        elif e.buttons() & Qt.LeftButton:
            self._scrub(x)

    def mouseReleaseEvent(self, e) -> None:
        d, self._press = self._press, None
        if d is None:
            return
        if d["kind"] == "key":
            if d.get("delta"):
                self.keys_moved.emit(list(d["keys"]), int(d["delta"]))
            else:
                self._scrub(e.position().x())  # a click on a key goes to it
            self.update()

    def mouseDoubleClickEvent(self, e) -> None:
        self.set_view(0.0, float(max(self.frames, 1)))

    def wheelEvent(self, e) -> None:
        steps = e.angleDelta().y() / 120.0 or e.angleDelta().x() / 120.0
        if not steps or self.frames <= 0:
            return
        if e.modifiers() & Qt.ShiftModifier or not e.angleDelta().y():
            v0, v1 = self.view
            self.pan(-steps * (v1 - v0) / 10)
        else:
            self.zoom(1.25**steps, e.position().x())
        e.accept()

    def _scrub(self, x: float) -> None:
        n = self.frame_at(x)
        if n is not None and n != self.current:
            self.scrubbed.emit(n)


def _merged_runs(bars, xa: np.ndarray, xb: np.ndarray):
    """The bars' pixel spans [(colour, row), x0, x1], those of one colour and row that touch or
    overlap merged into one (a long walk's contacts are thousands of bars a few pixels apart:
    one rectangle each cost 50 ms a repaint)."""
    out = []
    groups: dict = {}
    for k, (_, _, colour, row) in enumerate(bars):
        groups.setdefault((colour.rgba(), row), (colour, row, []))[2].append(k)
    for colour, row, ks in groups.values():
        idx = np.array(ks)
        order = idx[np.argsort(xa[idx], kind="stable")]
        a, b = xa[order], np.maximum.accumulate(xb[order])
        starts = np.r_[0, np.flatnonzero(a[1:] > b[:-1] + 1.0) + 1]  # a gap of more than a pixel
        ends = np.r_[starts[1:] - 1, len(order) - 1]
        out += [((colour, row), float(a[i]), float(b[j])) for i, j in zip(starts, ends)]
    return out
