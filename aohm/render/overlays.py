"""Shapes the animator needs around the figure, as plain numpy line lists.

Each builder returns ``(segments (N, 2, 3), colours (N, 4))`` in world centimetres (or points
for dots); the renderer draws them with the same antialiased lines as the figure. Keeping them
GL-free lets tests check the geometry directly.
"""

from __future__ import annotations

import numpy as np

from aohm.render.theme import Theme

PLANES = ("xy", "yz", "zx")  # the 3-D cursor's plane modes, cycled in this order (docs/design.md)
_PLANE_AXES = {"xy": (0, 1), "yz": (1, 2), "zx": (2, 0)}
_PLANE_NORMAL = {"xy": 2, "yz": 0, "zx": 1}


def plane_normal(plane: str) -> np.ndarray:
    n = np.zeros(3)
    n[_PLANE_NORMAL[plane]] = 1.0
    return n


def _coloured(segments, colour) -> tuple[np.ndarray, np.ndarray]:
    segments = np.asarray(segments, np.float32).reshape(-1, 2, 3)
    return segments, np.broadcast_to(np.asarray(colour, np.float32), (len(segments), 4)).copy()


def polyline_segments(points) -> np.ndarray:
    p = np.asarray(points, float).reshape(-1, 3)
    return np.stack([p[:-1], p[1:]], axis=1) if len(p) > 1 else np.zeros((0, 2, 3))


def ground_grid(theme: Theme, extent: float = 200.0, step: float = 25.0, centre=(0.0, 0.0)):
    """Lines on the ground y = 0 every ``step`` cm out to ``extent``, the middle ones stronger."""
    cx = np.round(centre[0] / step) * step
    cz = np.round(centre[1] / step) * step
    ticks = np.arange(-extent, extent + step / 2, step)
    n = len(ticks)
    a = np.zeros((n, 2, 3))
    a[:, :, 0] = (ticks + cx)[:, None]
    a[:, 0, 2], a[:, 1, 2] = cz - extent, cz + extent
    b = np.zeros((n, 2, 3))
    b[:, :, 2] = (ticks + cz)[:, None]
    b[:, 0, 0], b[:, 1, 0] = cx - extent, cx + extent
    seg = np.concatenate([a, b]).astype(np.float32)
    col = np.tile(np.asarray(theme.grid, np.float32), (len(seg), 1))
    centre_lines = np.isclose(np.concatenate([ticks + cx, ticks + cz]), 0.0)
    col[centre_lines] = theme.grid_axis
    return seg, col


def axes_lines(theme: Theme, length: float = 30.0):
    """World axes from the origin: X red, Y green, Z blue."""
    seg = np.zeros((3, 2, 3), np.float32)
    seg[np.arange(3), 1, np.arange(3)] = length
    return seg, np.asarray(theme.axes, np.float32)


def cursor_lines(theme: Theme, xyz, plane: str = "xy", size: float = 40.0):
    """The 3-D cursor of positioning mode (thesis App. B, POSITION): a cross through the point
    along the three axes, and a square outline of the active plane around it."""
    p = np.asarray(xyz, float)
    cross = np.tile(p, (3, 2, 1))
    for k in range(3):
        cross[k, 0, k] -= size / 2
        cross[k, 1, k] += size / 2
    i, j = _PLANE_AXES[plane]
    corners = np.repeat(p[None], 4, axis=0)
    for c, (si, sj) in enumerate(((-1, -1), (1, -1), (1, 1), (-1, 1))):
        corners[c, i] += si * size
        corners[c, j] += sj * size
    square = np.stack([corners, np.roll(corners, -1, axis=0)], axis=1)
    seg = np.concatenate([cross, square]).astype(np.float32)
    col = np.empty((len(seg), 4), np.float32)
    col[:3] = theme.cursor
    col[3:] = theme.cursor_plane
    return seg, col


def onion_frames(frames: int, current: int, before: int = 3, after: int = 3):
    """0-based film indices around the current 1-based frame with their fade (thesis Fig.
    3.14 d–e shows key-frames and inbetweens together): (indices, alpha), current excluded."""
    c = current - 1
    idx = np.arange(max(c - before, 0), min(c + after, frames - 1) + 1)
    idx = idx[idx != c]
    reach = np.where(idx < c, before, after) + 1
    alpha = 1.0 - np.abs(idx - c) / reach
    return idx, 0.15 + 0.55 * alpha


#: most frame dots a motion path shows; a longer film (a capture) gets every k-th frame
MAX_PATH_DOTS = 120


