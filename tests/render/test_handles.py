"""The view handles' geometry (aohm.render.handles): the rings' axes against forward
kinematics, one ring per degree of freedom, and the drag arithmetic against the projection."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.kinematics.fk import forward_pose
from aohm.model.pose import Pose
from aohm.render import handles as H


def _relaxed_pose(skeleton, rng):
    pose = Pose.initial(skeleton)
    pose.angles = pose.angles + rng.uniform(-15, 15, pose.angles.shape) * skeleton.free
    return pose


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), joint=st.integers(0, 17), dof=st.integers(0, 2))
def test_a_rings_axis_is_the_axis_its_degree_of_freedom_turns_the_segment_about(skeleton, seed, joint, dof):
    """Independent check: turn the degree of freedom by a small δ through forward kinematics
    and read the world rotation of the joint's distal segment W(δ)·W(0)ᵀ as an axis and angle."""
    if not skeleton.free[joint, dof]:
        return
    pose = _relaxed_pose(skeleton, np.random.default_rng(seed))
    posed = forward_pose(skeleton, pose)
    axes, rates = H.dof_axes(skeleton, posed, pose.angles[joint], joint)
    delta = 0.01
    turned = pose.copy()
    turned.angles[joint, dof] += delta
    w = forward_pose(skeleton, turned).rotations[joint] @ posed.rotations[joint].T
    angle = np.degrees(np.arccos(np.clip((np.trace(w) - 1) / 2, -1, 1)))
    if angle < 1e-9:
        assert rates[dof] < 1e-3
        return
    axis = np.array([w[2, 1] - w[1, 2], w[0, 2] - w[2, 0], w[1, 0] - w[0, 1]])
    axis /= np.linalg.norm(axis)
    assert np.allclose(axis, axes[dof], atol=1e-3)
    assert angle / delta == pytest.approx(rates[dof], rel=1e-3, abs=1e-4)


def test_a_joint_shows_one_ring_per_degree_of_freedom(skeleton):
    pose = Pose.initial(skeleton)
    posed = forward_pose(skeleton, pose)
    for name in ("WAIST", "THROAT", "NECK", "LKNEE", "RELBOW", "LANKLE"):
        j = skeleton.joint_index(name)
        rings = H.joint_rings(skeleton, posed, pose.angles[j], j, 10.0)
        assert [h.index for h in rings] == list(np.flatnonzero(skeleton.free[j])), name


def test_a_flexion_only_joint_shows_one_ring():
    from aohm import DATA_DIR
    from aohm.io.figure import build_skeleton

    text = (DATA_DIR / "joint.file").read_text()
    # the left knee made a hinge: flexion alone, no twist
    head, rest = text.split("joint LKNEE parent LHIP", 1)
    block, tail = rest.split("joint LANKLE", 1)
    block = block.replace("motion    flexion twist", "motion    flexion").replace("psi       -30 30", "")
    sk = build_skeleton(head + "joint LKNEE parent LHIP" + block + "joint LANKLE" + tail)
    j = sk.joint_index("LKNEE")
    assert list(sk.free[j]) == [True, False, False]
    pose = Pose.initial(sk)
    rings = H.joint_rings(sk, forward_pose(sk, pose), pose.angles[j], j, 10.0)
    assert [h.index for h in rings] == [0]
    # and the ring is the hinge's: the knee flexes about the figure's left-right axis
    assert abs(rings[0].axis[0]) == pytest.approx(1.0, abs=1e-6)


def test_a_ring_turn_moves_the_grabbed_point_as_far_as_the_pointer_moves():
    """Dragging the grabbed point of a ring facing the view along its tangent by as many
    pixels as the ring's radius is one radian."""
    h = H.Handle("ring", 0, 0, np.zeros(3), np.array([0.0, 0.0, 1.0]), 10.0, rate=1.0)
    project = lambda p: np.asarray(p, float)[..., :2] * np.array([4.0, -4.0])  # 4 px per cm, y down
    grabbed = np.array([10.0, 0.0, 0.0])
    # the tangent at +x of a ring about +z is +y, drawn upward on screen: 40 px up = r on screen
    assert H.ring_turn(h, project, grabbed, (0.0, -40.0)) == pytest.approx(np.degrees(1.0))
    assert H.ring_turn(h, project, grabbed, (40.0, 0.0)) == pytest.approx(0.0)
    half = H.Handle("ring", 0, 0, np.zeros(3), np.array([0.0, 0.0, 1.0]), 10.0, rate=0.5)
    assert H.ring_turn(half, project, grabbed, (0.0, -40.0)) == pytest.approx(2 * np.degrees(1.0))


def test_an_arrow_moves_the_body_as_far_as_the_pointer_moves_along_it():
    h = H.Handle("arrow", 0, 0, np.zeros(3), np.array([1.0, 0.0, 0.0]), 20.0)
    project = lambda p: np.asarray(p, float)[..., :2] * np.array([4.0, -4.0])
    assert np.allclose(H.arrow_move(h, project, (40.0, 13.0)), [10.0, 0.0, 0.0])
    toward_eye = H.Handle("arrow", 0, 2, np.zeros(3), np.array([0.0, 0.0, 1.0]), 20.0)
    assert np.allclose(H.arrow_move(toward_eye, project, (40.0, 13.0)), 0.0)


def test_the_handle_under_the_pointer_is_the_nearest_line():
    rings = [
        H.Handle("ring", 0, 0, np.zeros(3), np.array([0.0, 0.0, 1.0]), 10.0),
        H.Handle("ring", 0, 1, np.zeros(3), np.array([1.0, 0.0, 0.0]), 8.0),
    ]
    project = lambda p: np.asarray(p, float)[..., :2] * np.array([4.0, -4.0])
    assert H.nearest(rings, project, (40.0, 1.0), 5.0).index == 0  # on the circle of radius 40 px
    assert H.nearest(rings, project, (0.5, 20.0), 5.0).index == 1  # the edge-on ring: a vertical line
    assert H.nearest(rings, project, (20.0, 20.0), 5.0) is None
