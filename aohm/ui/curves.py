"""The curve view (like Blender's Graph Editor, read-mostly): θ, φ, ψ of the selected
joint and the body's x, y, z over the frames, one lane per channel with its own scale, the
key-frames marked, the current frame as a line and the joint limits as bands (the allowed
values shaded; under a spherical polygon the θ band follows the frame's φ).

Click a lane to go to that frame (drag to scrub); drag a key's dot up or down to change its
value — one undo step per drag, the value kept inside the joint's limits. φ and ψ are drawn
unwrapped (350° → 370°, not back to 10°), so a wrap is no jump.

Speed: a long film's lane is decimated to one min/max span per pixel column and drawn as a
picture made with numpy (a 10 000-frame capture is one image per lane, not thousands of
segments for Qt to stroke); a short one is a polyline handed to Qt in one block through
QDataStream. The curves are kept in a picture until the film, the selection or the size
changes, so stepping through frames (playback) repaints only the picture and the frame line.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from PySide6.QtCore import QByteArray, QDataStream, QPointF, QRectF, QSize, Qt
from PySide6.QtGui import QColor, QFont, QImage, QPainter, QPen, QPixmap, QPolygonF
from PySide6.QtWidgets import QDockWidget, QSizePolicy, QWidget

from aohm.editor import commands as C
from aohm.errors import AohmError
from aohm.model.limits import DOF_NAMES
from aohm.model.pose import joint_limit_mask, wrapped_dofs
from aohm.model.rotation import direction
from aohm.ui.docks import install_dock

LEFT = 92       # label column, pixels
RIGHT = 8
BOTTOM = 16     # frame-number row
GAP = 4         # between lanes
KEY_RADIUS = 3.5
GRAB = 7.0      # pixels from a key's dot that still grab it
MANY_KEYS = 120  # more key marks than this in a lane are drawn as square points in one call
ROOT_LABELS = ("x", "y", "z")
COLOURS = ("#ff6b6b", "#51cf66", "#4dabf7", "#ffa94d", "#b197fc", "#63e6be")
BACKGROUND = QColor("#1e2127")
LANE = QColor("#262a31")
BAND = QColor(81, 207, 102, 38)
TEXT = QColor("#aab2bf")
FRAME_LINE = QColor("#ffd43b")


@dataclass
class Channel:
    label: str
    values: np.ndarray            # (F,) as drawn (φ, ψ unwrapped)
    unit: str
    joint: int | None             # None: the body's position
    dof: int                      # θ φ ψ index, or x y z
    band: tuple | None = None     # (lo, hi) constant, or "polygon" (θ under a limit patch)


def polyline(xs, ys) -> QPolygonF:
    """A QPolygonF from arrays in one block (QDataStream's layout: count, then x y doubles),
    instead of a QPointF per point from Python."""
    n = len(xs)
    pts = np.empty((n, 2), ">f8")
    pts[:, 0], pts[:, 1] = xs, ys
    data = QByteArray(np.array([n], ">u4").tobytes() + pts.tobytes())
    poly = QPolygonF()
    QDataStream(data) >> poly
    return poly


def column_extremes(values: np.ndarray, columns: int):
    """(xs in column units, y pairs): the min and max of each column's frames, in drawing
    order, so a long film is two points per pixel column and no spike is lost."""
    n = len(values)
    if n <= 2 * columns:
        return np.arange(n) * (columns / max(n - 1, 1)), values
    edges = np.linspace(0, n, columns + 1).astype(int)
    edges = np.unique(edges[:-1])
    lo = np.minimum.reduceat(values, edges)
    hi = np.maximum.reduceat(values, edges)
    xs = (edges / max(n - 1, 1)) * columns
    out_x = np.repeat(xs, 2)
    out_y = np.empty(2 * len(edges))
    out_y[0::2], out_y[1::2] = lo, hi
    return out_x, out_y


def column_spans(values: np.ndarray, columns: int):
    """(lo, hi) per pixel column of a long film: the extremes of the column's frames and of the
    last frame before it, so consecutive columns join without a gap."""
    n = len(values)
    edges = np.linspace(0, n, columns + 1).astype(int)[:-1]
    lo = np.minimum.reduceat(values, edges)
    hi = np.maximum.reduceat(values, edges)
    before = values[np.maximum(edges - 1, 0)]
    return np.minimum(lo, before), np.maximum(hi, before)


def span_image(top_px: np.ndarray, bottom_px: np.ndarray, height: int, colour: QColor) -> QImage:
    """A lane's decimated curve as a picture: in each pixel column, the pixels from the
    column's highest to its lowest value filled (what a one-pixel polyline through a min/max
    zigzag draws, without asking Qt to stroke thousands of segments)."""
    rows = np.arange(height, dtype=np.float32)[:, None]
    mask = (rows >= np.floor(top_px).astype(np.float32)) & (rows <= np.ceil(bottom_px).astype(np.float32))
    img = np.where(mask, np.uint32(colour.rgba()), np.uint32(0))  # 0xAARRGGBB words: ARGB32
    q = QImage(img.data, img.shape[1], height, 4 * img.shape[1], QImage.Format_ARGB32)
    q.array = img  # the QImage reads the array's memory: keep it alive with it
    return q


def frame_ticks(frames: int, count: int = 6) -> list[int]:
    """Frame numbers to label: 1, then round numbers (1, 2 or 5 × 10ⁿ apart), and the last."""
    if frames <= 1:
        return [1]
    raw = frames / count
    mag = 10 ** np.floor(np.log10(raw))
    step = max(1, int(next(m * mag for m in (1, 2, 5, 10) if m * mag >= raw)))
    ticks = [1, *(t for t in range(step, frames, step) if t > 1)]
    if frames - ticks[-1] < step / 2 and len(ticks) > 1:
        ticks.pop()
    return ticks + [frames]


def polygon_theta_limit(polygon, phi_deg: np.ndarray, steps: int = 16) -> np.ndarray:
    """The largest θ (degrees) inside the limit patch along each meridian φ (bisection from the
    pole, inside, towards the antipode, outside; 180°/2¹⁶ is finer than a pixel)."""
    phi = np.radians(np.asarray(phi_deg, float))
    lo = np.zeros(len(phi))
    hi = np.full(len(phi), np.pi)
    for _ in range(steps):
        mid = (lo + hi) / 2
        ok = polygon.contains_directions(direction(mid, phi), tol=0.0)
        lo = np.where(ok, mid, lo)
        hi = np.where(ok, hi, mid)
    return np.degrees(lo)


class CurveView(QWidget):
    def __init__(self, session, push=None, parent=None):
        super().__init__(parent)
        self.session = session
        self.push = push or (lambda make, quiet=False: self._push_direct(make))
        self._picture = None
        self._picture_key = None
        self._lanes: list = []       # (channel, top, height, lo, hi) as last drawn
        self._drag = None
        self.setMinimumHeight(180)
        self.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Expanding)
        self.setToolTip("click to go to a frame; drag a key's dot up or down to change it (limits kept)")
        ev = session.events
        for e in (ev.film, ev.selection):
            e.connect(lambda *_: self._changed())
        ev.frame.connect(lambda *_: self.update())
        ev.pose.connect(lambda *_: self._changed())

    def sizeHint(self):
        return QSize(900, 320)

    def _push_direct(self, make):
        history = getattr(self, "_history", None)
        if history is None:
            self._history = history = C.History()
        return history.push(make())

    def _changed(self) -> None:
        self._picture_key = None
        self.update()

    # --- what is drawn --------------------------------------------------------------------
    def channels(self) -> list[Channel]:
        s = self.session
        film, sk = s.film, s.skeleton
        out = []
        j = s.selected
        if j is not None and len(film):
            wrapped = wrapped_dofs(sk)[j]
            lim = sk.limits[j]
            for k in range(3):
                if not sk.free[j, k]:
                    continue
                v = film.angles[:, j, k]
                if wrapped[k] and k > 0:  # φ, ψ without a range: no jump at ±180°
                    v = np.degrees(np.unwrap(np.radians(v)))
                rng = lim.ranges[k]
                band = (rng.lo, rng.hi) if rng is not None else None
                if k == 0 and band is None and lim.polygon is not None:
                    band = "polygon"
                out.append(Channel(f"{sk.names[j]} {DOF_NAMES[k]}", v, "°", j, k, band))
        if len(film):
            for k in range(3):
                out.append(Channel(f"body {ROOT_LABELS[k]}", film.roots[:, k], "cm", None, k))
        return out

    def _plot_width(self) -> float:
        return max(self.width() - LEFT - RIGHT, 1)

    def x_of(self, frame) -> np.ndarray:
        n = len(self.session.film)
        return LEFT + (np.asarray(frame, float) - 1) / max(n - 1, 1) * self._plot_width()

    def frame_at(self, x: float) -> int:
        n = len(self.session.film)
        f = int(round((x - LEFT) / self._plot_width() * max(n - 1, 1))) + 1
        return min(max(f, 1), max(n, 1))

    def paintEvent(self, e) -> None:
        p = QPainter(self)
        key = (id(self.session.film), self.session.revision, self.session.selected, self.width(), self.height())
        if self._picture is None or key != self._picture_key:
            self._picture = self._draw_curves()
            self._picture_key = key
        p.drawPixmap(0, 0, self._picture)
        cur = self.session.current
        if cur is not None and len(self.session.film):
            x = float(self.x_of(cur))
            p.setPen(QPen(FRAME_LINE, 1))
            p.drawLine(QPointF(x, 0), QPointF(x, self.height() - BOTTOM))
        p.end()

    def _draw_curves(self) -> QPixmap:
        pm = QPixmap(max(self.width(), 1), max(self.height(), 1))
        pm.fill(BACKGROUND)
        p = QPainter(pm)
        p.setFont(QFont(p.font().family(), 8))
        chans = self.channels()
        self._lanes = []
        film = self.session.film
        if not chans:
            p.setPen(TEXT)
            p.drawText(QRectF(0, 0, self.width(), self.height()), Qt.AlignCenter,
                       "select a joint to see its curves" if len(film) else "no frames")
            p.end()
            return pm
        n = len(chans)
        lane_h = max((self.height() - BOTTOM - GAP * (n - 1)) / n, 8.0)
        width = self._plot_width()
        columns = int(width)
        keyed = film.keyed()
        sk = self.session.skeleton
        for i, ch in enumerate(chans):
            # the channel's keys: whole keys and its joint's own (the body's position: the root's)
            keys = np.flatnonzero(keyed[:, 0 if ch.joint is None else ch.joint])
            top = i * (lane_h + GAP)
            band_lo = band_hi = None
            if ch.band == "polygon":
                # the band at every fourth pixel column is smooth enough (the bisection is the cost)
                cols_frames = np.clip(np.round(np.linspace(0, len(film) - 1, max(columns // 4, 2))).astype(int),
                                      0, len(film) - 1)
                limit = polygon_theta_limit(sk.limits[ch.joint].polygon, film.angles[cols_frames, ch.joint, 1])
                band_lo, band_hi = 0.0, float(limit.max())
            elif ch.band is not None:
                band_lo, band_hi = ch.band
            vals = ch.values
            lo, hi = float(vals.min()), float(vals.max())
            if band_lo is not None:
                lo, hi = min(lo, band_lo), max(hi, band_hi)
            if hi - lo < 1e-9:
                lo, hi = lo - 1.0, hi + 1.0
            pad = 0.08 * (hi - lo)
            lo, hi = lo - pad, hi + pad
            self._lanes.append((ch, top, lane_h, lo, hi))

            def y_of(v, top=top, lo=lo, hi=hi):
                return top + lane_h - (np.asarray(v, float) - lo) / (hi - lo) * lane_h

            p.fillRect(QRectF(LEFT, top, width, lane_h), LANE)
            if ch.band == "polygon":  # the allowed θ at each column's φ
                xs = LEFT + np.linspace(0, width, len(limit))
                top_poly = polyline(np.r_[xs, xs[::-1]], np.r_[y_of(limit), np.full(len(xs), y_of(0.0))])
                p.setPen(Qt.NoPen)
                p.setBrush(BAND)
                p.drawPolygon(top_poly)
            elif band_lo is not None:
                ya, yb = float(y_of(band_hi)), float(y_of(band_lo))
                p.fillRect(QRectF(LEFT, ya, width, yb - ya), BAND)
            colour = QColor(COLOURS[i % len(COLOURS)])
            if len(vals) > 2 * columns:  # a long film: one min/max span per pixel column
                lo_c, hi_c = column_spans(vals, columns)
                img = span_image(y_of(hi_c) - top, y_of(lo_c) - top, int(np.ceil(lane_h)), colour)
                p.drawImage(QPointF(LEFT, top), img)
            else:
                cx, cy = column_extremes(vals, columns)
                p.setRenderHint(QPainter.Antialiasing, True)
                p.setPen(QPen(colour, 1.3))
                p.setBrush(Qt.NoBrush)
                p.drawPolyline(polyline(LEFT + cx, y_of(cy)))
            if len(keys):
                kx = self.x_of(keys + 1)
                keep = np.unique(kx.astype(int), return_index=True)[1]  # one mark per pixel column
                ky = y_of(vals[keys[keep]])
                if len(keep) > MANY_KEYS:  # one call for all: square points, no antialiasing
                    p.setPen(QPen(colour, 2 * KEY_RADIUS - 1, Qt.SolidLine, Qt.SquareCap))
                    p.drawPoints(polyline(kx[keep], ky))
                else:
                    p.setRenderHint(QPainter.Antialiasing, True)
                    p.setBrush(colour)
                    p.setPen(QPen(QColor("#1e2127"), 1))
                    for x, y in zip(kx[keep].tolist(), ky.tolist()):
                        p.drawEllipse(QPointF(x, y), KEY_RADIUS, KEY_RADIUS)
            p.setPen(TEXT)
            label = ch.label if ch.joint is None else DOF_NAMES[ch.dof] + " " + sk.names[ch.joint]
            p.drawText(QRectF(2, top, LEFT - 4, lane_h), Qt.AlignLeft | Qt.AlignVCenter | Qt.TextWordWrap, label)
            if lane_h >= 40:  # the lane's scale, where there is room for it
                p.drawText(QRectF(LEFT + 3, top, 80, lane_h), Qt.AlignLeft | Qt.AlignTop, f"{hi - pad:.4g} {ch.unit}")
                p.drawText(QRectF(LEFT + 3, top, 80, lane_h), Qt.AlignLeft | Qt.AlignBottom, f"{lo + pad:.4g} {ch.unit}")
        p.setPen(TEXT)
        y = self.height() - BOTTOM
        for f in frame_ticks(len(film)):
            x = min(max(float(self.x_of(f)), LEFT + 20), self.width() - 30)  # whole labels at the ends
            p.drawText(QRectF(x - 30, y, 60, BOTTOM), Qt.AlignCenter, str(f))
        p.end()
        return pm

    # --- mouse: go to a frame, drag a key's value -------------------------------------------
    def _lane_at(self, y: float):
        for lane in self._lanes:
            ch, top, h, lo, hi = lane
            if top <= y <= top + h:
                return lane
        return None

    def _key_at(self, lane, x: float, y: float) -> int | None:
        ch, top, h, lo, hi = lane
        keys = np.flatnonzero(self.session.film.keyed()[:, 0 if ch.joint is None else ch.joint])
        if not len(keys):
            return None
        kx = self.x_of(keys + 1)
        ky = top + h - (ch.values[keys] - lo) / (hi - lo) * h
        d = np.hypot(kx - x, ky - y)
        k = int(np.argmin(d))
        return int(keys[k]) + 1 if d[k] <= GRAB else None

    def mousePressEvent(self, e) -> None:
        if e.button() != Qt.LeftButton or not len(self.session.film):
            return
        pos = e.position()
        if self._picture_key is None or not self._lanes:
            self._picture = self._draw_curves()
        lane = self._lane_at(pos.y())
        frame = self._key_at(lane, pos.x(), pos.y()) if lane is not None else None
        if frame is not None:
            ch = lane[0]
            self._guarded(self.session.go_to, frame)
            start = float(ch.values[frame - 1])
            # the stored branch of an unwrapped φ or ψ, fixed for the whole drag
            base = 0.0 if ch.joint is None else float(self.session.pose.angles[ch.joint, ch.dof]) - start
            self._drag = {"lane": lane, "frame": frame, "gesture": C.new_gesture("curve"),
                          "start": start, "base": base, "moved": False}
            self.session.begin_gesture()
        else:
            self._drag = {"scrub": True}
            self._guarded(self.session.go_to, self.frame_at(pos.x()))

    def mouseMoveEvent(self, e) -> None:
        d = self._drag
        if d is None:
            return
        pos = e.position()
        if d.get("scrub"):
            f = self.frame_at(pos.x())
            if f != self.session.current:
                self._guarded(self.session.go_to, f)
            return
        ch, top, h, lo, hi = d["lane"]
        value = lo + (top + h - pos.y()) / h * (hi - lo)  # the lane's scale as it was at the press
        d["moved"] = True
        self.set_key_value(ch, value, d["start"], d["gesture"], d["base"])

    def mouseReleaseEvent(self, e) -> None:
        was, self._drag = self._drag, None
        if was is not None and not was.get("scrub"):
            self._guarded(self.session.settle)     # the inbetweens follow the dragged key

    def set_key_value(self, ch: Channel, value: float, start: float, gesture=None, base: float | None = None):
        """Set the channel's value at the current frame (a key being dragged), kept inside the
        joint's limits: past a limit it stops at the limit (bisection between the value the drag
        began at, inside, and the asked one)."""
        s = self.session
        if ch.joint is None:
            root = s.pose.root.copy()
            root[ch.dof] = value
            return self.push(lambda: C.TranslateBody(s, to=root, gesture=gesture), quiet=True)
        j, k = ch.joint, ch.dof
        if base is None:  # the stored branch of an unwrapped φ or ψ
            base = float(s.pose.angles[j, k] - ch.values[s.current - 1])
        state = s.pose.angles[j].copy()
        state[k] = base + value
        if not joint_limit_mask(s.skeleton, j, state[None])[0]:
            inside = state.copy()
            inside[k] = base + start
            a, b = start, value
            for _ in range(40):
                mid = (a + b) / 2
                inside[k] = base + mid
                if joint_limit_mask(s.skeleton, j, inside[None], strict=True)[0]:
                    a = mid
                else:
                    b = mid
            state[k] = base + a
        return self.push(lambda: C.RotateJoint(s, j, k, float(state[k]), gesture=gesture), quiet=True)

    def _guarded(self, fn, *args):
        try:
            fn(*args)
        except AohmError as err:
            self.session.say(str(err), "error")


class CurveDock(QDockWidget):
    def __init__(self, window):
        super().__init__("Curves", window)
        self.setObjectName("curveDock")
        self.view = CurveView(window.session, push=window.push, parent=self)
        self.setWidget(self.view)


def install(window) -> CurveDock:
    dock = install_dock(window, CurveDock(window), Qt.BottomDockWidgetArea, Qt.Vertical, 320, "Curves", "Ctrl+Shift+G",
                        "the curve view: θ φ ψ of the selected joint and the body's x y z over the frames",
                        "View", "curves")
    window.curve_dock = dock
    return dock
