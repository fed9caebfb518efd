"""Joint limits during inbetweening: detection, nearest in-limit state, no frame left outside."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.interp import inbetween, interpolate_states
from aohm.interp.limits import bring_inside
from aohm.model.pose import nearest_inside
from aohm.interp.timing import layout
from aohm.model.pose import limit_mask
from aohm.model.rotation import direction

from .helpers import in_limit_states, key_film


def _dense_boundary(polygon, per_edge=600):
    """Points along every edge (great-circle slerp), in order round the polygon."""
    a, b = polygon.edges
    t = np.linspace(0, 1, per_edge, endpoint=False)[:, None]
    pts = []
    for p, q in zip(a, b):
        om = np.arccos(np.clip(p @ q, -1, 1))
        pts.append((np.sin((1 - t) * om) * p + np.sin(t * om) * q) / np.sin(om))
    return np.concatenate(pts)


def _stereographic_inside(polygon, dirs):
    """Independent inside test: project from the antipode of the pole (outside every patch here)
    onto the plane, where the patch is the bounded region of the projected boundary; a point is
    inside when the boundary winds round it (planar winding number of a dense polyline)."""
    ring = _dense_boundary(polygon)
    plane = ring[:, :2] / (1 + ring[:, 2:3])
    q = dirs[:, :2] / (1 + dirs[:, 2:3])
    rel = plane[None] - q[:, None]
    ang = np.arctan2(rel[..., 1], rel[..., 0])
    steps = np.diff(np.concatenate([ang, ang[:, :1]], axis=1), axis=1)
    steps = (steps + np.pi) % (2 * np.pi) - np.pi
    return np.abs(steps.sum(axis=1)) > np.pi


def _polygon_joints(skeleton):
    return [j for j, lim in enumerate(skeleton.limits) if lim.polygon is not None]


@settings(max_examples=5, deadline=None)
@given(seed=st.integers(0, 2**31))
def test_polygon_inside_agrees_with_an_independent_winding_number(skeleton, seed):
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(400, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    d = d[d[:, 2] > -0.95]  # keep away from the projection point
    for j in _polygon_joints(skeleton):
        poly = skeleton.limits[j].polygon
        clear = poly.boundary_distance(d) > 1e-3  # the dense ring is exact to ~1e-5
        np.testing.assert_array_equal(
            poly.contains_directions(d[clear]), _stereographic_inside(poly, d[clear]), err_msg=skeleton.names[j]
        )


def test_a_direction_on_a_vertex_meridian_beyond_the_vertex_is_outside(skeleton):
    poly = skeleton.limits[skeleton.index["LWRIST"]].polygon  # has the vertex (20°, 0°)
    assert not poly.contains_directions(direction(np.radians([30.0]), np.radians([0.0])))
    assert poly.contains_directions(direction(np.radians([10.0]), np.radians([0.0])))


def test_outside_states_go_to_the_nearest_point_of_the_patch(skeleton, rng):
    for name in ("LSHOULDER", "LHIP", "RANKLE", "UPPERTORSO"):
        j = skeleton.index[name]
        poly = skeleton.limits[j].polygon
        s = np.broadcast_to(skeleton.rest_state[j], (300, 3)).copy()
        s[:, 0] = rng.uniform(0, 170, 300)
        s[:, 1] = rng.uniform(-180, 180, 300)
        s = s[~poly.contains_directions(direction(*np.radians(s[:, :2].T)))]
        fixed = nearest_inside(skeleton, j, s)
        assert limit_mask(skeleton, _put(skeleton, j, fixed))[:, j].all()
        q = direction(*np.radians(s[:, :2].T))
        r = direction(*np.radians(fixed[:, :2].T))
        moved = np.arctan2(np.linalg.norm(np.cross(q, r), axis=1), np.sum(q * r, axis=1))
        ring = _dense_boundary(poly, 2000)
        best = np.arctan2(np.linalg.norm(np.cross(q[:, None], ring[None]), axis=-1), q @ ring.T).min(axis=1)
        # no boundary sample is nearer (the result sits INWARD = 1e-8 rad inside the boundary)
        assert (moved <= best + 2e-8).all(), name


def _put(skeleton, j, states):
    a = np.broadcast_to(skeleton.rest_state, (len(states),) + skeleton.rest_state.shape).copy()
    a[:, j] = states
    return a


def test_bring_inside_reports_exactly_the_states_it_moved(skeleton, rng):
    a = skeleton.rest_state + rng.uniform(-90, 90, (500, len(skeleton), 3))
    before = a.copy()
    anchors = np.broadcast_to(skeleton.rest_state, a.shape)
    moved = bring_inside(skeleton, a, anchors)
    assert limit_mask(skeleton, a).all()
    free = np.broadcast_to(skeleton.free, a.shape)
    raw = before.copy()
    raw[~free] = a[~free]  # missing DOFs reset, not "corrected"
    np.testing.assert_array_equal(moved, ~limit_mask(skeleton, raw))
    np.testing.assert_array_equal(a[~moved], raw[~moved])


@pytest.mark.parametrize("mode", ["linear", "slerp", "spline"])
@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31), n=st.integers(1, 15), keys=st.integers(2, 5))
def test_no_output_frame_leaves_a_joint_limit(skeleton, mode, seed, n, keys):
    rng = np.random.default_rng(seed)
    film = key_film(
        skeleton,
        in_limit_states(skeleton, rng, keys, spread=90),
        skeleton.rest_root() + rng.uniform(-30, 30, (keys, 3)),
    )
    kw = {}
    if mode == "spline":
        kw = {
            "tension": rng.uniform(-1, 1, keys),
            "continuity": rng.uniform(-1, 1, keys),
            "bias": rng.uniform(-1, 1, keys),
        }
    ease = rng.uniform(0, 0.5, (keys - 1, 2))
    out, report = inbetween(film, n, mode, ease=ease, **kw)
    assert limit_mask(skeleton, out.angles).all()
    for j in _polygon_joints(skeleton):  # and by the independent test
        d = direction(*np.radians(out.angles[:, j, :2].T))
        near = skeleton.limits[j].polygon.boundary_distance(d) < 1e-3
        assert _stereographic_inside(skeleton.limits[j].polygon, d[~near]).all()
    # every state the report names was outside after interpolation; every other one untouched
    raw = _raw(film, n, mode, ease, kw)
    named = np.zeros(out.angles.shape[:2], bool)
    for f, name in report.corrected:
        named[f - 1, skeleton.index[name]] = True
    assert not limit_mask(skeleton, raw)[named].any()
    np.testing.assert_allclose(out.angles[~named], raw[~named], atol=1e-9)


def _raw(film, n, mode, ease, kw):
    from aohm.interp.ease import eased

    sk = film.skeleton
    timing = layout(np.full(len(film) - 1, n))
    u = eased(timing.u, ease[timing.gap, 0], ease[timing.gap, 1])
    k = len(film)
    t, c, b = (np.broadcast_to(np.asarray(kw.get(x, 0.0)), (k,)) for x in ("tension", "continuity", "bias"))
    _, angles = interpolate_states(film, timing, mode, u, t, c, b)
    angles[..., ~sk.free] = sk.rest_state[~sk.free]
    return angles
