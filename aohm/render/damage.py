"""What changed on the canvas since its last picture: the rectangles a draw must redo.

Posing moves a few segments, a frame step or playback moves the figure, and the rest of the
picture (the grid, the titles, the onion ghosts, a motion path) stays as it was. On software
OpenGL every pixel drawn, read back, painted by Qt and sent to the X server costs, so the
canvas redraws only the part of each view where something moved: the box of every segment
whose joint matrix changed, every joint dot that moved or changed colour, the overlay lines
(swivel circle, 3-D cursor) and the onion-skin ghosts when they changed — each where it was and where it is
now, padded by the widest line and dot. Inside those rectangles the draw is the full one
(the still picture copied in, then every figure and overlay drawn, clipped), so the picture
is the same, pixel for pixel, as a redraw of everything. Anything that does not move with the
pose (the views, the still picture under the figure, a motion path, reach envelopes, a
caption) changing means a full redraw.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Pixels around a moved point: the widest line's half width plus its soft edge (1.75), the
#: selected joint's dot (radius 6) and rounding.
PAD = 8


@dataclass
class Content:
    """What one draw put over the still picture, to compare with the next draw."""

    key: tuple  # must be equal for a partial redraw (see module doc)
    matrices: np.ndarray  # (J, 3, 4) the current figure's joint matrices
    box_points: np.ndarray  # (V, 3) world positions of its box vertices
    vertex_joint: np.ndarray  # (V,) the joint each box vertex moves with
    dots: np.ndarray  # the joint dots (records with "pos"), in drawing order
    lines: bytes  # the overlay line records that move with the pose (swivel, cursor)
    line_points: np.ndarray  # (N, 3) their end points
    ghosts: bytes = b""  # the onion-skin figures (matrices and colours) in the picture under it
    ghost_points: np.ndarray | None = None  # (G, 3) their box vertices


def _moved_points(prev: Content, cur: Content) -> np.ndarray | None:
    """World points bounding everything that changed (old and new places); None: cannot tell."""
    if prev.matrices.shape != cur.matrices.shape or prev.box_points.shape != cur.box_points.shape:
        return None
    pts = []
    moved = (prev.matrices != cur.matrices).reshape(len(cur.matrices), -1).any(1)
    if moved.any():
        on = moved[cur.vertex_joint]
        pts += [prev.box_points[on], cur.box_points[on]]
    if len(prev.dots) != len(cur.dots):  # a dot came or went (the swivel's, the cursor's)
        pts += [prev.dots["pos"], cur.dots["pos"]]
    elif len(cur.dots):
        a = prev.dots.view(np.uint8).reshape(len(prev.dots), -1)
        b = cur.dots.view(np.uint8).reshape(len(cur.dots), -1)
        changed = (a != b).any(1)
        if changed.any():
            pts += [prev.dots["pos"][changed], cur.dots["pos"][changed]]
    if prev.lines != cur.lines:
        pts += [prev.line_points, cur.line_points]
    if prev.ghosts != cur.ghosts:  # a step with onion skin: the ghosts moved in the picture below
        pts += [p for p in (prev.ghost_points, cur.ghost_points) if p is not None]
    pts = [np.asarray(p, float).reshape(-1, 3) for p in pts if len(p)]
    return np.concatenate(pts) if pts else np.zeros((0, 3))


def changed_rects(prev: Content | None, cur: Content, ports) -> list[tuple[str, tuple]] | None:
    """[(view name, (x, y, w, h) in GL pixels, rows from the bottom)] to redraw, at most one
    per view; [] when nothing changed; None for everything.

    ``ports``: (name, GL rectangle of the view, 4×4 view-projection matrix) per view."""
    if prev is None or prev.key != cur.key:
        return None
    pts = _moved_points(prev, cur)
    if pts is None:
        return None
    if not len(pts):
        return []
    if not np.isfinite(pts).all():
        return [(name, rect) for name, rect, _ in ports]
    homo = np.concatenate([pts, np.ones((len(pts), 1))], 1)
    out = []
    for name, (vx, vy, vw, vh), m in ports:
        clip = homo @ np.asarray(m, float).T
        w = clip[:, 3]
        if (w <= 1e-9).any():  # behind a perspective eye: the line is cut somewhere in view
            out.append((name, (vx, vy, vw, vh)))
            continue
        x = vx + (clip[:, 0] / w + 1) * 0.5 * vw
        y = vy + (clip[:, 1] / w + 1) * 0.5 * vh
        x0 = max(int(np.floor(x.min())) - PAD, vx)
        x1 = min(int(np.ceil(x.max())) + PAD, vx + vw)
        y0 = max(int(np.floor(y.min())) - PAD, vy)
        y1 = min(int(np.ceil(y.max())) + PAD, vy + vh)
        if x1 > x0 and y1 > y0:
            out.append((name, (x0, y0, x1 - x0, y1 - y0)))
    return out
