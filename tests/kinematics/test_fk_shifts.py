"""Forward kinematics with sliding joints (Film.shifts): P_j = P_parent + W_parent ·
(offset_j + shift_j), checked against a plain per-frame, per-joint loop."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from aohm.io.bvh import load_bvh
from aohm.kinematics.fk import box_vertices, forward, local_rotations

FIGURE = load_bvh(Path(__file__).parents[1] / "io" / "data" / "bvh" / "six_channels_everywhere.bvh").skeleton


def plain_positions(sk, root, angles, shifts):
    local = local_rotations(sk, angles)
    pos, rot = np.zeros((len(sk), 3)), np.zeros((len(sk), 3, 3))
    for j in range(len(sk)):
        p = sk.parents[j]
        if p < 0:
            pos[j], rot[j] = root, local[j]
        else:
            pos[j] = pos[p] + rot[p] @ (sk.offsets[j] + shifts[j])
            rot[j] = rot[p] @ local[j]
    return pos


coords = st.floats(-50, 50, allow_nan=False)


@settings(max_examples=30, deadline=None)
@given(
    angles=arrays(float, (3, len(FIGURE), 3), elements=st.floats(-180, 180, allow_nan=False)),
    shifts=arrays(float, (3, len(FIGURE), 3), elements=coords),
    roots=arrays(float, (3, 3), elements=coords),
)
def test_shifts_move_each_sliding_joint_in_its_parents_frame(angles, shifts, roots):
    sk = FIGURE
    shifts = shifts * sk.translating[None, :, None]
    got = forward(sk, roots, angles, shifts).positions
    for f in range(3):
        np.testing.assert_allclose(got[f], plain_positions(sk, roots[f], angles[f], shifts[f]), atol=1e-9)


def test_no_shifts_is_the_fixed_skeleton():
    sk = FIGURE
    rng = np.random.default_rng(3)
    angles = rng.uniform(-90, 90, (4, len(sk), 3))
    roots = rng.uniform(-5, 5, (4, 3))
    a = forward(sk, roots, angles).positions
    b = forward(sk, roots, angles, np.zeros((4, len(sk), 3))).positions
    np.testing.assert_array_equal(a, b)


def test_a_box_ends_at_its_slid_child():
    sk = FIGURE
    angles = np.broadcast_to(sk.rest_state, (1, len(sk), 3)).copy()
    shifts = np.zeros((1, len(sk), 3))
    head = sk.index["Head"]
    shifts[0, head] = [0, 5, 0]
    posed = forward(sk, np.zeros((1, 3)), angles, shifts)
    boxes = box_vertices(sk, posed)  # (F, J, 5, 4, 3)
    spine = sk.index["Spine"]
    assert sk.axis_child[spine] == head
    far_end = boxes[0, spine, -1].mean(axis=0)
    np.testing.assert_allclose(far_end, posed.positions[0, head], atol=1e-9)
