"""Mirror pose: the mirrored pose's world positions are the reflection x → −x of the
original's, every joint and end, within 1e-9 cm; one side onto the other; bad figures refused."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.errors import LimitViolation
from aohm.io.registry import load_any
from aohm.kinematics.fk import forward
from aohm.model.mirror import MirrorError, mirror_arrays, mirror_pose, symmetry_of
from aohm.model.pose import Pose, limit_mask, random_in_limit_states

REFLECT = np.array([-1.0, 1.0, 1.0])


def by_name(sk):
    return {sk.names[j]: sk.names[k] for j, k in enumerate(symmetry_of(sk).partner)}


def test_default_figure_pairs_by_name(skeleton):
    pairs = by_name(skeleton)
    for side in ("CLAVICLE", "SHOULDER", "ELBOW", "WRIST", "HIP", "KNEE", "ANKLE"):
        assert pairs["L" + side] == "R" + side and pairs["R" + side] == "L" + side
    for centre in ("WAIST", "UPPERTORSO", "THROAT", "NECK"):
        assert pairs[centre] == centre


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), shift=st.tuples(*[st.floats(-300, 300)] * 3))
def test_mirrored_world_positions_are_the_reflection(skeleton, seed, shift):
    rng = np.random.default_rng(seed)
    angles = random_in_limit_states(skeleton, 8, rng, spread=90.0)
    roots = np.asarray(shift) + rng.uniform(-50, 50, (8, 3))
    m_roots, m_angles = mirror_arrays(skeleton, roots, angles, "both")
    before = forward(skeleton, roots, angles)
    after = forward(skeleton, m_roots, m_angles)
    sym = symmetry_of(skeleton)
    # joint k of the mirror image sits where its partner's reflection is
    assert np.abs(after.positions[:, sym.partner] - before.positions * REFLECT).max() < 1e-9
    assert np.abs(after.effectors[:, sym.effector_partner] - before.effectors * REFLECT).max() < 1e-9
    assert limit_mask(skeleton, m_angles).all()


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), side=st.sampled_from(["left", "right"]))
def test_one_side_onto_the_other(skeleton, seed, side):
    rng = np.random.default_rng(seed)
    angles = random_in_limit_states(skeleton, 4, rng, spread=90.0)
    roots = rng.uniform(-50, 50, (4, 3)) + [0, 100, 0]
    _, out = mirror_arrays(skeleton, roots, angles, side)
    sym = symmetry_of(skeleton)
    source = 1 if side == "left" else -1
    keep = sym.side != -source
    assert np.array_equal(out[:, keep], angles[:, keep])  # the source side and the spine stay
    # with a symmetric spine the result is symmetric: its own mirror image
    spine = sym.side == 0
    angles[:, spine] = skeleton.rest_state[spine]
    _, out = mirror_arrays(skeleton, np.zeros((4, 3)), angles, side)
    p = forward(skeleton, np.zeros((4, 3)), out).positions
    assert np.abs(p[:, sym.partner] - p * REFLECT).max() < 1e-9


def test_mirror_twice_is_the_pose(skeleton):
    rng = np.random.default_rng(7)
    angles = random_in_limit_states(skeleton, 50, rng)
    roots = rng.uniform(-50, 50, (50, 3))
    r2, a2 = mirror_arrays(skeleton, *mirror_arrays(skeleton, roots, angles))
    p0 = forward(skeleton, roots, angles).positions
    p2 = forward(skeleton, r2, a2).positions
    assert np.abs(p2 - p0).max() < 1e-9


def test_mirror_pose_of_the_initial_orientation_is_itself(skeleton):
    pose = Pose.initial(skeleton)
    m = mirror_pose(skeleton, pose)
    p0 = forward(skeleton, pose.root, pose.angles).positions
    p1 = forward(skeleton, m.root, m.angles).positions
    assert np.abs(p1 - p0).max() < 1e-9


def test_a_figure_without_pairs_is_refused(arm_skeleton):
    with pytest.raises(MirrorError, match="no left/right pairs"):
        symmetry_of(arm_skeleton)


def test_unequal_limits_refuse_a_mirror_outside_them(tmp_path, data_dir):
    # the right elbow may bend only to 90°: a left elbow at 120° cannot be mirrored onto it
    text = (data_dir / "joint.file").read_text()
    head, right = text.split("joint RELBOW parent RSHOULDER", 1)
    right = right.replace("theta     0 145", "theta     0 90", 1)
    (tmp_path / "joint.file").write_text(head + "joint RELBOW parent RSHOULDER" + right)
    film = load_any(tmp_path / "joint.file")
    sk = film.skeleton
    angles = film.angles.copy()
    angles[0, sk.index["LELBOW"], 0] = 120.0
    with pytest.raises(LimitViolation, match="RELBOW"):
        mirror_arrays(sk, film.roots, angles, "left")


def test_captures_pair_by_name_and_structure(bvh_dir):
    film = load_any(bvh_dir / "mocapbank_19joints.bvh")
    pairs = by_name(film.skeleton)
    assert pairs["LeftWrist"] == "RightWrist" and pairs["RightKnee"] == "LeftKnee"
    # a capture's rest pose is only nearly symmetric: the mirror is a reflection to within it
    sk = film.skeleton
    r, a = mirror_arrays(sk, film.roots[:20], film.angles[:20])
    sym = symmetry_of(sk)
    x0 = sym.plane_x
    before = forward(sk, film.roots[:20], film.angles[:20]).positions
    after = forward(sk, r, a).positions
    gap = np.abs(after[:, sym.partner] - (before * REFLECT + [2 * x0, 0, 0])).max()
    assert gap < 0.05 * sk.height


def test_pairs_by_structure_when_names_say_nothing(tmp_path, data_dir):
    import re

    text = (data_dir / "joint.file").read_text()
    text = re.sub(r"\bL(CLAVICLE|SHOULDER|ELBOW|WRIST|HIP|KNEE|ANKLE)\b", r"A\1", text)
    text = re.sub(r"\bR(CLAVICLE|SHOULDER|ELBOW|WRIST|HIP|KNEE|ANKLE)\b", r"B\1", text)
    (tmp_path / "joint.file").write_text(text)
    sk = load_any(tmp_path / "joint.file").skeleton
    pairs = by_name(sk)
    assert pairs["AWRIST"] == "BWRIST" and pairs["BANKLE"] == "AANKLE" and pairs["NECK"] == "NECK"
