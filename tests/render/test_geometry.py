"""The static box geometry and the per-joint matrices reproduce the foundation's box model."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.kinematics.fk import box_vertices, forward
from aohm.render.geometry import FigureGeometry, box_world_vertices, joint_matrices


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_matrices_place_the_box_corners_where_forward_kinematics_puts_them(skeleton, seed):
    rng = np.random.default_rng(seed)
    j = len(skeleton)
    angles = skeleton.rest_state[None] + rng.uniform(-40, 40, (3, j, 3))
    roots = rng.uniform(-50, 50, (3, 3))
    posed = forward(skeleton, roots, angles)
    geo = FigureGeometry(skeleton)
    ours = box_world_vertices(geo, joint_matrices(posed))  # (F, V, 3) as the shader does
    ref = box_vertices(skeleton, posed)[:, geo.drawn_joints]  # (F, D, 5, 4, 3) foundation
    assert ours == pytest.approx(ref.reshape(3, -1, 3), abs=1e-3)


def test_each_box_is_five_rectangles_and_four_long_edges(skeleton):
    geo = FigureGeometry(skeleton)
    assert len(geo.vertices) == 20 * len(geo.drawn_joints)
    edges = geo.indices.reshape(-1, 2)
    assert len(edges) == 24 * len(geo.drawn_joints)
    # every vertex is on exactly two ring edges; the end corners also on one long edge
    counts = np.bincount(edges.ravel(), minlength=len(geo.vertices)).reshape(-1, 5, 4)
    assert (counts[:, 1:4] == 2).all() and (counts[:, [0, 4]] == 3).all()
    # an edge never leaves its box
    assert (geo.vertices["joint"][edges[:, 0]] == geo.vertices["joint"][edges[:, 1]]).all()


def test_edge_quads_carry_both_ends_of_every_edge(skeleton):
    geo = FigureGeometry(skeleton)
    quads, tris = geo.edge_quads()
    e = geo.indices.reshape(-1, 2)
    q = quads.reshape(-1, 4)
    assert (q["a0"] == geo.vertices["c0"][e[:, 0]][:, None]).all()
    assert (q["bu"] == geo.vertices["u"][e[:, 1]][:, None]).all()
    assert len(tris) == 6 * len(e) and tris.max() == len(quads) - 1


def test_an_arbitrary_tree_gets_boxes_too(arm_skeleton):
    geo = FigureGeometry(arm_skeleton)
    assert len(geo.drawn_joints) >= 2
