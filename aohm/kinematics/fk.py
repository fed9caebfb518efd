"""Forward kinematics for F frames × J joints in one vectorised pass.

Local rotations of all joints of all frames are built at once from (θ, φ, ψ) with the closed
form of S = Rz(φ)·Ry(θ)·Rz(ψ−φ) (DESIGN.md section 3); the tree is then composed one depth
level at a time (7 levels for the 18-joint figure), each level one batched matrix product over
every frame and every joint on that level. No Python loop runs per frame.

World rotation W_j = W_parent · R_j, world position P_j = P_parent + W_parent · offset_j,
with R_j = L_j · S(θ, φ, ψ) · S(θ0, φ0, 0)ᵀ · L_jᵀ.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.model.pose import Pose
from aohm.model.rotation import swing_twist
from aohm.model.skeleton import Skeleton

#: Rectangles along each segment box (thesis section 2.2): the two ends are transformed,
#: the three middle ones interpolated at these fractions of the segment.
RECTANGLE_STATIONS = (0.0, 0.25, 0.5, 0.75, 1.0)


@dataclass
class Posed:
    """World placement of every joint and end-effector: arrays with a leading frame axis."""

    positions: np.ndarray   # (F, J, 3) cm
    rotations: np.ndarray   # (F, J, 3, 3) body frame of each joint's distal segment
    effectors: np.ndarray   # (F, E, 3) cm, in skeleton.effector_names order


def local_rotations(skeleton: Skeleton, angles) -> np.ndarray:
    """R_j for angles (..., J, 3) in degrees → (..., J, 3, 3)."""
    a = np.radians(np.asarray(angles, float))
    s = swing_twist(a[..., 0], a[..., 1], a[..., 2])
    # L · S · C with L, C fixed per joint: two batched products
    return np.matmul(np.matmul(skeleton.limit_frames, s), skeleton.rest_correction)


def forward(skeleton: Skeleton, roots, angles) -> Posed:
    """World positions and rotations for roots (F, 3) and angles (F, J, 3) in degrees."""
    roots = np.asarray(roots, float)
    angles = np.asarray(angles, float)
    single = roots.ndim == 1
    if single:
        roots, angles = roots[None], angles[None]
    f = len(roots)
    local = local_rotations(skeleton, angles)
    world = np.empty_like(local)
    pos = np.empty((f, len(skeleton), 3))
    world[:, 0] = local[:, 0]
    pos[:, 0] = roots
    parents = skeleton.parents
    for level in skeleton.levels[1:]:
        par = parents[level]
        wp = world[:, par]
        world[:, level] = np.matmul(wp, local[:, level])
        pos[:, level] = pos[:, par] + np.einsum("fjab,jb->fja", wp, skeleton.offsets[level])
    eff = skeleton.effector_joints
    effectors = pos[:, eff] + np.einsum("fjab,jb->fja", world[:, eff], skeleton.effector_offsets)
    out = Posed(pos, world, effectors)
    if single:
        out = Posed(pos[0], world[0], effectors[0])
    return out


def forward_pose(skeleton: Skeleton, pose: Pose) -> Posed:
    """Single-frame convenience: arrays without the frame axis."""
    return forward(skeleton, pose.root, pose.angles)


def named_positions(skeleton: Skeleton, posed: Posed) -> dict[str, np.ndarray]:
    """{joint or effector name: position} for a single-frame :class:`Posed`."""
    out = {n: posed.positions[..., i, :] for i, n in enumerate(skeleton.names)}
    out.update({n: posed.effectors[..., k, :] for k, n in enumerate(skeleton.effector_names)})
    return out


def box_corners(skeleton: Skeleton) -> np.ndarray:
    """Rest-frame corners (J, 2, 4, 3) of each segment box, relative to its joint.

    The box's depth axis follows the world's front-back (Z) direction where the segment allows
    it (Y for segments along Z, such as the feet), its width axis is perpendicular to both.
    """
    d = skeleton.segment_vectors
    length = np.linalg.norm(d, axis=1, keepdims=True)
    axis = np.where(length > 1e-9, d / np.maximum(length, 1e-12), [0.0, 1.0, 0.0])
    ref = np.where(np.abs(axis[:, 2:3]) > 0.9, [0.0, 1.0, 0.0], [0.0, 0.0, 1.0])
    depth_dir = ref - np.sum(ref * axis, axis=1, keepdims=True) * axis
    depth_dir /= np.linalg.norm(depth_dir, axis=1, keepdims=True)
    width_dir = np.cross(depth_dir, axis)
    w = skeleton.segment_shapes[:, :1] / 2
    dp = skeleton.segment_shapes[:, 1:] / 2
    signs = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], float)
    ring = (signs[None, :, 0:1] * (w * width_dir)[:, None] + signs[None, :, 1:2] * (dp * depth_dir)[:, None])
    top = ring
    bottom = ring + d[:, None]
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
    u = np.asarray(RECTANGLE_STATIONS)[None, None, :, None, None]
    return ends[:, :, :1] * (1 - u) + ends[:, :, 1:2] * u
