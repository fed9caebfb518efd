import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.errors import LimitViolation
from aohm.model.limits import JointLimits, RangeLimit, SphericalPolygon
from aohm.model.rotation import direction, polar_angles


def gnomonic_inside(vertices_deg, theta_deg, phi_deg):
    """Independent test for polygons inside the pole's hemisphere: the gnomonic projection
    maps great circles to straight lines, so the planar even-odd ray test applies."""
    v = direction(np.radians(vertices_deg[:, 0]), np.radians(vertices_deg[:, 1]))
    q = direction(np.radians(theta_deg), np.radians(phi_deg))
    px, py = v[:, 0] / v[:, 2], v[:, 1] / v[:, 2]
    qx, qy = q[0] / q[2], q[1] / q[2]
    inside = False
    n = len(px)
    for i in range(n):
        x1, y1, x2, y2 = px[i], py[i], px[(i + 1) % n], py[(i + 1) % n]
        if (y1 > qy) != (y2 > qy):
            xc = x1 + (qy - y1) * (x2 - x1) / (y2 - y1)
            if xc > qx:
                inside = not inside
    return inside


@st.composite
def star_polygons(draw):
    """Random star-shaped (often non-convex) polygons around the pole, θ < 80°."""
    n = draw(st.integers(3, 9))
    gaps = np.array(draw(st.lists(st.floats(0.2, 1.0), min_size=n, max_size=n)))
    phis = np.cumsum(gaps) / gaps.sum() * 360.0 + draw(st.floats(-180, 180))
    if np.max(np.diff(np.r_[phis, phis[0] + 360])) >= 170:
        phis = np.linspace(0, 360, n, endpoint=False) + phis[0]
    thetas = np.array(draw(st.lists(st.floats(10, 80), min_size=n, max_size=n)))
    return np.stack([thetas, (phis + 180) % 360 - 180], axis=1)


@settings(max_examples=40, deadline=None)
@given(star_polygons(), st.lists(st.tuples(st.floats(0, 85), st.floats(-180, 180)), min_size=20, max_size=20))
def test_polygon_inside_agrees_with_the_planar_test_of_the_gnomonic_projection(verts, queries):
    try:
        poly = SphericalPolygon(tuple(map(tuple, verts)))
    except ValueError:
        return  # a degenerate random polygon (self-crossing) is refused, which is tested below
    for t, p in queries:
        q = direction(np.radians(t), np.radians(p))
        if poly.boundary_distance(q) < 1e-6:
            continue  # on the edge the two tests may disagree within rounding
        assert bool(poly.contains(t, p)) == gnomonic_inside(verts, t, p)


def test_convex_and_non_convex_polygons_across_the_antimeridian():
    # a non-convex "C" shape, open towards φ = 0, whose edges cross φ = ±180°
    verts = ((60, 30), (60, 90), (60, 150), (60, -150), (60, -90), (60, -30), (25, -20), (15, 0), (25, 20))
    poly = SphericalPolygon(verts)
    assert poly.contains(0, 0)  # the pole
    assert poly.contains(50, 180)  # across the antimeridian, inside
    assert not poly.contains(50, 0)  # in the notch of the C
    assert not poly.contains(70, 180)  # beyond the edge
    assert poly.contains(55, -170) and poly.contains(55, 170)


def test_polygon_refusals():
    with pytest.raises(ValueError, match="at least 3"):
        SphericalPolygon(((10, 0), (10, 90)))
    with pytest.raises(ValueError, match="crosses itself"):
        SphericalPolygon(((40, 0), (40, 90), (40, 180), (60, 45), (40, -90)))
    with pytest.raises(ValueError, match="crosses itself"):
        SphericalPolygon(((40, 0), (40, 180), (40, 90), (40, -90)))


def test_nearest_boundary_point_lands_on_the_boundary():
    poly = SphericalPolygon(((30, 0), (30, 120), (30, -120)))
    q = direction(np.radians([80, 70, 5]), np.radians([10, -100, 40]))
    near = poly.nearest_boundary_point(q)
    assert np.all(poly.boundary_distance(near) < 1e-9)
    assert np.allclose(np.arccos(np.clip(np.sum(near * q, -1), -1, 1)), poly.boundary_distance(q), atol=1e-9)


def test_range_limits_theta_and_wrapping_phi():
    phi = RangeLimit(150, 210, periodic=True)
    assert phi.contains(180) and phi.contains(-170) and phi.contains(155)
    assert not phi.contains(0) and not phi.contains(-140)
    assert phi.clamp(-140) == pytest.approx(-150)  # 210 read as -150
    theta = RangeLimit(0, 145)
    assert theta.contains(145) and not theta.contains(146) and theta.clamp(-5) == 0


def test_violation_names_joint_dof_value_and_limit():
    lim = JointLimits(theta=RangeLimit(0, 145), psi=RangeLimit(-80, 80))
    v = lim.violation("RELBOW", [150, 0, 0])
    assert isinstance(v, LimitViolation)
    assert "RELBOW" in str(v) and "θ" in str(v) and "150" in str(v) and "145" in str(v)
    assert lim.violation("RELBOW", [90, 0, 10]) is None


def test_default_shoulder_limit_patch(skeleton):
    i = skeleton.joint_index("LSHOULDER")
    frame = skeleton.limit_frames[i]
    poly = skeleton.limits[i].polygon

    def inside(world_dir):
        t, p = polar_angles(frame.T @ (np.asarray(world_dir, float) / np.linalg.norm(world_dir)))
        return bool(poly.contains(np.degrees(t), np.degrees(p)))

    assert inside([0, -1, 0])  # hanging at rest
    assert inside([0, 0, 1])  # straight forward
    assert inside([1, 0, 0])  # abducted 90°
    assert inside([0.1, 1, 0.1])  # overhead
    assert not inside([0, 0, -1])  # straight back: beyond 50° extension
    assert not inside([-1, 0, -0.3])  # behind and across the body


@settings(max_examples=30, deadline=None)
@given(st.floats(0, 180), st.floats(-180, 180), st.floats(-180, 180))
def test_into_limits_returns_states_inside(skeleton, theta, phi, psi):
    """The one correction (polygon and ranges, pulled back towards an anchor where that misses):
    every state comes out strictly inside, and an inside state is kept."""
    from aohm.model.pose import into_limits, joint_limit_mask

    for name in ("RSHOULDER", "LWRIST", "RHIP"):
        j = skeleton.index[name]
        state = np.where(skeleton.free[j], [theta, phi, psi], skeleton.rest_state[j])
        out = into_limits(skeleton, j, state, skeleton.rest_state[j])
        assert joint_limit_mask(skeleton, j, out).all()
        if joint_limit_mask(skeleton, j, state).all():
            assert np.array_equal(out[0], state)
