"""The dope sheet: the film's keys in time, one row per joint under a summary row of the
whole-pose keys (SAVE-FRAME's key-frames, thesis section 3.2.2). In a joint's row a ◆ is a key
of that joint: bright where the joint has a key of its own (``Film.joint_keys``), dim where it is
that joint's part of a whole key.

Select keys (click, Shift+click, or drag a box), then drag them to move them, Ctrl+drag to copy
them; G moves, S scales about the current frame and Shift+D copies with the mouse (a click or
Enter puts them down, Esc or a right click cancels). Each is one undo step on the window's
history (``aohm.editor.key_edits.RetimeSelectedKeys``), after which the film settles.

Speed: only the rows and frames in view are drawn; the marks of each kind go to Qt in one
``drawPoints`` call, squares drawn in a painter turned by 45° (diamonds), one per pixel column
and row, so a 55-joint capture with a key on every frame costs what the visible pixels cost.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF, QSize, Qt
from PySide6.QtGui import QColor, QFont, QPainter, QPen, QPixmap
from PySide6.QtWidgets import QDockWidget, QHBoxLayout, QScrollBar, QSizePolicy, QWidget

from aohm.ui.curve_drawing import bin_starts, polyline, segments
from aohm.ui.curve_view import nice_step
from aohm.ui.docks import install_dock
from aohm.ui.dope_editing import DopeEditing

LABEL, HEADER, ROW = 112, 18, 16
MARK = 7  # a diamond's side, pixels
BACKGROUND, STRIPE = QColor("#1e2127"), QColor("#23272e")
TEXT, GRID = QColor("#aab2bf"), QColor("#2f343d")
WHOLE, OWN, SUMMARY = QColor("#7d8590"), QColor("#e9ecef"), QColor("#ffa94d")
SELECTED, FRAME_LINE = QColor("#4dabf7"), QColor("#ffd43b")
_C = float(np.sqrt(0.5))


def diamonds(xs, ys):
    """Points that, drawn as squares in a painter turned by 45°, land on (xs, ys) as diamonds."""
    xs, ys = np.asarray(xs, float), np.asarray(ys, float)
    return polyline(_C * (xs + ys), _C * (ys - xs))


class DopeSheet(DopeEditing, QWidget):
    def __init__(self, session, push, parent=None):
        super().__init__(parent)
        self.session, self.push = session, push
        self.view = None  # (frame0, frame1), None: every frame
        self.top_row = 0  # the first row in view (0: the summary row)
        self.selection: set = set()  # {(1-based frame, joint or None)}
        self.readout = ""
        self._drag = None
        self._picture, self._picture_key = None, None
        self.scroll_bar = None
        self.setMinimumHeight(120)
        self.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Expanding)
        self.setFocusPolicy(Qt.ClickFocus)
        ev = session.events
        ev.film.connect(lambda *_: self._film_changed())
        ev.frame.connect(lambda *_: self.update())

    def sizeHint(self):
        return QSize(900, 300)

    def invalidate(self, values: bool = True) -> None:
        """Draw the picture again (it reads the film's keys afresh every time)."""
        self._picture_key = None
        self.update()

    def _film_changed(self) -> None:
        film = self.session.film
        keyed = film.keyed() if len(film) else None
        self.selection = {
            (f, j)
            for f, j in self.selection
            if keyed is not None and f <= len(film) and (film.keys[f - 1] if j is None else keyed[f - 1, j])
        }
        self._sync_scroll()
        self.invalidate()

    # --- geometry ------------------------------------------------------------------------------
    def rows(self) -> int:
        """Rows: the summary, then one per joint."""
        return 1 + len(self.session.skeleton)

    def visible_rows(self) -> int:
        return max(int((self.height() - HEADER) // ROW), 1)

    def _view(self):
        n = len(self.session.film)
        return self.view if self.view is not None else (0.5, max(n, 1) + 0.5)

    def fit_all(self) -> None:
        self.view = None
        self.invalidate()

    def x_of(self, frame):
        f0, f1 = self._view()
        w = max(self.width() - LABEL - 4, 1)
        return LABEL + (np.asarray(frame, float) - f0) / (f1 - f0) * w

    def frame_at(self, x: float) -> float:
        f0, f1 = self._view()
        w = max(self.width() - LABEL - 4, 1)
        return f0 + (x - LABEL) / w * (f1 - f0)

    def row_at(self, y: float) -> int | None:
        if y < HEADER:
            return None
        r = self.top_row + int((y - HEADER) // ROW)
        return r if r < self.rows() else None

    def y_of(self, row):
        return HEADER + (np.asarray(row, float) - self.top_row) * ROW + ROW / 2

    def _sync_scroll(self) -> None:
        bar = self.scroll_bar
        if bar is None:
            return
        bar.blockSignals(True)
        bar.setRange(0, max(self.rows() - self.visible_rows(), 0))
        bar.setPageStep(self.visible_rows())
        bar.setValue(self.top_row)
        bar.blockSignals(False)

    def scroll_to(self, row: int) -> None:
        self.top_row = int(min(max(row, 0), max(self.rows() - self.visible_rows(), 0)))
        self._sync_scroll()
        self.invalidate()

    def resizeEvent(self, e) -> None:
        self.scroll_to(self.top_row)
        super().resizeEvent(e)

    # --- which keys are where --------------------------------------------------------------------
    def keys_in_view(self, bin_px: float | None = None):
        """(frames 0-based, rows, kind) of every key mark in view, kind 0 whole-key part,
        1 a joint's own key, 2 the summary row's whole keys. ``bin_px``: one mark per run of
        that many pixels and row (the first frame of the run stands for it), for drawing."""
        film = self.session.film
        n = len(film)
        empty = np.zeros(0, int)
        if not n:
            return empty, empty, empty
        f0, f1 = self._view()
        i0, i1 = max(int(np.floor(f0)) - 1, 0), min(int(np.ceil(f1)), n)
        r0, r1 = self.top_row, min(self.top_row + self.visible_rows() + 1, self.rows())
        j0, j1 = max(r0 - 1, 0), max(r1 - 1, 0)
        whole = film.keys[i0:i1]
        own = film.joint_keys[i0:i1, j0:j1]
        at = np.arange(i0, i1)
        if bin_px is not None and i1 - i0 > (self.width() - LABEL) / bin_px:
            # many frames a pixel: whether each run of pixels holds a key, per row (no key lost)
            edges = bin_starts(self.x_of(at + 1), bin_px)
            whole, own, at = np.logical_or.reduceat(whole, edges), np.logical_or.reduceat(own, edges, axis=0), at[edges]
        frames, rows, kinds = [], [], []
        if r0 == 0:
            k = np.flatnonzero(whole)
            frames.append(at[k]), rows.append(np.zeros(len(k), int)), kinds.append(np.full(len(k), 2))
        if j1 > j0:
            f, j = np.nonzero(own | whole[:, None])
            frames.append(at[f]), rows.append(j + j0 + 1), kinds.append(own[f, j].astype(int))
        if not frames:
            return empty, empty, empty
        return np.concatenate(frames), np.concatenate(rows), np.concatenate(kinds)

    def selected_in_view(self):
        """(frames 0-based, rows) of the selected keys in the rows in view."""
        if not self.selection:
            return np.zeros(0, int), np.zeros(0, int)
        sel = np.array([(f - 1, 0 if j is None else j + 1) for f, j in self.selection], np.int64)
        r0, r1 = self.top_row, self.top_row + self.visible_rows() + 1
        sel = sel[(sel[:, 1] >= r0) & (sel[:, 1] < r1)]
        return sel[:, 0], sel[:, 1]

    # --- painting --------------------------------------------------------------------------------
    def paintEvent(self, e) -> None:
        p = QPainter(self)
        key = (
            id(self.session.film),
            self.session.revision,
            self._view(),
            self.top_row,
            self.width(),
            self.height(),
            frozenset(self.selection),
            self._preview_key(),
        )
        if self._picture is None or key != self._picture_key:
            self._picture = self.draw_picture()
            self._picture_key = key
        p.drawPixmap(0, 0, self._picture)
        cur = self.session.current
        if cur is not None:
            x = float(self.x_of(cur))
            if x >= LABEL:
                p.setPen(QPen(FRAME_LINE, 1))
                p.drawLine(QPointF(x, 0), QPointF(x, self.height()))
        band = self._drag.get("box") if self._drag else None
        if band is not None:
            p.setPen(QPen(SELECTED, 1, Qt.DashLine))
            p.setBrush(Qt.NoBrush)
            p.drawRect(QRectF(band[0], band[1]).normalized())
        if self.readout:
            p.setPen(TEXT)
            p.drawText(
                QRectF(LABEL + 4, 0, self.width() - LABEL - 8, HEADER), Qt.AlignRight | Qt.AlignVCenter, self.readout
            )
        p.end()

    def draw_picture(self) -> QPixmap:
        """The rows, their labels and every key mark in view, from scratch."""
        pm = QPixmap(max(self.width(), 1), max(self.height(), 1))
        pm.fill(BACKGROUND)
        p = QPainter(pm)
        p.setFont(QFont(p.font().family(), 8))
        film, sk = self.session.film, self.session.skeleton
        r0, r1 = self.top_row, min(self.top_row + self.visible_rows() + 1, self.rows())
        w = self.width()
        for r in range(r0, r1):
            if r % 2 == 0:
                p.fillRect(QRectF(0, float(self.y_of(r)) - ROW / 2, w, ROW), STRIPE)
        p.setPen(TEXT)
        for r in range(r0, r1):
            text = "Whole-pose keys" if r == 0 else sk.names[r - 1]
            p.drawText(QRectF(4, float(self.y_of(r)) - ROW / 2, LABEL - 8, ROW), Qt.AlignLeft | Qt.AlignVCenter, text)
        if len(film):
            f0, f1 = self._view()
            step = max(nice_step(f1 - f0, max(int((w - LABEL) / 80), 2)), 1.0)
            ticks = np.arange(max(np.ceil(f0 / step) * step, 1), f1, step)
            xs = self.x_of(ticks)
            p.setPen(QPen(GRID, 1))
            p.drawLines(segments(xs, HEADER, xs, self.height()))
            p.setPen(TEXT)
            for x, t in zip(xs.tolist(), ticks.tolist()):
                p.drawText(QRectF(x - 30, 0, 60, HEADER), Qt.AlignCenter, f"{t:g}")
            p.setClipRect(QRectF(LABEL, HEADER, w - LABEL, self.height() - HEADER))
            self._marks(p)
        p.end()
        return pm

    def _marks(self, p) -> None:
        frames, rows, kinds = self.keys_in_view(bin_px=MARK / 2)
        xs, ys = self.x_of(frames + 1), self.y_of(rows)
        p.save()
        p.rotate(45.0)
        p.setRenderHint(QPainter.Antialiasing, False)
        for kind, colour in ((0, WHOLE), (1, OWN), (2, SUMMARY)):
            m = kinds == kind
            if m.any():
                p.setPen(QPen(colour, MARK, Qt.SolidLine, Qt.SquareCap))
                p.drawPoints(diamonds(xs[m], ys[m]))
        sf, sr = self.selected_in_view()
        if len(sf):
            order = np.lexsort((sf, sr))
            sf, sr = sf[order], sr[order]
            sx = self.x_of(sf + 1)
            cell = sr * 1_000_000 + np.floor(sx / (MARK / 2)).astype(np.int64)
            keep = np.flatnonzero(np.r_[True, cell[1:] != cell[:-1]])
            moving = self._preview_key() is not None
            p.setPen(QPen(SELECTED.darker(160) if moving else SELECTED, MARK + 1, Qt.SolidLine, Qt.SquareCap))
            p.drawPoints(diamonds(sx[keep], self.y_of(sr[keep])))
            if moving:  # where they go
                to = self._preview_frames(sf[keep])
                p.setPen(QPen(SELECTED, MARK + 1, Qt.SolidLine, Qt.SquareCap))
                p.drawPoints(diamonds(self.x_of(to + 1), self.y_of(sr[keep])))
        p.restore()


class DopeDock(QDockWidget):
    def __init__(self, window):
        super().__init__("Dope sheet", window)
        self.setObjectName("dopeSheetDock")
        self.sheet = DopeSheet(window.session, window.push)
        bar = QScrollBar(Qt.Vertical)
        bar.valueChanged.connect(self.sheet.scroll_to)
        self.sheet.scroll_bar = bar
        body = QWidget()
        h = QHBoxLayout(body)
        h.setContentsMargins(2, 2, 2, 2)
        h.setSpacing(0)
        h.addWidget(self.sheet, 1)
        h.addWidget(bar)
        self.setWidget(body)
        self.sheet._sync_scroll()


def install(window) -> DopeDock:
    dock = install_dock(
        window,
        DopeDock(window),
        Qt.BottomDockWidgetArea,
        Qt.Vertical,
        320,
        "Dope sheet",
        "Ctrl+Shift+D",
        "the dope sheet: keys per joint over the frames; move, scale and copy them",
        "View",
        "dope_sheet",
    )
    window.dope_dock = dock
    return dock
