"""Cameras and views: axes of the standard views, projection against hand-worked formulas,
unproject as the inverse of project, SCALE, orbit/pan/zoom, framing."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.render.camera import Camera
from aohm.render.views import Views, ViewError

VP = (10, 20, 400, 300)  # x, y_top, w, h


def test_front_view_shows_x_right_and_y_up():
    cam = Camera.standard("front", target=np.zeros(3), half_height=100.0)
    c, r, u = cam.project([[0, 0, 0], [50, 0, 0], [0, 50, 0]], VP)
    assert c == pytest.approx([210, 170])
    # ortho by hand: 300 px show 200 cm, so 50 cm is 75 px
    assert r == pytest.approx([285, 170])
    assert u == pytest.approx([210, 95])


def test_side_view_looks_along_minus_x_and_top_view_along_minus_y():
    side = Camera.standard("side", target=np.zeros(3))
    r, _, b = side.basis()
    assert b == pytest.approx([1, 0, 0]) and r == pytest.approx([0, 0, -1])  # the figure faces left
    top = Camera.standard("top", target=np.zeros(3))
    r, u, b = top.basis()
    assert b == pytest.approx([0, 1, 0]) and r == pytest.approx([1, 0, 0]) and u == pytest.approx([0, 0, -1])
    iso = Camera.standard("iso")
    assert iso.basis()[2] == pytest.approx(np.ones(3) / math.sqrt(3))


def test_depth_does_not_move_a_point_in_parallel_but_does_in_perspective():
    cam = Camera.standard("front", target=np.zeros(3))
    a, b = cam.project([[30, 20, 0], [30, 20, 80]], VP)
    assert a == pytest.approx(b)
    cam.perspective = True
    a, b = cam.project([[30, 20, 0], [30, 20, 80]], VP)
    assert np.linalg.norm(b - [210, 170]) > np.linalg.norm(a - [210, 170]) + 1  # nearer looks bigger


def test_perspective_projection_by_similar_triangles():
    cam = Camera.standard("front", target=np.zeros(3), half_height=100.0, perspective=True, fov=40.0)
    d = 100.0 / math.tan(math.radians(20))
    p = np.array([25.0, -10.0, 30.0])
    # eye at (0, 0, d): screen offset = f · x / (d − z), f = (h/2) / tan(fov/2)
    f = 150 / math.tan(math.radians(20))
    col, row = cam.project(p, VP)
    assert col == pytest.approx(210 + f * p[0] / (d - p[2]))
    assert row == pytest.approx(170 - f * p[1] / (d - p[2]))


cameras = st.builds(
    Camera,
    yaw=st.floats(-180, 180),
    pitch=st.floats(-90, 90),
    target=st.tuples(*[st.floats(-200, 200)] * 3).map(np.array),
    half_height=st.floats(20, 500),
    perspective=st.booleans(),
    scale=st.floats(0.2, 5),
)


@settings(max_examples=60, deadline=None)
@given(cameras, st.tuples(*[st.floats(-150, 150)] * 3))
def test_unproject_through_a_point_inverts_project(cam, p):
    p = np.asarray(p)
    if cam.perspective and (p - cam.eye()) @ -cam.basis()[2] < 5:
        return  # behind or at the eye
    px = cam.project(p, VP)
    assert cam.unproject(px, VP, through=p) == pytest.approx(p, abs=1e-6 * (1 + np.abs(p).max()) + 1e-5)


@settings(max_examples=40, deadline=None)
@given(cameras, st.tuples(*[st.floats(-150, 150)] * 3), st.sampled_from([0, 1, 2]))
def test_unproject_onto_an_axis_plane_stays_in_it(cam, p, axis):
    n = np.eye(3)[axis]
    q = cam.unproject((150.0, 120.0), VP, through=p, normal=n)
    o, d = cam.ray((150.0, 120.0), VP)
    if abs(n @ d) > 1e-3 and (q - o) @ d > 1e-3:  # the plane is met in front of the eye
        assert q[axis] == pytest.approx(p[axis], abs=1e-6 * (1 + abs(p[axis])) + 1e-4)
        assert cam.project(q, VP) == pytest.approx([150, 120], abs=1e-4)


@pytest.mark.parametrize("perspective", [False, True])
def test_scale_200_percent_doubles_distances_from_the_centre(perspective):
    cam = Camera.standard("iso", target=np.array([0, 90.0, 0]), perspective=perspective)
    pts = np.array([[20, 150, 5], [-30, 10, 40], [0, 90, 0]])
    a = cam.project(pts, VP) - [210, 170]
    cam.scale = 2.0
    b = cam.project(pts, VP) - [210, 170]
    assert b == pytest.approx(2 * a)


def test_frame_puts_every_point_inside_the_view():
    rng = np.random.default_rng(3)
    pts = rng.uniform([-40, 0, -20], [60, 180, 30], (200, 3))
    for view in ("front", "side", "top", "iso"):
        for persp in (False, True):
            cam = Camera.standard(view, perspective=persp)
            cam.frame(pts, VP[2] / VP[3])
            px = cam.project(pts, VP)
            assert (px[:, 0] >= VP[0]).all() and (px[:, 0] <= VP[0] + VP[2]).all()
            assert (px[:, 1] >= VP[1]).all() and (px[:, 1] <= VP[1] + VP[3]).all()
            # and it fills the view: the largest extent reaches at least 70 % of it
            ext = np.ptp(px, axis=0) / VP[2:]
            assert ext.max() > 0.7


def test_pan_moves_the_picture_with_the_mouse():
    cam = Camera.standard("front", target=np.array([0, 90.0, 0]))
    p = np.array([10.0, 100.0, 0.0])
    before = cam.project(p, VP)
    cam.pan(12, -7, VP[3])
    assert cam.project(p, VP) == pytest.approx(before + [12, -7])


def test_orbit_turns_and_clamps_the_pitch_and_zoom_magnifies():
    cam = Camera.standard("iso")
    yaw = cam.yaw
    cam.orbit(10, 0)
    assert cam.yaw == pytest.approx(yaw - 4)
    cam.orbit(0, 1000)
    assert cam.pitch == 90
    h = cam.half_height
    cam.zoom(2)
    assert cam.half_height == pytest.approx(h / 2)


def test_quad_viewports_tile_the_canvas():
    v = Views("quad")
    ports = dict(v.viewports(641, 401))
    area = np.zeros((401, 641), int)
    for x, y, w, h in ports.values():
        area[y : y + h, x : x + w] += 1
    assert (area == 1).all()
    assert ports["top"][:2] == (0, 0) and ports["front"][1] > 0 and ports["side"][0] > 0
    assert v.view_at(500, 300, 641, 401)[0] == "side"
    assert v.free_view("iso") and not v.free_view("front")
    v.set_layout("front")
    assert v.viewports(100, 80) == [("front", (0, 0, 100, 80))] and v.free_view("front")


def test_unknown_view_and_bad_scale_are_refused():
    with pytest.raises(ViewError, match="unknown view 'back'"):
        Views("back")
    with pytest.raises(ViewError, match="SCALE"):
        Views().set_scale(0)
    v = Views()
    v.set_scale(200)
    v.scale_by(50)  # the thesis's SCALE: a percentage of the present scale
    assert v.scale_percent == pytest.approx(100)


@settings(max_examples=50, deadline=None)
@given(st.floats(-180, 180), st.floats(-90, 90))
def test_the_eye_frame_is_right_handed_and_orthonormal(yaw, pitch):
    right, up, back = Camera(yaw=yaw, pitch=pitch).basis()
    np.testing.assert_allclose(np.stack([right, up, back]) @ np.stack([right, up, back]).T, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(up, np.cross(back, right), atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(
    st.sampled_from(["front", "side", "top", "iso"]),
    st.booleans(),
    st.floats(10, 200),
    st.floats(10, 200),
    st.floats(10, 200),
)
def test_a_single_view_is_fitted_on_its_own(view, persp, dx, dy, dz):
    """A view shown alone fills the canvas with the figure (the multi-view's shared scale once
    left a single TOP view of a standing figure ~5 times too small)."""
    rng = np.random.default_rng(4)
    pts = rng.uniform([0, 0, 0], [dx, dy, dz], (100, 3))
    w, h = 400, 300
    views = Views(layout=view, perspective=persp)
    views.frame(pts, w, h)
    px = views.cameras[view].project(pts, (0, 0, w, h))
    assert np.isfinite(px).all()
    assert (px >= -1e-6).all() and (px[:, 0] <= w + 1e-6).all() and (px[:, 1] <= h + 1e-6).all()
    alone = Camera.standard(view, perspective=persp)
    alone.frame(pts, w / h)
    assert views.cameras[view].half_height == pytest.approx(alone.half_height)
    if not persp:  # (a perspective fit leaves room for the depth towards the eye)
        assert (np.ptp(px, axis=0) / [w, h]).max() > 0.7


def test_the_multi_view_shares_one_scale():
    pts = np.random.default_rng(5).uniform([-30, 0, -15], [30, 180, 15], (100, 3))
    views = Views(layout="quad")
    views.frame(pts, 800, 600)
    assert len({c.half_height for c in views.cameras.values()}) == 1
