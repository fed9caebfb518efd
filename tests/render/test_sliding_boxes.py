"""A segment box reaches its axis child wherever that child has slid: the joint
matrices the GPU draws with agree with forward kinematics' own box vertices."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aohm.io.bvh import load_bvh
from aohm.kinematics.fk import box_vertices, forward_film
from aohm.render.geometry import FigureGeometry, box_world_vertices, joint_matrices

CAPTURE = Path(__file__).parents[1] / "io" / "data" / "bvh" / "six_channels_everywhere.bvh"


def test_gpu_boxes_follow_sliding_children():
    film = load_bvh(CAPTURE)
    sk = film.skeleton
    film.shifts[:, sk.translating] += np.array([1.5, -2.0, 3.0])  # every sliding joint off its place
    posed = forward_film(film)
    geo = FigureGeometry(sk)
    gpu = box_world_vertices(geo, joint_matrices(posed, sk))  # (F, V, 3)
    ref = box_vertices(sk, posed)  # (F, J, 5, 4, 3)
    # every GPU vertex lies on its joint's box as forward kinematics builds it: compare the far
    # ends' centres per joint with the axis child's position
    for j in range(len(sk)):
        c = sk.axis_child[j]
        if c < 0:
            continue
        np.testing.assert_allclose(ref[:, j, -1].mean(axis=1), posed.positions[:, c], atol=1e-9)
        far = gpu[:, (geo.vertices["joint"] == j) & (geo.vertices["u"] == 1.0)]
        assert far.shape[1] == 4  # the far rectangle
        np.testing.assert_allclose(far.mean(axis=1), posed.positions[:, c], atol=1e-3)


def test_without_skeleton_or_shifts_the_matrices_are_rigid():
    film = load_bvh(CAPTURE)
    posed = forward_film(film)
    a = joint_matrices(posed)
    np.testing.assert_allclose(a[..., :3], posed.rotations, atol=1e-6)
