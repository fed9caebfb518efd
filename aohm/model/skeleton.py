"""The articulated figure: a tree of joints with segments, limits and end-effectors.

Any tree loads (thesis section 4.1.1: "any articulated figure can be read in"). All per-joint
data is held as numpy arrays indexed in *topological* order (a parent always before its
children), which is what lets forward kinematics run level by level over all frames at once.

Frames: in the initial orientation every body frame is aligned with the world (docs/design.md
section 3), so rest positions given in world centimetres are also offsets in the parent's
body frame. Joint j's *segment* runs from the joint to its axis child (or its tip, for the
hands, feet and head); its rest direction d0 fixes the rest state (θ0, φ0) in the limit
frame L, so that R_joint = L · S(θ, φ, ψ) · S(θ0, φ0, 0)ᵀ · Lᵀ is the identity at rest.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aohm.errors import UnknownJoint
from aohm.model.limits import JointLimits
from aohm.model.rotation import frame_from_pole, polar_angles, swing_twist

#: "translation": the joint also slides relative to its parent (a capture's position channels
#: below the root): the film then stores a per-frame shift of its offset.
MOTION_KINDS = ("spherical", "flexion", "twist", "translation")


@dataclass(frozen=True)
class JointSpec:
    """One joint as a figure file describes it (positions in world cm, angles in degrees)."""

    name: str
    parent: str | None
    position: tuple[float, float, float]
    motions: tuple[str, ...]
    pole: tuple[float, float, float]
    zero: tuple[float, float, float]
    limits: JointLimits = field(default_factory=JointLimits)
    axis_child: str | None = None
    tip: tuple[float, float, float] | None = None
    flexion_phi: float = 0.0
    display_name: str | None = None
    line: int | None = None  # where it was defined, for messages


@dataclass(frozen=True)
class SegmentShape:
    """Box cross-section of a joint's segment in cm (seg.file); drawn as five rectangles.

    ``start`` and ``end`` (cm, rest frame, from the joint) place the box's axis where it is not
    the segment itself: a foot's box runs from the heel to the toe along the floor, while its
    segment runs from the ankle down to the toe (drawn along that, the figure stood on tiptoe).
    None: the segment (from the joint to its axis child or tip)."""

    width: float
    depth: float
    start: tuple[float, float, float] | None = None
    end: tuple[float, float, float] | None = None


def body_hub(sk: "Skeleton") -> int:
    """The joint the body hangs from: the root, or, where the root holds the body through a
    single sliding joint (a capture's still ``Root`` above hips that carry the position
    channels), that joint (and so on down such a chain)."""
    j = 0
    while len(sk.children[j]) == 1 and sk.translating[sk.children[j][0]]:
        j = sk.children[j][0]
    return j


class Skeleton:
    """An articulated figure. Build it from :class:`JointSpec` (see ``aohm.io.figure``)."""

    def __init__(
        self, specs: list[JointSpec], shapes: dict[str, SegmentShape] | None = None, source: str | None = None
    ):
        by_name = {s.name: s for s in specs}
        roots = [s for s in specs if s.parent is None]
        if len(roots) != 1:
            raise ValueError(f"a figure needs exactly one root joint, found {len(roots)}")
        children: dict[str, list[str]] = {s.name: [] for s in specs}
        for s in specs:
            if s.parent is not None:
                children[s.parent].append(s.name)
        order: list[str] = []
        stack = [roots[0].name]
        while stack:  # depth-first keeps each limb contiguous, parents first
            n = stack.pop()
            order.append(n)
            stack.extend(reversed(children[n]))
        self.source = source
        self.specs = tuple(by_name[n] for n in order)
        self.names: tuple[str, ...] = tuple(order)
        self.index = {n: i for i, n in enumerate(order)}
        j = len(order)
        self.parents = np.array([self.index[s.parent] if s.parent else -1 for s in self.specs], int)
        self.children = tuple(tuple(self.index[c] for c in children[n]) for n in order)
        self.rest_positions = np.array([s.position for s in self.specs], float)
        self.offsets = self.rest_positions - np.where(
            (self.parents >= 0)[:, None], self.rest_positions[np.maximum(self.parents, 0)], 0.0
        )
        self.offsets[self.parents < 0] = 0.0
        self.motions = tuple(s.motions for s in self.specs)
        self.limits = tuple(s.limits for s in self.specs)
        self.display_names = tuple(s.display_name or s.name for s in self.specs)
        self.limit_frames = np.array([frame_from_pole(s.pole, s.zero) for s in self.specs])

        # which degrees of freedom each joint has: θ (spherical or flexion), φ (spherical), ψ
        self.free = np.array(
            [["spherical" in m or "flexion" in m, "spherical" in m, "twist" in m] for m in self.motions], bool
        )
        self.flexion = np.array(["flexion" in m and "spherical" not in m for m in self.motions], bool)
        # joints whose offset moves per frame (Film.shifts); the root's translation is the body's
        self.translating = np.array(["translation" in m for m in self.motions], bool) & (self.parents >= 0)

        # segments: joint -> axis child position or tip
        seg_end = np.empty((j, 3))
        self.axis_child = np.full(j, -1, int)
        for i, s in enumerate(self.specs):
            if s.axis_child is not None:
                self.axis_child[i] = self.index[s.axis_child]
                seg_end[i] = self.rest_positions[self.axis_child[i]]
            elif s.tip is not None and not self.children[i]:
                seg_end[i] = s.tip
            elif self.children[i]:
                self.axis_child[i] = self.children[i][0]
                seg_end[i] = self.rest_positions[self.axis_child[i]]
            else:
                seg_end[i] = s.tip if s.tip is not None else s.position
        self.segment_ends = seg_end
        self.segment_vectors = seg_end - self.rest_positions
        self.segment_lengths = np.linalg.norm(self.segment_vectors, axis=1)

        # end-effectors: the distal ends of the tips (hands, feet, head)
        self.effector_names = tuple(f"{s.name}.end" for s in self.specs if s.tip is not None)
        self.effector_joints = np.array([i for i, s in enumerate(self.specs) if s.tip is not None], int)
        self.effector_offsets = np.array(
            [np.subtract(s.tip, s.position) for s in self.specs if s.tip is not None], float
        ).reshape(-1, 3)

        # rest state (θ0, φ0, 0) of each joint, in degrees
        rest = np.zeros((j, 3))
        for i, s in enumerate(self.specs):
            d = self.segment_vectors[i]
            if np.linalg.norm(d) < 1e-12:
                continue
            local = self.limit_frames[i].T @ (d / np.linalg.norm(d))
            if self.flexion[i]:
                p = np.radians(s.flexion_phi)
                rest[i] = [
                    np.degrees(np.arctan2(local[0] * np.cos(p) + local[1] * np.sin(p), local[2])),
                    s.flexion_phi,
                    0.0,
                ]
            else:
                t, p = polar_angles(local)
                rest[i] = [np.degrees(t), np.degrees(p) if t > 1e-12 else 0.0, 0.0]
        self.rest_state = rest
        s0 = swing_twist(np.radians(rest[:, 0]), np.radians(rest[:, 1]), 0.0)
        # C_j = S0ᵀ · Lᵀ, so that R_joint = L · S · C
        self.rest_correction = np.einsum("jba,jcb->jac", s0, self.limit_frames)

        # depth levels for batched forward kinematics
        depth = np.zeros(j, int)
        for i in range(j):
            if self.parents[i] >= 0:
                depth[i] = depth[self.parents[i]] + 1
        self.depth = depth
        self.levels = tuple(np.flatnonzero(depth == d) for d in range(depth.max() + 1))

        shapes = shapes or {}
        default = np.maximum(self.segment_lengths * 0.25, 2.0)
        self.segment_shapes = np.array(
            [
                [shapes[n].width, shapes[n].depth] if n in shapes else [default[i], default[i]]
                for i, n in enumerate(self.names)
            ],
            float,
        )
        #: (J, 2, 3) where each box's axis starts and ends, cm from its joint in the rest frame:
        #: the segment unless seg.file places the box (a foot's heel-to-toe box)
        self.box_ends = np.stack([np.zeros_like(self.segment_vectors), self.segment_vectors], axis=1)
        for i, n in enumerate(self.names):
            shape = shapes.get(n)
            if shape is not None and shape.start is not None:
                self.box_ends[i] = (shape.start, shape.end)

    # --- lookup -----------------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self.names)

    @property
    def root(self) -> str:
        return self.names[0]

    def joint_index(self, name: str) -> int:
        try:
            return self.index[name]
        except KeyError:
            raise UnknownJoint(name, self.names) from None

    def parent_of(self, name: str) -> str | None:
        p = self.parents[self.joint_index(name)]
        return None if p < 0 else self.names[p]

    def chain(self, name: str) -> list[int]:
        """Indices from the root down to the named joint, inclusive."""
        i = self.joint_index(name)
        out = []
        while i >= 0:
            out.append(i)
            i = self.parents[i]
        return out[::-1]

    @property
    def height(self) -> float:
        """Vertical extent of the initial orientation, joints and tips together (cm)."""
        pts = np.vstack([self.rest_positions, self.rest_positions[self.effector_joints] + self.effector_offsets])
        return float(np.ptp(pts[:, 1])) or float(np.ptp(pts, axis=0).max())

    def rest_root(self) -> np.ndarray:
        return self.rest_positions[0].copy()

    def motion_label(self, i: int) -> str:
        return " + ".join(self.motions[i])
