"""Joint states from segment rotations: the inverse of R = L · S · S0ᵀ · Lᵀ."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.kinematics.fk import local_rotations
from aohm.motion.frames import local_rotation, rot_x, rot_y, state_for_rotation


@settings(max_examples=80, deadline=None)
@given(j=st.integers(0, 17), t=st.floats(1, 150), p=st.floats(-179, 179), q=st.floats(-80, 80))
def test_state_for_rotation_inverts_the_joint_rotation(skeleton, j, t, p, q):
    state = np.array([t, p if skeleton.free[j, 1] else skeleton.rest_state[j, 1], q if skeleton.free[j, 2] else 0.0])
    r = local_rotation(skeleton, j, state)
    back = state_for_rotation(skeleton, j, r)
    assert np.allclose(local_rotation(skeleton, j, back), r, atol=1e-9)
    angles = np.tile(skeleton.rest_state, (1, 1, 1))
    angles[0, j] = state
    assert np.allclose(local_rotations(skeleton, angles)[0, j], r, atol=1e-12)  # same as FK's


def test_elementary_rotations_follow_the_world_axes():
    assert np.allclose(rot_x(90) @ [0, 1, 0], [0, 0, 1])  # +Y tips forward to +Z
    assert np.allclose(rot_y(90) @ [0, 0, 1], [1, 0, 0])  # forward turns to the figure's left


def test_knee_flexion_is_theta_and_keeps_its_fixed_phi(skeleton):
    j = skeleton.index["RKNEE"]
    assert np.allclose(state_for_rotation(skeleton, j, rot_x(60)), [60, 0, 0], atol=1e-9)
