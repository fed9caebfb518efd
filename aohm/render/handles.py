"""The view handles of posing (Blender's pose-mode gizmos, adapted to the thesis's joints):
rings to turn the selected joint, one about each axis it turns about — one per degree of
freedom it has (thesis section 2.1: θ and φ swing the distal segment, ψ twists it; a flexion
joint has θ alone, with ψ if it twists) — and arrows to move the body along the world axes.

Plain numpy, no GL and no Qt: :func:`dof_axes` says about which world axis each degree of
freedom turns the joint, :func:`rings` and :func:`arrows` build the line lists the renderer
draws like the swivel circle, and :func:`nearest` finds the handle under the pointer from the
lines as a camera projects them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.model.rotation import joint_rotation

#: Ring colours by degree of freedom (θ, φ, ψ) and the arrows' by world axis (x, y, z), in
#: the usual red-green-blue; the handle under the pointer or being dragged is drawn in ACTIVE.
RING_COLOURS = ((0.95, 0.35, 0.35, 1.0), (0.40, 0.90, 0.40, 1.0), (0.40, 0.60, 1.00, 1.0))
ARROW_COLOURS = ((0.95, 0.35, 0.35, 1.0), (0.40, 0.90, 0.40, 1.0), (0.40, 0.60, 1.00, 1.0))
ACTIVE = (1.0, 0.85, 0.25, 1.0)
#: A turn axis shorter than this (radians per radian of the degree of freedom) means the
#: degree of freedom hardly turns the joint here (φ on the pole): drags are scaled by at least it.
WEAK_AXIS = 0.2
SAMPLES = 64  # segments per ring
STEP = 1e-4  # degrees of the central difference that finds a turn axis


@dataclass(frozen=True, eq=False)
class Handle:
    """One handle: a ring turning ``dof`` of ``joint``, or an arrow moving the body along ``axis``."""

    kind: str  # "ring" | "arrow"
    joint: int  # the joint turned (the root for an arrow)
    index: int  # the degree of freedom (ring: 0 θ, 1 φ, 2 ψ) or the world axis (arrow)
    centre: np.ndarray  # world cm
    axis: np.ndarray  # unit: the ring's normal (the turn axis), or the arrow's direction
    size: float  # ring radius, arrow length (cm)
    rate: float = 1.0  # ring: radians the joint turns per radian of its degree of freedom

    @property
    def key(self) -> tuple[str, int, int]:
        """Which handle this is, whatever the pose: (kind, joint, index)."""
        return (self.kind, self.joint, self.index)


def dof_axes(skeleton, posed, state, joint: int) -> tuple[np.ndarray, np.ndarray]:
    """World turn axes (3, 3) of the joint's three degrees of freedom, unit rows, and their
    rates (3,): changing degree of freedom k by a small δ turns the joint's distal segment by
    rate_k·δ about axis_k (a central difference of R_j = L·S(θ, φ, ψ)·C, the six turned states
    in one batch). A fixed degree of freedom gets its axis all the same (it is not shown)."""
    j = int(joint)
    state = np.asarray(state, float)
    par = skeleton.parents[j]
    parent = np.eye(3) if par < 0 else np.asarray(posed.rotations[par], float)
    steps = np.concatenate([np.zeros((1, 3)), STEP * np.eye(3), -STEP * np.eye(3)])
    r = joint_rotation(skeleton, j, state + steps)  # (7, 3, 3)
    m = (r[1:4] - r[4:7]) @ r[0].T / (2 * np.radians(STEP))  # [ω]× in the parent's frame
    w = np.stack([m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0], m[:, 1, 0] - m[:, 0, 1]], axis=1) / 2
    w = w @ parent.T
    rates = np.sqrt((w * w).sum(1))
    axes = np.empty((3, 3))
    for k in range(3):
        axes[k] = w[k] / rates[k] if rates[k] > 1e-9 else _any_normal(axes[k - 1] if k else np.array([1.0, 0.0, 0.0]))
    return axes, rates


def _cross(a, b) -> np.ndarray:
    """a × b for two 3-vectors (np.cross costs tens of microseconds on vectors this small)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _any_normal(v) -> np.ndarray:
    a = _cross(v, (0.0, 0.0, 1.0))
    if a @ a < 1e-12:
        a = _cross(v, (0.0, 1.0, 0.0))
    return a / np.sqrt(a @ a)


def joint_rings(skeleton, posed, state, joint: int, radius: float) -> list[Handle]:
    """The rings of one joint in its ``state`` (θ, φ, ψ): one per degree of freedom it has
    (``skeleton.free``)."""
    j = int(joint)
    axes, rates = dof_axes(skeleton, posed, state, j)
    centre = np.asarray(posed.positions[j], float)
    # the rings of one joint are drawn a little apart, so two with the same axis stay apart
    return [
        Handle("ring", j, k, centre, axes[k], radius * (1.0 - 0.12 * n), max(float(rates[k]), WEAK_AXIS))
        for n, k in enumerate(np.flatnonzero(skeleton.free[j]))
    ]


