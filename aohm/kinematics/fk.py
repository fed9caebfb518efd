"""Forward kinematics for F frames × J joints in one vectorised pass.

Local rotations of all joints of all frames are built at once from (θ, φ, ψ) by the model's one
joint rotation R = L·S(θ, φ, ψ)·C (``aohm.model.rotation``, docs/design.md section 3); the tree is then composed one depth
level at a time (7 levels for the 18-joint figure), each level one broadcast product over
every frame and every joint on that level. No Python loop runs per frame (only per block of
2048 frames, to keep the temporaries in cache).

World rotation W_j = W_parent · R_j, world position P_j = P_parent + W_parent · (offset_j + shift_j),
with R_j = L_j · S(θ, φ, ψ) · S(θ0, φ0, 0)ᵀ · L_jᵀ; shift_j is zero except for translating joints
(a capture's position channels below the root, ``Film.shifts``).
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from aohm.model.pose import Pose
from aohm.model.rotation import joint_rotations, zyz_entries
from aohm.model.skeleton import Skeleton

#: Rectangles along each segment box (thesis section 2.2): the two ends are transformed,
#: the three middle ones interpolated at these fractions of the segment.
RECTANGLE_STATIONS = (0.0, 0.25, 0.5, 0.75, 1.0)


@dataclass
class Posed:
    """World placement of every joint and end-effector: arrays with a leading frame axis."""

    positions: np.ndarray  # (F, J, 3) cm
    rotations: np.ndarray  # (F, J, 3, 3) body frame of each joint's distal segment
    effectors: np.ndarray  # (F, E, 3) cm, in skeleton.effector_names order
    shifts: np.ndarray | None = None  # (F, J, 3) the shifts posed with (None: all zero)


#: R_j for angles (..., J, 3) in degrees → (..., J, 3, 3): the model's joint rotation
local_rotations = joint_rotations


#: Frames per block: small enough for the temporaries to stay in cache.
BLOCK = 2048
_pool = None


def _block(skeleton: Skeleton, roots, angles, pos_out, rot_out, shifts=None) -> None:
    """Forward kinematics of one block of frames, written into the output arrays.

    Layout inside is joint-major, (J, 3, n, 3): the fixed per-joint products L·S and (L·S)·C
    then become one BLAS product per joint over all n frames, and composing a depth level is
    three broadcast multiply-adds over every frame and joint of the level.
    """
    n, j = angles.shape[:2]
    a = np.radians(angles).transpose(1, 2, 0)  # (J, 3, n)
    # S = Rz(φ)·Ry(θ)·Rz(ψ−φ) per joint and frame by the model's one formula (zyz_entries),
    # written straight into the (J, 3, n, 3) layout the products below want
    th, ph = a[:, 0], a[:, 1]
    g = a[:, 2] - ph
    entries = zyz_entries(np.cos(ph), np.sin(ph), np.cos(th), np.sin(th), np.cos(g), np.sin(g))
    s = np.empty((j, 3, n, 3))
    for k, e in enumerate(entries):
        s[:, k // 3, :, k % 3] = e
    m = np.matmul(skeleton.limit_frames, s.reshape(j, 3, 3 * n)).reshape(j, 3 * n, 3)
    r = np.matmul(m, skeleton.rest_correction).reshape(j, 3, n, 3)  # r[j, a, f, d]
    w = np.empty_like(r)
    p = np.empty((j, n, 3))
    w[0] = r[0]
    p[0] = roots
    moving = None if shifts is None else skeleton.translating
    for level in skeleton.levels[1:]:
        par = skeleton.parents[level]
        wp = w[par]
        rc = r[level]
        out = wp[:, :, :, 0, None] * rc[:, None, 0]
        out += wp[:, :, :, 1, None] * rc[:, None, 1]
        out += wp[:, :, :, 2, None] * rc[:, None, 2]
        w[level] = out
        if moving is not None and moving[level].any():
            # offset + shift per frame: (k, n, 3)
            off = skeleton.offsets[level][:, None, :] + shifts[:, level].transpose(1, 0, 2)
            p[level] = p[par] + np.einsum("kafb,kfb->kfa", wp, off)
        else:
            p[level] = p[par] + np.einsum("kafb,kb->kfa", wp, skeleton.offsets[level])
    rot_out[...] = w.transpose(2, 0, 1, 3)
    pos_out[...] = p.transpose(1, 0, 2)


def forward(skeleton: Skeleton, roots, angles, shifts=None) -> Posed:
    """World positions and rotations for roots (F, 3) and angles (F, J, 3) in degrees;
    ``shifts`` (F, J, 3) cm moves translating joints from their offsets (None: not at all).

    Frames are processed in blocks of :data:`BLOCK`; long films spread the blocks over the
    machine's cores (numpy releases the GIL inside its kernels).
    """
    global _pool
    roots = np.asarray(roots, float)
    angles = np.asarray(angles, float)
    single = roots.ndim == 1
    if single:
        roots, angles = roots[None], angles[None]
    f, j = angles.shape[:2]
    if shifts is not None:
        if not skeleton.translating.any():
            shifts = None
        else:
            shifts = np.asarray(shifts, float).reshape(f, j, 3)
    pos = np.empty((f, j, 3))
    world = np.empty((f, j, 3, 3))
    spans = [(i, min(i + BLOCK, f)) for i in range(0, f, BLOCK)]
    if len(spans) > 2:
        if _pool is None:
            _pool = ThreadPoolExecutor(max_workers=max(1, min(4, os.cpu_count() or 1)))
        list(
            _pool.map(
                lambda sp: _block(
                    skeleton,
                    roots[sp[0] : sp[1]],
                    angles[sp[0] : sp[1]],
                    pos[sp[0] : sp[1]],
                    world[sp[0] : sp[1]],
                    None if shifts is None else shifts[sp[0] : sp[1]],
                ),
                spans,
            )
        )
    else:
        for a, b in spans:
            _block(skeleton, roots[a:b], angles[a:b], pos[a:b], world[a:b], None if shifts is None else shifts[a:b])
    eff = skeleton.effector_joints
    effectors = pos[:, eff] + np.einsum("fjab,jb->fja", world[:, eff], skeleton.effector_offsets)
    if single:
        return Posed(pos[0], world[0], effectors[0], None if shifts is None else shifts[0])
    return Posed(pos, world, effectors, shifts)


def forward_pose(skeleton: Skeleton, pose: Pose) -> Posed:
    """Single-frame convenience: arrays without the frame axis."""
    return forward(skeleton, pose.root, pose.angles, pose.shifts)


def forward_film(film) -> Posed:
    """Every frame of a film, its joints' shifts included."""
    return forward(film.skeleton, film.roots, film.angles, film.shifts)


