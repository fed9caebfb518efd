"""The curve editor's plot (a graph editor, as Blender's or Maya's): several channels over the
frames on one value axis, the keys marked, the current frame as a line, the limits of the
active channel as a band, and the selected key's tangent handles and its gap's ease handles.

- Click a key to select it (and go to its frame); drag it up or down to change its value, the
  value under the pointer shown beside it. The value stops at the joint's limits with the
  message the sliders give (the editor's own limit code: ``RotateJoint(stop_at_limit=True)``).
  Press elsewhere to go to a frame (drag to scrub).
- A free key's handles drag its tangent (the key's tension: how long the Kochanek–Bartels
  tangent is); the two ▲ under the selected key's gap drag its ease in and ease out.
- Home fits every shown channel, F frames the selected key with its neighbours; the wheel zooms
  the frames (Ctrl: the values), the middle button pans.

Every edit goes through the window's ``push``: one undo history for the window. Speed: a
channel with more frames than pixel columns is decimated to one min/max pair per column, keys
to one mark per column, all handed to Qt as arrays (``aohm.ui.curve_drawing``); the picture is
kept until the film, the channels, the view or the selection changes.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF, QSize, Qt, Signal
from PySide6.QtGui import QColor, QFont, QPainter, QPen, QPixmap
from PySide6.QtWidgets import QSizePolicy, QWidget

from aohm.model.gaps import TANGENTS
from aohm.ui.curve_channels import Channel, channel, colour_of, key_rows
from aohm.ui.curve_drawing import bin_starts, one_per_column, polygon_theta_limit, polyline, segments
from aohm.ui.curve_editing import CurveEditing

LEFT, RIGHT, TOP, BOTTOM = 52, 6, 6, 18
HANDLE = 36.0  # pixels from a key to its handle's end
BACKGROUND, PLOT = QColor("#1e2127"), QColor("#23272e")
GRID, TEXT = QColor("#2f343d"), QColor("#aab2bf")
BAND = QColor(81, 207, 102, 34)
FRAME_LINE, SELECTED = QColor("#ffd43b"), QColor("#ffffff")


def nice_step(span: float, count: int) -> float:
    """A round step (1, 2 or 5 × 10ⁿ) giving about ``count`` ticks over ``span``."""
    raw = max(span, 1e-12) / max(count, 1)
    mag = 10 ** np.floor(np.log10(raw))
    return float(next(m * mag for m in (1, 2, 5, 10) if m * mag >= raw))


class CurveEditor(CurveEditing, QWidget):
    #: the selected key changed: (ChannelId, 1-based frame) or None
    keySelected = Signal(object)

    def __init__(self, session, push, parent=None):
        super().__init__(parent)
        self.session, self.push = session, push
        self.shown: list = []  # ChannelIds drawn, in order
        self.view = None  # (frame0, frame1, value0, value1), None: fit all
        self.selected_key = None  # (ChannelId, 0-based row)
        self.readout = ""  # the value under the pointer while dragging
        self._drag = None
        self._picture, self._picture_key, self._chans, self._fit = None, None, {}, None
        self.setMinimumHeight(140)
        self.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Expanding)
        self.setFocusPolicy(Qt.ClickFocus)
        self.setMouseTracking(False)
        ev = session.events
        # the inbetweens settle in place (no new revision): a film event draws the values again;
        # a pose edit brings a new revision, which the picture's key sees, and playing through
        # frames moves only the frame line over the kept picture
        ev.film.connect(lambda *_: self.invalidate(values=True))
        for e in (ev.pose, ev.frame):
            e.connect(lambda *_: self.update())

    def sizeHint(self):
        return QSize(900, 300)

    def invalidate(self, values: bool = False) -> None:
        """Draw the picture again (``values``: the channels' values read afresh too)."""
        self._picture_key = None
        if values:
            self._chans, self._fit = {}, None
        self.update()

    def set_channels(self, ids) -> None:
        self.shown = list(ids)
        self.invalidate()

    # --- what is drawn and where ------------------------------------------------------------
    def channels(self) -> list[Channel]:
        film = self.session.film
        return [channel(film, c) for c in self.shown] if len(film) else []

    def _channel_map_key(self):
        return id(self.session.film), self.session.revision, tuple(self.shown), len(self.session.film)

    def _channel_map(self) -> dict:
        key = self._channel_map_key()
        if self._chans.get("key") != key:
            self._chans = {"key": key, "by": {c.id: c for c in self.channels()}}
        return self._chans["by"]

    def fit_all(self) -> None:
        self.view = None
        self.invalidate()

    def _fitted(self, rows=None) -> tuple[float, float, float, float]:
        """The view holding every shown channel's values at ``rows`` (0-based; all frames by
        default), with a margin."""
        n = len(self.session.film)
        chans = list(self._channel_map().values())
        sl = slice(None) if rows is None else slice(int(rows[0]), int(rows[1]) + 1)
        vals = [c.values[sl] for c in chans if len(c.values[sl])]
        lo = min((float(v.min()) for v in vals), default=-1.0)
        hi = max((float(v.max()) for v in vals), default=1.0)
        if hi - lo < 1e-9:
            lo, hi = lo - 1.0, hi + 1.0
        pad = 0.08 * (hi - lo)
        a, b = (1, max(n, 2)) if rows is None else (int(rows[0]) + 1, int(rows[1]) + 1)
        if b - a < 2:
            a, b = a - 1, b + 1
        return float(a), float(b), lo - pad, hi + pad

    def frame_selected(self) -> None:
        """The selected key (or the current frame) with the keys on either side of it."""
        film = self.session.film
        if not len(film):
            return
        row = self.selected_key[1] if self.selected_key else (self.session.current or 1) - 1
        cid = self.selected_key[0] if self.selected_key else (self.shown[0] if self.shown else None)
        keys = key_rows(film, cid) if cid is not None else np.flatnonzero(film.keys)
        before, after = keys[keys < row], keys[keys > row]
        a = int(before[-1]) if len(before) else max(row - 5, 0)
        b = int(after[0]) if len(after) else min(row + 5, len(film) - 1)
        self.view = self._fitted((a, b))
        self.invalidate()

    def _view(self):
        if self.view is not None:
            return self.view
        key = (self._channel_map_key(), self.width(), self.height())
        if self._fit is None or self._fit[0] != key:  # min/max of every channel: once per change
            self._fit = (key, self._fitted())
        return self._fit[1]

    def _plot(self) -> QRectF:
        return QRectF(LEFT, TOP, max(self.width() - LEFT - RIGHT, 1), max(self.height() - TOP - BOTTOM, 1))

    def x_of(self, frame):
        f0, f1, _, _ = self._view()
        r = self._plot()
        return r.left() + (np.asarray(frame, float) - f0) / (f1 - f0) * r.width()

    def y_of(self, value):
        _, _, v0, v1 = self._view()
        r = self._plot()
        return r.top() + (v1 - np.asarray(value, float)) / (v1 - v0) * r.height()

    def frame_at(self, x: float) -> float:
        f0, f1, _, _ = self._view()
        r = self._plot()
        return f0 + (x - r.left()) / r.width() * (f1 - f0)

    def value_at(self, y: float) -> float:
        _, _, v0, v1 = self._view()
        r = self._plot()
        return v1 - (y - r.top()) / r.height() * (v1 - v0)

    # --- painting ----------------------------------------------------------------------------
    def paintEvent(self, e) -> None:
        p = QPainter(self)
        key = (
            id(self.session.film),
            self.session.revision,
            tuple(self.shown),
            self._view(),
            self.width(),
            self.height(),
            self.selected_key and (self.selected_key[0], self.selected_key[1]),
        )
        if self._picture is None or key != self._picture_key:
            self._picture = self.draw_picture()
            self._picture_key = key
        p.drawPixmap(0, 0, self._picture)
        cur = self.session.current
        r = self._plot()
        if cur is not None and len(self.session.film):
            x = float(self.x_of(cur))
            if r.left() <= x <= r.right():
                p.setPen(QPen(FRAME_LINE, 1))
                p.drawLine(QPointF(x, r.top()), QPointF(x, r.bottom()))
        d = self._drag
        if d and "handle" in d and self.selected_key:  # the handle being dragged: key → pointer
            ch = self._channel_map().get(d["cid"])
            if ch is not None:
                key = QPointF(float(self.x_of(d["row"] + 1)), float(self.y_of(ch.values[d["row"]])))
                p.setPen(QPen(SELECTED, 1))
                p.drawLine(key, d["at"])
        if d and self.readout:
            pos = self._drag.get("at", QPointF(r.center()))
            p.setPen(SELECTED)
            p.drawText(QRectF(pos.x() + 10, pos.y() - 22, 320, 18), Qt.AlignLeft | Qt.AlignVCenter, self.readout)
        p.end()

    def draw_picture(self) -> QPixmap:
        """Everything but the frame line and the readout, from scratch."""
        pm = QPixmap(max(self.width(), 1), max(self.height(), 1))
        pm.fill(BACKGROUND)
        p = QPainter(pm)
        p.setFont(QFont(p.font().family(), 8))
        r = self._plot()
        p.fillRect(r, PLOT)
        film = self.session.film
        chans = self._channel_map()
        if not chans or not len(film):
            p.setPen(TEXT)
            p.drawText(
                r,
                Qt.AlignCenter,
                "choose channels on the left (a joint's θ φ ψ, the body's x y z)" if len(film) else "no frames",
            )
            p.end()
            return pm
        f0, f1, v0, v1 = self._view()
        self._grid(p, r, f0, f1, v0, v1)
        p.setClipRect(r)
        active = self.selected_key[0] if self.selected_key else next(iter(chans))
        if active in chans:
            self._band(p, r, chans[active], f0, f1)
        i0 = max(int(np.floor(f0)) - 2, 0)
        i1 = min(int(np.ceil(f1)), len(film) - 1)
        columns = int(r.width())
        # what every channel shares, worked out once: the frames' columns, and each joint's keys
        xs = self.x_of(np.arange(i0, i1 + 1) + 1)
        dense = len(xs) > 2 * columns  # one min/max pair per pixel column
        edges = bin_starts(xs, 1.0) if dense else None
        px = np.repeat(xs[edges], 2) if dense else xs
        marks: dict = {}
        p.setRenderHint(QPainter.Antialiasing, not dense)
        for ch in chans.values():
            colour = QColor.fromHsv(*colour_of(ch.id))
            sub = ch.values[i0 : i1 + 1]
            if dense:
                py = np.empty(2 * len(edges))
                py[0::2], py[1::2] = np.minimum.reduceat(sub, edges), np.maximum.reduceat(sub, edges)
            else:
                py = sub
            # a pen wider than one pixel goes through Qt's stroker: 7 ms for a 10 000-frame
            # curve instead of 0.7; the active channel is wider only where it has few points
            wide = ch.id == active and len(px) < 400
            p.setPen(QPen(colour.lighter(115) if ch.id == active else colour, 1.5 if wide else 1.0))
            p.drawPolyline(polyline(px, self.y_of(py)))
            owner = 0 if ch.joint is None else ch.joint
            if owner not in marks:
                keys = key_rows(film, ch.id)
                keys = keys[(keys >= i0) & (keys <= i1)]
                kx = self.x_of(keys + 1)
                keep = one_per_column(kx, 2.0)  # a 5-pixel mark every 2 pixels is a band already
                marks[owner] = (kx[keep], keys[keep])
            kx, keys = marks[owner]
            ch.mark_pen = QPen(colour.lighter(130), 5, Qt.SolidLine, Qt.SquareCap)
            ch.marks = (kx, self.y_of(ch.values[keys]))
        p.setRenderHint(QPainter.Antialiasing, False)  # the marks over every curve
        for ch in chans.values():
            p.setPen(ch.mark_pen)
            p.drawPoints(polyline(*ch.marks))
        if self.selected_key and self.selected_key[0] in chans:
            self._selected(p, chans[self.selected_key[0]], self.selected_key[1])
        p.setClipping(False)
        p.end()
        return pm

    def _grid(self, p, r, f0, f1, v0, v1) -> None:
        fs = nice_step(f1 - f0, max(int(r.width() / 90), 2))
        vs = nice_step(v1 - v0, max(int(r.height() / 40), 2))
        ft = np.arange(np.ceil(f0 / fs) * fs, f1 + 1e-9, fs)
        vt = np.arange(np.ceil(v0 / vs) * vs, v1 + 1e-9, vs)
        p.setPen(QPen(GRID, 1))
        xs, ys = self.x_of(ft), self.y_of(vt)
        p.drawLines(segments(xs, r.top(), xs, r.bottom()))
        p.drawLines(segments(r.left(), ys, r.right(), ys))
        p.setPen(TEXT)
        for x, f in zip(xs.tolist(), ft.tolist()):
            p.drawText(QRectF(x - 30, r.bottom() + 1, 60, BOTTOM - 2), Qt.AlignCenter, f"{f:g}")
        for y, v in zip(ys.tolist(), vt.tolist()):
            p.drawText(QRectF(0, y - 8, LEFT - 4, 16), Qt.AlignRight | Qt.AlignVCenter, f"{v:.4g}")

    def _band(self, p, r, ch: Channel, f0, f1) -> None:
        """The active channel's allowed values (under a limit polygon: the θ the frame's φ allows)."""
        if ch.band is None:
            return
        p.setPen(Qt.NoPen)
        p.setBrush(BAND)
        if ch.band == "polygon":
            film = self.session.film
            # a sample every 20 pixels (the bisection is the cost), to 0.2°
            cols = min(max(int(r.width()) // 20, 2), 64)
            frames = np.clip(np.round(np.linspace(f0, f1, cols)).astype(int) - 1, 0, len(film) - 1)
            limit = polygon_theta_limit(
                self.session.skeleton.limits[ch.joint].polygon, film.angles[frames, ch.joint, 1], steps=10
            )
            xs = self.x_of(frames + 1)
            p.drawPolygon(polyline(np.r_[xs, xs[::-1]], np.r_[self.y_of(limit), np.full(len(xs), self.y_of(0.0))]))
            return
        ya, yb = float(self.y_of(ch.band[1])), float(self.y_of(ch.band[0]))
        p.drawRect(QRectF(r.left(), ya, r.width(), yb - ya))

    # --- the selected key: its handles and its gap's ease -------------------------------------
    def handle_slopes(self, ch: Channel, row: int) -> tuple[float, float]:
        """(in, out) slopes, value per frame, of the key's tangent as its type makes it."""
        film = self.session.film
        v, n = ch.values, len(film)
        kind = TANGENTS[int(film.tangent[row])]
        keys = key_rows(film, ch.id)
        i = int(np.searchsorted(keys, row))
        prev = int(keys[i - 1]) if i > 0 else None
        nxt = int(keys[i + 1]) if i + 1 < len(keys) else None
        if kind == "flat":
            return 0.0, 0.0
        if kind == "free" and prev is not None and nxt is not None:
            s = (1 - film.tcb[row, 0]) * (v[nxt] - v[prev]) / (nxt - prev)
            return float(s), float(s)
        back = float(v[row] - v[row - 1]) if row > 0 else 0.0
        ahead = float(v[row + 1] - v[row]) if row + 1 < n else 0.0
        if kind == "stepped":
            ahead = 0.0
        if kind == "linear" and nxt is not None:
            ahead = float(v[nxt] - v[row]) / (nxt - row)
        return back, ahead

    def handle_points(self, ch: Channel, row: int):
        """(key, in-handle end, out-handle end) in pixels."""
        kx, ky = float(self.x_of(row + 1)), float(self.y_of(ch.values[row]))
        f0, f1, v0, v1 = self._view()
        r = self._plot()
        px_frame, px_value = r.width() / (f1 - f0), r.height() / (v1 - v0)
        out = []
        for sign, slope in zip((-1.0, 1.0), self.handle_slopes(ch, row)):
            dx, dy = px_frame, -slope * px_value
            length = max(np.hypot(dx, dy), 1e-12)
            out.append(QPointF(kx + sign * HANDLE * dx / length, ky + sign * HANDLE * dy / length))
        return QPointF(kx, ky), out[0], out[1]

    def ease_points(self, row: int):
        """The x of the ease-in and ease-out marks of the gap whole key ``row`` starts, or None."""
        film = self.session.film
        if not film.keys[row]:
            return None
        after = np.flatnonzero(film.keys[row + 1 :])
        if not len(after):
            return None
        nxt = row + 1 + int(after[0])
        span = nxt - row
        ein, eout = film.ease[row]
        return float(self.x_of(row + 1 + ein * span)), float(self.x_of(nxt + 1 - eout * span)), nxt

    def _selected(self, p, ch: Channel, row: int) -> None:
        key, hin, hout = self.handle_points(ch, row)
        p.setRenderHint(QPainter.Antialiasing, True)
        free = TANGENTS[int(self.session.film.tangent[row])] == "free"
        p.setPen(QPen(SELECTED if free else TEXT, 1, Qt.SolidLine if free else Qt.DashLine))
        p.drawLine(hin, hout)
        p.setBrush(SELECTED if free else Qt.NoBrush)
        for h in (hin, hout):
            p.drawEllipse(h, 3.0, 3.0)
        p.setBrush(SELECTED)
        p.drawEllipse(key, 4.5, 4.5)
        ease = self.ease_points(row)
        if ease is not None:
            y = self._plot().bottom()
            p.setBrush(FRAME_LINE)
            p.setPen(Qt.NoPen)
            for x in ease[:2]:
                p.drawPolygon(polyline(np.array([x - 5, x + 5, x]), np.array([y, y, y - 8])))
