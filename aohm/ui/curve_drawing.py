"""Drawing a curve editor's or a dope sheet's marks fast: numpy arrays handed to QPainter in
one block (a QPolygonF read from bytes, not a QPointF per point from Python), long films
decimated to the pixel columns they cover, so a 10 000-frame channel costs what its width in
pixels costs, not what its frames do."""

from __future__ import annotations

import ctypes

import numpy as np
import shiboken6
from PySide6.QtCore import QByteArray, QDataStream
from PySide6.QtGui import QColor, QImage, QPolygonF

from aohm.model.rotation import direction


def _stream_polyline(xs, ys) -> QPolygonF:
    """A QPolygonF read from bytes (QDataStream's layout: count, then x y doubles)."""
    n = len(xs)
    pts = np.empty((n, 2), ">f8")
    pts[:, 0], pts[:, 1] = xs, ys
    data = QByteArray(np.array([n], ">u4").tobytes() + pts.tobytes())
    poly = QPolygonF()
    QDataStream(data) >> poly
    return poly


def _points_of(poly: QPolygonF, n: int) -> np.ndarray | None:
    """The (n, 2) doubles a QPolygonF of n points holds, as a numpy view of its own memory
    (its data() is its first QPointF, the points lie one after another), or None."""
    if not n:
        return None
    addr = shiboken6.getCppPointer(poly.data())[0]
    return np.ctypeslib.as_array((ctypes.c_double * (2 * n)).from_address(addr)).reshape(n, 2)


def _direct_works() -> bool:
    """Does writing through :func:`_points_of` change the polygon (this Qt build's layout)?"""
    try:
        poly = QPolygonF()
        poly.resize(2)
        _points_of(poly, 2)[:] = [[1.5, 2.5], [3.5, 4.5]]
        return (poly.at(0).x(), poly.at(1).y()) == (1.5, 4.5)
    except Exception:  # another binding's layout: the byte stream always works
        return False


_DIRECT = _direct_works()


def polyline(xs, ys) -> QPolygonF:
    """A QPolygonF from arrays in one block, written straight into the polygon's memory (five
    times faster than the byte stream, which stays the way where that cannot be done), instead
    of a QPointF per point from Python."""
    n = len(xs)
    if not _DIRECT or not n:
        return _stream_polyline(xs, ys)
    poly = QPolygonF()
    poly.resize(n)
    pts = _points_of(poly, n)
    pts[:, 0], pts[:, 1] = xs, ys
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


def one_per_column(xs: np.ndarray, size: float = 1.0) -> np.ndarray:
    """Indices of ``xs`` (pixels, ascending) keeping the first in each run of ``size`` pixels:
    the marks of keys closer than that are one mark (a 5-pixel mark every 2 pixels is a band
    already; drawing one per pixel only costs)."""
    if not len(xs):
        return np.zeros(0, int)
    b = np.floor(np.asarray(xs) / size).astype(np.int64)
    return np.flatnonzero(np.r_[True, b[1:] != b[:-1]])


def bin_starts(xs: np.ndarray, size: float) -> np.ndarray:
    """Indices where a new run of ``size`` pixels begins in ascending ``xs`` (for reduceat)."""
    return one_per_column(xs, size)


def segments(x0, y0, x1, y1) -> QPolygonF:
    """Line segments (x0, y0)–(x1, y1), arrays, as QPainter.drawLines reads a point list: one
    call strokes them all."""
    x0, y0, x1, y1 = (np.ravel(v) for v in np.broadcast_arrays(x0, y0, x1, y1))
    n = len(x0)
    xs = np.empty(2 * n)
    ys = np.empty(2 * n)
    xs[0::2], xs[1::2] = x0, x1
    ys[0::2], ys[1::2] = y0, y1
    return polyline(xs, ys)
