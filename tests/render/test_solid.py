"""The shaded solid mode and X-ray: the boxes' faces cover what the
wire-frame leaves open, lit (not one flat colour), and X-ray lets the background through."""

import numpy as np
import pytest

from aohm.render.geometry import FigureGeometry, box_world_vertices, joint_matrices, solid_triangles


def test_every_box_gets_six_faces_of_its_own_end_corners(skeleton):
    from aohm.kinematics.fk import forward_pose
    from aohm.model.pose import Pose

    geo = FigureGeometry(skeleton)
    tris = solid_triangles(geo).reshape(-1, 3)
    assert len(tris) == 12 * len(geo.drawn_joints)
    world = box_world_vertices(geo, joint_matrices(forward_pose(skeleton, Pose.initial(skeleton))))
    per_box = len(geo.vertices) // len(geo.drawn_joints)
    box = tris // per_box
    assert (box[:, 0] == box[:, 1]).all() and (box[:, 1] == box[:, 2]).all()  # no face spans two boxes
    u = geo.vertices["u"][tris]
    assert np.isin(u, (0.0, 1.0)).all()  # end rectangles only
    # no degenerate triangle: each has area
    a, b, c = world[tris[:, 0]], world[tris[:, 1]], world[tris[:, 2]]
    assert (np.linalg.norm(np.cross(b - a, c - a), axis=1) > 1e-6).all()


@pytest.fixture
def pictures(gl, skeleton):
    from aohm.model.film import Film
    from aohm.render.offscreen import OffscreenRenderer, framed_views
    from aohm.render.scene import Scene

    film = Film.single(skeleton)
    r = OffscreenRenderer(320, 480)
    scene = Scene(skeleton)
    scene.set_film(film, 1)
    scene.markers = False
    views = framed_views(scene, 320, 480, layout="front")
    out = {}
    for mode in ("wire", "solid", "xray"):
        scene.solid = mode != "wire"
        scene.xray = mode == "xray"
        out[mode] = r.render(scene, views).astype(int)
    r.release()
    return out, scene.theme


def test_solid_fills_the_boxes_with_lit_shades_and_xray_shows_through(pictures):
    out, theme = pictures
    bg = np.round(np.asarray(theme.background) * 255)
    is_bg = lambda img: np.abs(img - bg).sum(-1) < 12  # noqa: E731
    wire_cover, solid_cover = (~is_bg(out["wire"])).mean(), (~is_bg(out["solid"])).mean()
    assert solid_cover > 1.5 * wire_cover  # the faces cover what the edges left open
    body = ~is_bg(out["solid"])
    shades = np.unique(out["solid"][body].sum(-1) // 24)
    assert len(shades) >= 3  # lit: faces in several shades
    # X-ray: where the solid is opaque the see-through boxes are nearer the background
    inside = body & is_bg(out["wire"])
    d_solid = np.abs(out["solid"][inside] - bg).sum(-1).mean()
    d_xray = np.abs(out["xray"][inside] - bg).sum(-1).mean()
    assert 0 < d_xray < 0.7 * d_solid
