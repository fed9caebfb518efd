import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.kinematics.fk import box_vertices, forward, forward_pose, local_rotations, named_positions
from aohm.model import Pose


def pose_with(skeleton, **states):
    p = Pose.initial(skeleton)
    for name, st_ in states.items():
        p.angles[skeleton.index[name]] = st_
    return p


def test_elbow_flexed_90_puts_the_wrist_forward_by_the_forearm(skeleton):
    p = pose_with(skeleton, LELBOW=(90, 0, 0))
    pos = named_positions(skeleton, forward_pose(skeleton, p))
    elbow = skeleton.rest_positions[skeleton.index["LELBOW"]]
    forearm = skeleton.segment_lengths[skeleton.index["LELBOW"]]
    assert np.allclose(pos["LELBOW"], elbow, atol=1e-12)
    assert np.allclose(pos["LWRIST"], elbow + [0, 0, forearm], atol=1e-9)


@pytest.mark.parametrize("theta", [30.0, 60.0, 120.0])
def test_knee_flexion_follows_trigonometry(skeleton, theta):
    p = pose_with(skeleton, RKNEE=(theta, 0, 0))
    pos = named_positions(skeleton, forward_pose(skeleton, p))
    knee = skeleton.rest_positions[skeleton.index["RKNEE"]]
    shank = skeleton.segment_lengths[skeleton.index["RKNEE"]]
    t = np.radians(theta)
    # the shank hangs down (pole) and bends backward (-Z, the frame's zero direction)
    assert np.allclose(pos["RANKLE"], knee + shank * np.array([0, -np.cos(t), -np.sin(t)]), atol=1e-9)


def test_shoulder_twist_moves_the_forearm_and_not_the_elbow(skeleton):
    bent = pose_with(skeleton, LELBOW=(90, 0, 0))
    i = skeleton.index["LSHOULDER"]
    twisted = bent.copy()
    twisted.angles[i, 2] = 90.0
    a = named_positions(skeleton, forward_pose(skeleton, bent))
    b = named_positions(skeleton, forward_pose(skeleton, twisted))
    assert np.allclose(a["LELBOW"], b["LELBOW"], atol=1e-9)
    assert not np.allclose(a["LWRIST"], b["LWRIST"], atol=1.0)
    # the forearm turned about the vertical upper arm: still at elbow height, same length
    assert b["LWRIST"][1] == pytest.approx(a["LELBOW"][1])
    assert np.linalg.norm(b["LWRIST"] - b["LELBOW"]) == pytest.approx(26.0)


def test_root_translation_moves_everything(skeleton):
    p = Pose.initial(skeleton)
    p.root = p.root + [10, 0, -5]
    posed = forward_pose(skeleton, p)
    assert np.allclose(posed.positions, skeleton.rest_positions + [10, 0, -5])


def per_frame_reference(skeleton, root, angles):
    """Independent: one frame, joint by joint, 4×4 homogeneous matrices."""
    local = local_rotations(skeleton, angles)
    world = [None] * len(skeleton)
    for j in range(len(skeleton)):
        h = np.eye(4)
        h[:3, :3] = local[j]
        h[:3, 3] = skeleton.offsets[j] if skeleton.parents[j] >= 0 else root
        world[j] = h if skeleton.parents[j] < 0 else world[skeleton.parents[j]] @ h
    return np.array([w[:3, 3] for w in world]), np.array([w[:3, :3] for w in world])


@settings(max_examples=15, deadline=None)
@given(st.integers(1, 5000), st.integers(0, 2**31))
def test_batched_forward_matches_the_per_frame_chain(frames, seed):
    from aohm.io.figure import default_skeleton

    sk = default_skeleton()
    rng = np.random.default_rng(seed)
    angles = sk.rest_state + rng.uniform(-90, 90, (frames, len(sk), 3))
    roots = rng.uniform(-100, 100, (frames, 3))
    posed = forward(sk, roots, angles)
    for f in {0, frames // 2, frames - 1}:
        pos, rot = per_frame_reference(sk, roots[f], angles[f])
        assert np.allclose(posed.positions[f], pos, atol=1e-9)
        assert np.allclose(posed.rotations[f], rot, atol=1e-12)
    eff = posed.effectors[-1]
    k = list(sk.effector_names).index("LWRIST.end")
    j = sk.index["LWRIST"]
    assert np.allclose(eff[k], posed.positions[-1, j] + posed.rotations[-1, j] @ sk.effector_offsets[k])


def test_box_vertices_are_8_transformed_and_12_interpolated(skeleton):
    p = pose_with(skeleton, LELBOW=(70, 0, 30), LSHOULDER=(60, 120, 20))
    posed = forward_pose(skeleton, p)
    v = box_vertices(skeleton, posed)[0]
    assert v.shape == (18, 5, 4, 3)
    assert np.allclose(v[:, 2], (v[:, 0] + v[:, 4]) / 2)
    assert np.allclose(v[:, 1], 0.75 * v[:, 0] + 0.25 * v[:, 4])
    j = skeleton.index["LELBOW"]
    # the box's end rectangles are centred on the forearm's two ends, with the seg.file sizes
    assert np.allclose(v[j, 0].mean(axis=0), posed.positions[j], atol=1e-9)
    assert np.allclose(v[j, 4].mean(axis=0), posed.positions[skeleton.index["LWRIST"]], atol=1e-9)
    sides = np.linalg.norm(np.diff(v[j, 0], axis=0, append=v[j, 0][:1]), axis=1)
    assert sorted(np.round(sides, 9)) == [7.0, 7.0, 7.0, 7.0]
