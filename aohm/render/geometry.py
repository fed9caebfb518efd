"""Static box geometry of the figure and the per-joint matrices that place it.

Thesis section 2.2 draws each segment as a box of five equidistant rectangles joined by edges
and transforms only the 8 corners of the two end rectangles, interpolating the 12 middle ones
at u = 0.25, 0.5, 0.75. On a GPU the saving moves to the bus: the 20 vertices per segment stay
on the GPU for good, each frame uploads one 3×4 matrix per joint, and the vertex shader
transforms the two end corners of a vertex's edge of the box and interpolates between them.
"""

from __future__ import annotations

import numpy as np

from aohm.kinematics.fk import RECTANGLE_STATIONS, Posed, box_corners
from aohm.model.skeleton import Skeleton

#: Static vertex record: joint index, end corners c0 (proximal) and c1 (distal) in the rest
#: frame relative to the joint, station u along the segment.
VERTEX_DTYPE = np.dtype([("joint", "<i4"), ("c0", "<f4", 3), ("c1", "<f4", 3), ("u", "<f4")])

#: What the GPU holds per edge corner: both ends of the edge in the form above.
EDGE_DTYPE = np.dtype(
    [
        ("joint", "<i4"),
        ("a0", "<f4", 3),
        ("a1", "<f4", 3),
        ("au", "<f4"),
        ("b0", "<f4", 3),
        ("b1", "<f4", 3),
        ("bu", "<f4"),
        ("corner", "<f4", 2),
    ]
)
#: corners of a line's quad: (end a = 0 / b = 1, side −1 / +1), and its two triangles
QUAD_CORNERS = np.array([(0, -1), (0, 1), (1, -1), (1, 1)], np.float32)
QUAD_TRIANGLES = np.array([0, 1, 2, 2, 1, 3])


class FigureGeometry:
    """Vertices (J·20) and line indices of the wire-frame box model of one skeleton."""

    def __init__(self, skeleton: Skeleton):
        self.skeleton = skeleton
        corners = box_corners(skeleton)  # (J, 2, 4, 3)
        # joints whose segment has no length (a bare tip) draw no box
        drawn = np.flatnonzero(skeleton.segment_lengths > 1e-6)
        stations = np.asarray(RECTANGLE_STATIONS, np.float32)
        s, c = len(stations), 4
        verts = np.zeros((len(drawn), s, c), VERTEX_DTYPE)
        verts["joint"] = drawn[:, None, None]
        verts["c0"] = corners[drawn, 0][:, None, :, :]
        verts["c1"] = corners[drawn, 1][:, None, :, :]
        verts["u"] = stations[None, :, None]
        self.vertices = verts.reshape(-1)
        # per box: 5 rectangles × 4 edges, and the 4 long edges from the first rectangle to
        # the last (the middle rectangles' corners lie on them, so each is one straight line)
        local = np.arange(s * c).reshape(s, c)
        rings = np.stack([local, np.roll(local, -1, axis=1)], axis=-1).reshape(-1, 2)
        longs = np.stack([local[0], local[-1]], axis=-1)
        edges = np.concatenate([rings, longs])  # (24, 2)
        base = (np.arange(len(drawn)) * s * c)[:, None, None]
        self.indices = (edges[None] + base).reshape(-1).astype(np.int32)
        self.drawn_joints = drawn

    def edge_quads(self) -> tuple[np.ndarray, np.ndarray]:
        """The box edges as the line shader draws them: four vertices per edge, each knowing
        both ends, and six triangle indices per edge. Static for the skeleton's life."""
        e = self.indices.reshape(-1, 2)
        a, b = self.vertices[e[:, 0]], self.vertices[e[:, 1]]
        q = np.zeros((len(e), 4), EDGE_DTYPE)
        q["joint"] = a["joint"][:, None]
        for key, src in (("a0", a["c0"]), ("a1", a["c1"]), ("b0", b["c0"]), ("b1", b["c1"])):
            q[key] = src[:, None]
        q["au"], q["bu"] = a["u"][:, None], b["u"][:, None]
        q["corner"] = QUAD_CORNERS
        idx = (np.arange(len(e))[:, None] * 4 + QUAD_TRIANGLES[None]).astype(np.int32)
        return q.reshape(-1), idx.reshape(-1)


def solid_triangles(geometry: FigureGeometry) -> np.ndarray:
    """Indices into ``geometry.vertices`` of the boxes' faces for the shaded solid mode: the
    four sides and two ends of every box (the end rectangles' corners), two triangles each."""
    n = len(geometry.drawn_joints)
    if not n:
        return np.zeros(0, np.int32)
    s, c = len(RECTANGLE_STATIONS), 4
    near, far = np.arange(c), (s - 1) * c + np.arange(c)
    tris = []
    for i in range(c):
        j = (i + 1) % c
        tris += [(near[i], near[j], far[j]), (near[i], far[j], far[i])]
    tris += [
        (near[0], near[1], near[2]),
        (near[0], near[2], near[3]),
        (far[0], far[2], far[1]),
        (far[0], far[3], far[2]),
    ]
    base = (np.arange(n) * s * c)[:, None, None]
    return (np.asarray(tris)[None] + base).reshape(-1).astype(np.int32)


def joint_matrices(posed: Posed, skeleton: Skeleton | None = None) -> np.ndarray:
    """Rows of [W | P] per joint: (..., J, 3, 4) float32, world = W · c + P.

    With ``skeleton`` and a pose whose joints slide (``posed.shifts``), a box whose axis child
    has slid is stretched to reach it: W becomes W · (I + s·dᵀ/|d|²) for the segment's rest
    vector d and the child's shift s, which keeps the box's near end (across d) and moves its
    far end (d) by s."""
    rot = posed.rotations
    if skeleton is not None and posed.shifts is not None:
        ax = skeleton.axis_child
        js = np.flatnonzero((ax >= 0) & skeleton.translating[np.maximum(ax, 0)])
        d = skeleton.segment_vectors[js]
        long = np.einsum("jk,jk->j", d, d) > 1e-18
        js, d = js[long], d[long]
        if len(js):
            s = posed.shifts[..., ax[js], :]  # (..., M, 3)
            stretch = np.eye(3) + s[..., :, None] * (d / np.einsum("jk,jk->j", d, d)[:, None])[:, None, :]
            rot = rot.copy()
            rot[..., js, :, :] = np.matmul(rot[..., js, :, :], stretch)
    return np.concatenate([rot, posed.positions[..., None]], axis=-1).astype(np.float32)


def box_world_vertices(geometry: FigureGeometry, matrices: np.ndarray) -> np.ndarray:
    """What the vertex shader computes, in numpy: world positions (..., V, 3) of every vertex.

    Used for bounds (frame the figure) and as the independent reference in tests.
    """
    v = geometry.vertices
    m = matrices[..., v["joint"], :, :]  # (..., V, 3, 4)
    a = np.einsum("...ab,...b->...a", m[..., :3], v["c0"]) + m[..., 3]
    b = np.einsum("...ab,...b->...a", m[..., :3], v["c1"]) + m[..., 3]
    u = v["u"][:, None]
    return a * (1 - u) + b * u


def figure_points(skeleton: Skeleton, posed: Posed) -> np.ndarray:
    """Every point the figure draws (box corners, joints, tips) flattened to (N, 3) for bounds."""
    geo = FigureGeometry(skeleton)
    pts = [posed.positions.reshape(-1, 3), posed.effectors.reshape(-1, 3)]
    if len(geo.vertices):
        pts.append(box_world_vertices(geo, joint_matrices(posed, skeleton)).reshape(-1, 3))
    return np.concatenate(pts)
