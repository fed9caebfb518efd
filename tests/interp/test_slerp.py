"""Slerp mode: each spherical joint's swing-twist rotation along the shortest arc."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.interp import inbetween
from aohm.interp.slerp import quaternion_matrices, quaternions
from aohm.model.rotation import axis_angle, direction, swing_twist

from .helpers import great_circle_inside, in_limit_states, key_film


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
def test_slerp_of_a_whole_rotation_lies_on_the_geodesic_between_the_keys(skeleton, seed, n):
    # WAIST has no direction limit: its whole rotation is slerped (axis-angle, not quaternions)
    rng = np.random.default_rng(seed)
    film = key_film(skeleton, in_limit_states(skeleton, rng, 2, spread=45))
    out, report = inbetween(film, n, "slerp", stage2=False)
    j = skeleton.index["WAIST"]
    r0, r1 = _rotation(film.angles[0, j]), _rotation(film.angles[1, j])
    axis, angle = _axis_angle_of(r0.T @ r1)
    for k in range(1, n + 1):
        expect = r0 @ axis_angle(axis, angle * k / (n + 1))
        np.testing.assert_allclose(_rotation(out.angles[k, j]), expect, atol=1e-9)


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**31), n=st.integers(1, 9))
def test_slerp_swings_a_limited_segment_on_the_great_circle_and_twists_it_evenly(skeleton, seed, n):
    # a joint with a limit patch: its segment direction moves on the great circle between the
    # key directions at the slerp fraction (hand-worked: the angle from d0 is k/(n+1) of the
    # whole), and its twist ψ linearly
    rng = np.random.default_rng(seed)
    film = key_film(skeleton, in_limit_states(skeleton, rng, 2, spread=45))
    out, report = inbetween(film, n, "slerp", stage2=False)
    corrected = {(f, j) for f, j in report.corrected}
    for name in ("LSHOULDER", "RHIP", "UPPERTORSO", "LWRIST"):
        j = skeleton.index[name]
        if not great_circle_inside(skeleton, j, film.angles[0, j], film.angles[1, j], n):
            continue
        d0, d1 = (direction(*np.radians(film.angles[i, j, :2])) for i in (0, 1))
        whole = np.arccos(np.clip(d0 @ d1, -1, 1))
        normal = np.cross(d0, d1)
        for k in range(1, n + 1):
            if (k + 1, name) in corrected:
                continue
            d = direction(*np.radians(out.angles[k, j, :2]))
            if np.linalg.norm(normal) > 1e-6:
                assert abs(d @ normal) / np.linalg.norm(normal) < 1e-9, name
            assert np.arccos(np.clip(d @ d0, -1, 1)) == pytest.approx(whole * k / (n + 1), abs=1e-9)
            psi = film.angles[0, j, 2] + (film.angles[1, j, 2] - film.angles[0, j, 2]) * k / (n + 1)
            assert out.angles[k, j, 2] == pytest.approx(psi, abs=1e-9)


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
    assert abs(d_lin @ plane / np.linalg.norm(plane)) > 0.05  # linear leaves the plane


def test_joints_without_twist_stay_without_twist(skeleton, rng):
    film = key_film(skeleton, in_limit_states(skeleton, rng, 3, spread=60))
    out, _ = inbetween(film, 6, "slerp", stage2=False)
    no_twist = ~skeleton.free[:, 2]
    np.testing.assert_array_equal(out.angles[:, no_twist, 2], 0.0)
