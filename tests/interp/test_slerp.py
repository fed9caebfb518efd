"""Slerp mode: each spherical joint's swing-twist rotation along the shortest arc."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.interp import inbetween
from aohm.interp.slerp import quaternion_matrices, quaternions
from aohm.model.rotation import axis_angle, direction, swing_twist

from .helpers import in_limit_states, key_film


def _rotation(state_deg):
    return swing_twist(*np.radians(np.asarray(state_deg, float)).T)


def _axis_angle_of(m):
    """Axis and angle of a rotation matrix, from its trace and skew part (not quaternions)."""
    angle = np.arccos(np.clip((np.trace(m) - 1) / 2, -1, 1))
    axis = np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])
    return axis / np.linalg.norm(axis), angle


@settings(max_examples=20, deadline=None)
@given(st.lists(st.floats(-720, 720), min_size=3, max_size=3))
def test_quaternion_of_the_swing_twist_product(state):
    np.testing.assert_allclose(quaternion_matrices(quaternions(np.array(state))), _rotation(state), atol=1e-12)


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**31), n=st.integers(1, 9))
def test_slerp_inbetweens_lie_on_the_geodesic_between_the_keys(skeleton, seed, n):
    rng = np.random.default_rng(seed)
    film = key_film(skeleton, in_limit_states(skeleton, rng, 2, spread=45))
    out, report = inbetween(film, n, "slerp", stage2=False)
    corrected = {(f, j) for f, j in report.corrected}
    for name in ("LSHOULDER", "RHIP", "UPPERTORSO", "WAIST", "LWRIST"):
        j = skeleton.index[name]
        r0, r1 = _rotation(film.angles[0, j]), _rotation(film.angles[1, j])
        axis, angle = _axis_angle_of(r0.T @ r1)
        for k in range(1, n + 1):
            if (k + 1, name) in corrected:
                continue
            expect = r0 @ axis_angle(axis, angle * k / (n + 1))
            np.testing.assert_allclose(_rotation(out.angles[k, j]), expect, atol=1e-9, err_msg=name)


def test_a_key_on_the_pole_gives_no_azimuth_sweep(skeleton):
    # WAIST (no limits) from the pole straight up to θ 40°, φ 120°: linear φ would sweep from
    # 0° to 120° and bend the trunk sideways on the way; slerp swings straight in the φ 120° plane
    w = skeleton.index["WAIST"]
    a = np.broadcast_to(skeleton.rest_state, (2, len(skeleton), 3)).copy()
    a[1, w] = [40.0, 120.0, 0.0]
    out, _ = inbetween(key_film(skeleton, a), 7, "slerp", stage2=False)
    np.testing.assert_allclose(out.angles[1:-1, w, 1], 120.0, atol=1e-9)
    np.testing.assert_allclose(out.angles[1:-1, w, 0], 40.0 * np.arange(1, 8) / 8, atol=1e-9)
    np.testing.assert_allclose(out.angles[1:-1, w, 2], 0.0, atol=1e-9)
    lin, _ = inbetween(key_film(skeleton, a), 7, "linear", stage2=False)
    d_lin = direction(*np.radians(lin.angles[4, w, :2]))
    plane = np.cross([0, 0, 1.0], direction(*np.radians([40.0, 120.0])))
    assert abs(d_lin @ plane / np.linalg.norm(plane)) > 0.05     # linear leaves the plane


def test_joints_without_twist_stay_without_twist(skeleton, rng):
    film = key_film(skeleton, in_limit_states(skeleton, rng, 3, spread=60))
    out, _ = inbetween(film, 6, "slerp", stage2=False)
    no_twist = ~skeleton.free[:, 2]
    np.testing.assert_array_equal(out.angles[:, no_twist, 2], 0.0)
