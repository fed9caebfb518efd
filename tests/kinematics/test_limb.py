"""The frame a limb hangs from, with per-joint translations (P_j = P_parent +
W_parent · (offset_j + shift_j)), checked against whole-figure forward kinematics of a figure
whose offsets are moved by the same shifts."""

from __future__ import annotations

import copy

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.kinematics.fk import forward
from aohm.kinematics.limb import limb_of, parent_frames


def _moved(sk, shift):
    """The figure with every offset moved by ``shift`` (J, 3): the independent computation."""
    out = copy.copy(sk)
    out.offsets = sk.offsets + shift
    return out


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1), st.sampled_from(["RWRIST", "LWRIST", "LANKLE", "RANKLE"]), st.booleans())
def test_parent_frames_with_shifts_follow_the_moved_offsets(skeleton, seed, joint, per_frame):
    sk = skeleton
    rng = np.random.default_rng(seed)
    limb = limb_of(sk, joint)
    n = 3
    roots = sk.rest_root() + rng.uniform(-20, 20, (n, 3))
    angles = sk.rest_state + rng.uniform(-40, 40, (n, len(sk), 3)) * sk.free
    shifts = rng.uniform(-5, 5, (n, len(sk), 3) if per_frame else (len(sk), 3))
    frames, origin = parent_frames(sk, limb, roots, angles, shifts)
    for f in range(n):
        posed = forward(_moved(sk, shifts[f] if per_frame else shifts), roots[f], angles[f])
        parent = sk.parents[limb.upper]
        assert np.allclose(origin[f], posed.positions[limb.upper], atol=1e-9)
        assert np.allclose(frames[f], posed.rotations[parent] @ sk.limit_frames[limb.upper], atol=1e-12)


def test_no_shift_is_zero_shift_and_the_plain_frame(skeleton):
    sk = skeleton
    rng = np.random.default_rng(1)
    limb = limb_of(sk, "RWRIST")
    roots = sk.rest_root() + rng.uniform(-20, 20, (4, 3))
    angles = sk.rest_state + rng.uniform(-40, 40, (4, len(sk), 3)) * sk.free
    plain = parent_frames(sk, limb, roots, angles)
    zero = parent_frames(sk, limb, roots, angles, np.zeros((4, len(sk), 3)))
    for a, b in zip(plain, zero):
        np.testing.assert_array_equal(a, b)
    posed = forward(sk, roots, angles)
    assert np.allclose(plain[1], posed.positions[:, limb.upper], atol=1e-9)


def test_one_pose_and_many_give_the_same_frame(skeleton):
    # one pose is composed on floats, several on arrays: the same formula, the same answer
    sk = skeleton
    rng = np.random.default_rng(4)
    for joint in ("RWRIST", "LANKLE"):
        limb = limb_of(sk, joint)
        roots = sk.rest_root() + rng.uniform(-20, 20, (3, 3))
        angles = sk.rest_state + rng.uniform(-40, 40, (3, len(sk), 3)) * sk.free
        shifts = rng.uniform(-3, 3, (3, len(sk), 3))
        for sh in (None, shifts):
            frames, origin = parent_frames(sk, limb, roots, angles, sh)
            for i in range(3):
                f1, o1 = parent_frames(sk, limb, roots[i], angles[i], None if sh is None else sh[i])
                assert f1.shape == (1, 3, 3) and o1.shape == (1, 3)
                np.testing.assert_allclose(f1[0], frames[i], atol=1e-13)
                np.testing.assert_allclose(o1[0], origin[i], atol=1e-11)
