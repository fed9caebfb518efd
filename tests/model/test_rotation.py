import numpy as np
from hypothesis import given, settings, strategies as st

from aohm.model.rotation import axis_angle, direction, frame_from_pole, polar_angles, swing_twist, swing_twist_angles

angle = st.floats(-np.pi, np.pi, allow_nan=False)


def rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


@settings(max_examples=60, deadline=None)
@given(angle, angle, angle)
def test_swing_twist_is_the_product_of_design_md(theta, phi, psi):
    expected = rz(phi) @ ry(theta) @ rz(-phi) @ rz(psi)
    assert np.allclose(swing_twist(theta, phi, psi), expected, atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.0, np.pi * 0.999), angle, angle)
def test_swing_takes_the_pole_to_the_direction_and_inverse_recovers_the_rotation(theta, phi, psi):
    m = swing_twist(theta, phi, psi)
    assert np.allclose(m @ [0, 0, 1], direction(theta, phi), atol=1e-12)
    t, p, s = swing_twist_angles(m)
    assert np.allclose(swing_twist(t, p, s), m, atol=1e-9)


def test_zero_twist_means_no_rotation_about_the_swung_axis_in_the_plane_of_swing():
    # swinging by θ about the axis perpendicular to the pole and the direction: the vector
    # perpendicular to the swing plane must stay where it was (no induced twist)
    for phi in np.linspace(-3, 3, 7):
        m = swing_twist(0.7, phi, 0.0)
        perp = np.array([-np.sin(phi), np.cos(phi), 0.0])
        assert np.allclose(m @ perp, perp, atol=1e-12)


def test_polar_angles_of_the_pole_and_frame_from_pole():
    t, p = polar_angles(np.array([0.0, 0.0, 1.0]))
    assert t == 0 and p == 0
    frame = frame_from_pole([0, -1, 0], [0, 0, 1])
    assert np.allclose(frame[:, 2], [0, -1, 0]) and np.allclose(frame[:, 0], [0, 0, 1])
    assert np.isclose(np.linalg.det(frame), 1.0)


def test_axis_angle_quarter_turn():
    assert np.allclose(axis_angle([0, 0, 1], np.pi / 2) @ [1, 0, 0], [0, 1, 0])


@settings(max_examples=60, deadline=None)
@given(angle, angle, st.sampled_from([0.0, np.pi, np.pi - 1e-13, 1e-13]))
def test_inverse_on_the_pole_and_its_antipode(psi, phi, theta):
    m = swing_twist(theta, phi, psi)
    t, p, s = swing_twist_angles(m)
    assert np.allclose(swing_twist(t, p, s), m, atol=1e-12)


# --- the joint rotation R_j = L_j · S(θ, φ, ψ) · C_j and its inverse ----------------------------
from aohm.model.rotation import joint_rotation, joint_rotations, joint_states, swing_twist_degrees  # noqa: E402

deg = st.floats(-179.0, 179.0, allow_nan=False)


def _by_hand(sk, j, state):
    """R_j from the definition: the limit frame, the swing-twist product of docs/design.md written
    with elementary rotations, and the rest state's swing undone (R = I at rest)."""
    t, p, q = np.radians(state)
    t0, p0 = np.radians(sk.rest_state[j, :2])
    lf = sk.limit_frames[j]
    s = rz(p) @ ry(t) @ rz(-p) @ rz(q)
    s0 = rz(p0) @ ry(t0) @ rz(-p0)
    return lf @ s @ s0.T @ lf.T


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 17), deg, deg, deg)
def test_joint_rotation_is_the_definition(skeleton, j, t, p, q):
    state = np.array([t, p, q])
    assert np.allclose(joint_rotation(skeleton, j, state), _by_hand(skeleton, j, state), atol=1e-12)


def test_every_joint_at_rest_has_no_rotation(skeleton):
    assert np.allclose(joint_rotations(skeleton, skeleton.rest_state), np.eye(3), atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_joint_rotations_of_every_joint_and_of_a_chain(skeleton, seed):
    rng = np.random.default_rng(seed)
    angles = rng.uniform(-180, 180, (4, len(skeleton), 3))
    every = joint_rotations(skeleton, angles)
    assert every.shape == (4, len(skeleton), 3, 3)
    for j in range(len(skeleton)):
        for f in range(4):
            assert np.allclose(every[f, j], _by_hand(skeleton, j, angles[f, j]), atol=1e-12)
    chain = [0, 3, 5]
    assert np.array_equal(joint_rotations(skeleton, angles, chain), every[:, chain])


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 17), st.floats(-170, 170), deg, deg)
def test_joint_states_invert_the_joint_rotation(skeleton, j, t, p, q):
    sk = skeleton
    state = np.where(sk.free[j], [t, p, q], sk.rest_state[j])
    r = _by_hand(sk, j, state)
    back = joint_states(sk, j, r)
    assert np.allclose(_by_hand(sk, j, back), r, atol=1e-9)
    if sk.flexion[j]:  # the fixed φ is kept; the swing's side is θ's sign
        assert back[1] == sk.rest_state[j, 1] and np.isclose(back[0], state[0], atol=1e-7)
    else:
        assert back[0] >= 0 and -180 <= back[2] < 180


def test_joint_states_are_batched(skeleton):
    rng = np.random.default_rng(3)
    j = skeleton.index["RSHOULDER"]
    states = np.column_stack([rng.uniform(1, 170, 50), rng.uniform(-179, 179, 50), rng.uniform(-179, 179, 50)])
    r = joint_rotation(skeleton, j, states)
    assert r.shape == (50, 3, 3)
    assert np.allclose(joint_states(skeleton, j, r), states, atol=1e-7)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.01, np.pi - 0.01), angle, angle)
def test_the_swing_twist_split(theta, phi, psi):
    # S = swing · twist: the twist turns about the pole, the swing takes the pole to the
    # direction by the shortest arc (its axis perpendicular to both)
    m = swing_twist(theta, phi, psi)
    t, p, q = np.radians(swing_twist_degrees(m))
    swing = m @ rz(-q)
    axis = np.cross([0, 0, 1], direction(theta, phi))
    assert np.allclose(swing @ axis, axis, atol=1e-12)
    assert np.allclose(swing @ [0, 0, 1], direction(theta, phi), atol=1e-12)
    assert np.allclose([t, p], [theta, phi], atol=1e-9)