def body_arrows(posed, length: float) -> list[Handle]:
    """Arrows along world x, y and z from the root, to move the body."""
    centre = np.asarray(posed.positions[0], float)
    return [Handle("arrow", 0, k, centre, np.eye(3)[k], length) for k in range(3)]


_T = np.linspace(0.0, 2 * np.pi, SAMPLES + 1)
_COS, _SIN = np.cos(_T)[:, None], np.sin(_T)[:, None]


def ring_points(h: Handle) -> np.ndarray:
    """(SAMPLES + 1, 3) points round the ring, the first repeated at the end."""
    u = _any_normal(h.axis)
    v = _cross(h.axis, u)
    return h.centre + h.size * (_COS * u + _SIN * v)


def handle_segments(h: Handle) -> np.ndarray:
    """The handle's lines (N, 2, 3): a ring's polygon, an arrow's shaft and head."""
    if h.kind == "ring":
        p = ring_points(h)
        return np.stack([p[:-1], p[1:]], axis=1)
    tip = h.centre + h.size * h.axis
    side = _any_normal(h.axis) * h.size * 0.08
    back = tip - h.axis * h.size * 0.18
    return np.array([[h.centre + h.axis * h.size * 0.25, tip], [tip, back + side], [tip, back - side]])


def handle_lines(handles, active=None) -> tuple[np.ndarray, np.ndarray]:
    """Line segments and colours of the handles (``active``: the key of the one drawn
    highlighted)."""
    if not handles:
        return np.zeros((0, 2, 3), np.float32), np.zeros((0, 4), np.float32)
    segs, cols = [], []
    for h in handles:
        s = handle_segments(h)
        colour = ACTIVE if h.key == active else (RING_COLOURS if h.kind == "ring" else ARROW_COLOURS)[h.index]
        segs.append(s)
        cols.append(np.tile(np.asarray(colour, np.float32), (len(s), 1)))
    return np.concatenate(segs).astype(np.float32), np.concatenate(cols)


def nearest(handles, project, pixel, radius: float):
    """The handle whose lines pass nearest the pixel, within ``radius`` pixels, or None;
    ``project`` maps world points (..., 3) to pixels (..., 2) in the view under the pointer."""
    best, best_d = None, float(radius)
    p = np.asarray(pixel, float)
    for h in handles:
        s = np.asarray(project(handle_segments(h)), float)  # (N, 2, 2)
        d = _segment_distance(s[:, 0], s[:, 1], p)
        d = float(np.nanmin(d)) if np.isfinite(d).any() else np.inf
        if d <= best_d:
            best, best_d = h, d
    return best


def _segment_distance(a, b, p) -> np.ndarray:
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-12), 0.0, 1.0)
    return np.linalg.norm(a + t[:, None] * ab - p, axis=1)


def grab_point(h: Handle, project, pixel) -> np.ndarray:
    """The world point of a ring nearest the pixel (where a drag grabbed it)."""
    pts = ring_points(h)
    px = np.asarray(project(pts), float)
    d = np.hypot(px[:, 0] - pixel[0], px[:, 1] - pixel[1])
    return pts[int(np.nanargmin(d))]


def ring_turn(h: Handle, project, grabbed, motion) -> float:
    """Degrees the ring's degree of freedom turns for a pointer ``motion`` (pixels) from the
    point ``grabbed``: the turn whose motion of that point, as the view shows it, is nearest
    the pointer's (least squares along the ring's tangent there). Seen nearly edge-on the
    tangent is short on screen; it counts as at least a quarter of the ring's radius, so a
    small motion never makes a wild turn."""
    g = np.asarray(grabbed, float)
    tangent = np.cross(h.axis, g - h.centre)  # cm per radian
    eps = 1e-3
    a, b = np.asarray(project(np.stack([g, g + eps * tangent])), float)
    t = (b - a) / eps  # pixels per radian
    c0, c1 = np.asarray(project(np.stack([h.centre, g])), float)
    floor = 0.25 * float(np.hypot(*(c1 - c0)))
    n = float(np.hypot(*t))
    if not np.isfinite(n) or n < 1e-9:
        return 0.0
    if n < floor:
        t = t / n * floor
        n = floor
    radians = float(np.dot(np.asarray(motion, float), t)) / (n * n)
    return float(np.degrees(radians / h.rate))


def arrow_move(h: Handle, project, motion) -> np.ndarray:
    """World displacement (cm) along the arrow for a pointer ``motion`` (pixels): least
    squares along the arrow as the view shows it; an arrow pointing at the eye does not move."""
    a, b = np.asarray(project(np.stack([h.centre, h.centre + h.axis])), float)
    s = b - a  # pixels per cm
    n2 = float(np.dot(s, s))
    if not np.isfinite(n2) or n2 < 1e-6:
        return np.zeros(3)
    return h.axis * float(np.dot(np.asarray(motion, float), s)) / n2
