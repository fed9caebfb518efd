import numpy as np
from hypothesis import given, settings, strategies as st

from aohm.model.rotation import (axis_angle, direction, frame_from_pole, polar_angles, swing_twist,
                                 swing_twist_angles)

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