def motion_path(points, keys, theme: Theme):
    """A joint's path through the film (thesis Figs. 3.15–3.17): the polyline through its
    positions (F, 3) and a dot at every frame, larger at key-frames. Dense films (captures,
    where every frame is a key) get an evenly thinned set of plain dots so the path stays
    readable. Returns (segments, colours, dot positions, dot colours, dot sizes)."""
    seg, col = _coloured(polyline_segments(points), theme.path)
    keys = np.asarray(keys, bool)
    pts = np.asarray(points, np.float32).reshape(-1, 3)
    n = len(pts)
    step = int(np.ceil(n / MAX_PATH_DOTS)) if n > MAX_PATH_DOTS else 1
    show_keys = keys.sum() <= MAX_PATH_DOTS
    take = np.zeros(n, bool)
    take[::step] = True
    if show_keys:
        take |= keys
    key_dot = keys[take] & show_keys
    dots = pts[take]
    dcol = np.where(key_dot[:, None], theme.path_key, theme.path).astype(np.float32)
    size = np.where(key_dot, 9.0, 5.0).astype(np.float32)
    return seg, col, dots, dcol, size


def feasible_mask(circle, alphas) -> np.ndarray:
    """Which swivel angles (radians) lie in the circle's feasible intervals: (lo, hi) radian
    pairs (:class:`aohm.kinematics.swivel.SwivelCircle`), which may wrap past ±π."""
    alphas = np.asarray(alphas, float)
    mask = np.zeros(len(alphas), bool)
    for lo, hi in circle.feasible:
        lo, hi = float(lo), float(hi)
        if hi - lo >= 2 * np.pi - 1e-12:
            return np.ones(len(alphas), bool)
        rel = np.mod(alphas - lo, 2 * np.pi)
        mask |= rel <= (hi - lo) % (2 * np.pi) + 1e-12
    return mask


def swivel_lines(circle, theme: Theme, samples: int = 360):
    """The elbow/knee circle of joint positioning (thesis section 3.2.1, ARC1 ∩ ARC2): feasible
    swivel angles in one colour, blocked ones in another, and spokes to the ends of each arc
    so the animator sees where the limits cut the circle."""
    alphas = np.linspace(-np.pi, np.pi, samples + 1)
    pts = np.asarray(circle.points(alphas), float).reshape(len(alphas), 3)
    ok = feasible_mask(circle, alphas)
    seg = np.stack([pts[:-1], pts[1:]], axis=1)
    mid_ok = ok[:-1] & ok[1:]
    col = np.where(mid_ok[:, None], theme.feasible, theme.blocked).astype(np.float32)
    centre = np.asarray(circle.centre, float)
    change = np.flatnonzero(ok[:-1] != ok[1:])
    spokes = np.stack([np.repeat(centre[None], len(change), 0), pts[change]], axis=1)
    scol = np.tile(np.asarray(theme.swivel_spoke, np.float32), (len(spokes), 1))
    return np.concatenate([seg, spokes]).astype(np.float32), np.concatenate([col, scol])


#: Colours of the balance overlay: the centre of mass in balance, out of it, and the support.
BALANCE_IN = (0.35, 0.90, 0.45, 1.0)
BALANCE_OUT = (1.00, 0.35, 0.30, 1.0)
SUPPORT = (0.95, 0.80, 0.30, 0.9)


def balance_lines(
    com, polygon, distance: float, radius: float = 4.0, floor: float = 0.0, rings: int = 24, margin: float = 0.0
):
    """The centre of mass as a wire ball (three rings), the plumb line to its floor point, a cross
    there, and the support polygon (x, z corners) on the floor. Green when the floor point is
    inside the support or within ``margin`` cm of it (the views pass ``aohm check``'s margin, so
    a figure on its toes, whose support is a line, is green when the check calls it balanced),
    red further out or with no support."""
    c = np.asarray(com, float)
    colour = BALANCE_IN if np.isfinite(distance) and distance <= margin else BALANCE_OUT
    t = np.linspace(0.0, 2.0 * np.pi, rings + 1)
    segs = []
    for a, b in ((0, 1), (1, 2), (0, 2)):
        ring = np.zeros((rings + 1, 3))
        ring[:, a], ring[:, b] = radius * np.cos(t), radius * np.sin(t)
        segs.append(polyline_segments(ring + c))
    foot = np.array([c[0], floor + 0.2, c[2]])
    segs.append(np.array([[c, foot]]))
    cross = np.array([[foot - [radius, 0, 0], foot + [radius, 0, 0]], [foot - [0, 0, radius], foot + [0, 0, radius]]])
    segs.append(cross)
    ball, ball_col = _coloured(np.concatenate(segs), colour)
    poly = np.asarray(polygon, float).reshape(-1, 2)
    if len(poly) >= 2:
        ring = np.column_stack([poly[:, 0], np.full(len(poly), floor + 0.2), poly[:, 1]])
        ring = np.concatenate([ring, ring[:1]]) if len(poly) > 2 else ring
        sup, sup_col = _coloured(polyline_segments(ring), SUPPORT)
        return np.concatenate([ball, sup]), np.concatenate([ball_col, sup_col])
    return ball, ball_col