def named_positions(skeleton: Skeleton, posed: Posed) -> dict[str, np.ndarray]:
    """{joint or effector name: position} for a single-frame :class:`Posed`."""
    out = {n: posed.positions[..., i, :] for i, n in enumerate(skeleton.names)}
    out.update({n: posed.effectors[..., k, :] for k, n in enumerate(skeleton.effector_names)})
    return out


def box_corners(skeleton: Skeleton) -> np.ndarray:
    """Rest-frame corners (J, 2, 4, 3) of each segment box, relative to its joint: along the
    segment, or between the ends seg.file gives the box (``Skeleton.box_ends``, a foot's).

    The box's depth axis follows the world's front-back (Z) direction where the segment allows
    it (Y for segments along Z, such as the feet), its width axis is perpendicular to both.
    """
    ends = getattr(skeleton, "box_ends", None)
    if ends is None:  # a skeleton made before boxes could be placed (its boxes are its segments)
        ends = np.stack([np.zeros_like(skeleton.segment_vectors), skeleton.segment_vectors], axis=1)
    start = ends[:, 0]
    d = ends[:, 1] - ends[:, 0]
    length = np.linalg.norm(d, axis=1, keepdims=True)
    axis = np.where(length > 1e-9, d / np.maximum(length, 1e-12), [0.0, 1.0, 0.0])
    ref = np.where(np.abs(axis[:, 2:3]) > 0.9, [0.0, 1.0, 0.0], [0.0, 0.0, 1.0])
    depth_dir = ref - np.sum(ref * axis, axis=1, keepdims=True) * axis
    depth_dir /= np.linalg.norm(depth_dir, axis=1, keepdims=True)
    width_dir = np.cross(depth_dir, axis)
    w = skeleton.segment_shapes[:, :1] / 2
    dp = skeleton.segment_shapes[:, 1:] / 2
    signs = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], float)
    ring = signs[None, :, 0:1] * (w * width_dir)[:, None] + signs[None, :, 1:2] * (dp * depth_dir)[:, None]
    top = ring + start[:, None]
    bottom = top + d[:, None]
    return np.stack([top, bottom], axis=1)


def box_vertices(skeleton: Skeleton, posed: Posed) -> np.ndarray:
    """Vertices (F, J, 5, 4, 3) of the five rectangles of every segment box.

    Only the 8 corners of the end rectangles are transformed; the three middle rectangles are
    interpolated between them at u = 0.25, 0.5, 0.75 (thesis section 2.2: 8 transformed and
    12 interpolated vertices instead of 20 transformed).
    """
    corners = box_corners(skeleton)  # (J, 2, 4, 3)
    rot = posed.rotations if posed.rotations.ndim == 4 else posed.rotations[None]
    pos = posed.positions if posed.positions.ndim == 3 else posed.positions[None]
    ends = np.einsum("fjab,jkvb->fjkva", rot, corners) + pos[:, :, None, None, :]
    if posed.shifts is not None:
        # a box ends where its axis child is, wherever that child has slid to
        sh = posed.shifts if posed.shifts.ndim == 3 else posed.shifts[None]
        ax = skeleton.axis_child
        js = np.flatnonzero((ax >= 0) & skeleton.translating[np.maximum(ax, 0)])
        if len(js):
            ends[:, js, 1] += np.einsum("fjab,fjb->fja", rot[:, js], sh[:, ax[js]])[:, :, None, :]
    u = np.asarray(RECTANGLE_STATIONS)[None, None, :, None, None]
    return ends[:, :, :1] * (1 - u) + ends[:, :, 1:2] * u
