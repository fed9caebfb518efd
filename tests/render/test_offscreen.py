"""Pixel checks on the off-screen renderer."""

import numpy as np
import pytest

from aohm.kinematics.fk import forward_pose
from aohm.model.pose import Pose
from aohm.render.geometry import FigureGeometry, box_world_vertices, joint_matrices
from aohm.render.offscreen import OffscreenRenderer, framed_views
from aohm.render.scene import Scene
from aohm.render.views import Views

W, H = 320, 240


def bare_scene(skeleton, pose=None):
    """Only the figure: no grid, axes or labels, so every non-background pixel is figure."""
    sc = Scene(skeleton)
    sc.grid = sc.axes = sc.labels = False
    if pose is not None:
        sc.set_pose(pose)
    return sc


def figure_mask(img, scene):
    bg = np.round(np.asarray(scene.theme.background) * 255)
    return np.abs(img.astype(int) - bg).sum(-1) > 24


def extent(mask):
    rows, cols = np.nonzero(mask)
    return rows.min(), rows.max(), cols.min(), cols.max()


def test_quad_view_has_the_figure_in_every_viewport(offscreen, skeleton):
    sc = bare_scene(skeleton)
    views = framed_views(sc, W, H)
    img = offscreen.render(sc, views)
    assert img.shape == (H, W, 3) and img.dtype == np.uint8
    mask = figure_mask(img, sc)
    for name, (x, y, w, h) in views.viewports(W, H):
        cell = mask[y + 2 : y + h - 2, x + 2 : x + w - 2]  # keep off the dividers
        assert cell.sum() > 50, name
    cells = {n: mask[y + 2 : y + h - 2, x + 2 : x + w - 2] for n, (x, y, w, h) in views.viewports(W, H)}
    r0, r1, c0, c1 = extent(cells["front"])
    assert (r1 - r0) > 2 * (c1 - c0)  # FRONT: taller than wide
    r0, r1, c0, c1 = extent(cells["top"])
    assert (r1 - r0) < (c1 - c0)  # TOP: not tall


def test_front_view_of_the_initial_orientation_is_symmetric(gl, skeleton):
    r = OffscreenRenderer(200, 300, ctx=gl)
    sc = bare_scene(skeleton)
    views = framed_views(sc, 200, 300, layout="front")
    mask = figure_mask(r.render(sc, views), sc)
    mirrored = mask[:, ::-1]
    assert (mask ^ mirrored).sum() <= 0.02 * mask.sum()


def test_rotating_a_joint_changes_only_pixels_near_that_limb(gl, skeleton):
    r = OffscreenRenderer(240, 320, ctx=gl)
    pose = Pose.initial(skeleton)
    sc = bare_scene(skeleton, pose)
    views = framed_views(sc, 240, 320, layout="front")
    before = r.render(sc, views)
    bent = pose.copy() if hasattr(pose, "copy") else Pose(pose.root.copy(), pose.angles.copy())
    elbow = skeleton.index["RELBOW"]
    bent.angles[elbow, 0] += 60
    sc.set_pose(bent)
    after = r.render(sc, views)
    changed = np.abs(after.astype(int) - before.astype(int)).sum(-1) > 0
    assert changed.sum() > 30
    # the forearm and hand (RELBOW's and RWRIST's boxes) in either pose, plus a small margin
    geo = FigureGeometry(skeleton)
    limb = np.isin(geo.vertices["joint"], [elbow, skeleton.index["RWRIST"]])
    cam, vp = views.cameras["front"], views.viewports(240, 320)[0][1]
    pts = []
    for p in (pose, bent):
        posed = forward_pose(skeleton, p)
        pts.append(box_world_vertices(geo, joint_matrices(posed))[limb])
        pts.append(posed.positions[[elbow, skeleton.index["RWRIST"]]])
    px = cam.project(np.concatenate(pts), vp)
    rows, cols = np.nonzero(changed)
    m = 5
    assert cols.min() >= px[:, 0].min() - m and cols.max() <= px[:, 0].max() + m
    assert rows.min() >= px[:, 1].min() - m and rows.max() <= px[:, 1].max() + m


def test_perspective_differs_from_parallel(offscreen, skeleton):
    sc = bare_scene(skeleton)
    flat = offscreen.render(sc, framed_views(sc, W, H, layout="iso"))
    deep = offscreen.render(sc, framed_views(sc, W, H, layout="iso", perspective=True))
    assert (flat != deep).any(axis=-1).sum() > 100


def test_scale_200_percent_doubles_the_figure_height(gl, skeleton):
    r = OffscreenRenderer(200, 400, ctx=gl)
    sc = bare_scene(skeleton)
    views = framed_views(sc, 200, 400, layout="front")
    views.cameras["front"].half_height *= 2.5  # leave room to double
    heights = []
    for pct in (100, 200):
        views.set_scale(pct)
        r0, r1, _, _ = extent(figure_mask(r.render(sc, views), sc))
        heights.append(r1 - r0 + 1)
    assert abs(heights[1] - 2 * heights[0]) <= 2


def test_selected_joint_is_highlighted(offscreen, skeleton):
    sc = bare_scene(skeleton)
    views = framed_views(sc, W, H, layout="front")
    plain = offscreen.render(sc, views)
    sc.selected = skeleton.index["LKNEE"]
    lit = offscreen.render(sc, views)
    col, row = views.cameras["front"].project(sc.posed.positions[sc.selected], (0, 0, W, H))
    diff = np.nonzero((plain != lit).any(-1))
    assert len(diff[0]) and np.abs(diff[0] - row).max() <= 8 and np.abs(diff[1] - col).max() <= 8
    assert lit[int(round(row)), int(round(col))] == pytest.approx(np.array(sc.theme.selected[:3]) * 255, abs=40)


def test_overlays_draw_something_of_their_own(offscreen, skeleton, tmp_path):
    from aohm.io.film import load_film
    from aohm import DATA_DIR

    film = load_film(DATA_DIR.parent / "films" / "wave.film")
    sc = bare_scene(film.skeleton)
    sc.set_film(film, 3)
    views = framed_views(sc, W, H, layout="front")
    base = offscreen.render(sc, views)
    for setting in ("onion", "path", "cursor", "grid", "labels"):
        s2 = bare_scene(film.skeleton)
        s2.set_film(film, 3)
        if setting == "onion":
            s2.onion = True
        elif setting == "path":
            s2.path_joint = film.skeleton.index["RWRIST"]
        elif setting == "cursor":
            s2.set_cursor([20, 120, 0], "xy")
        else:
            setattr(s2, setting, True)
        assert (offscreen.render(s2, views) != base).any(), setting


def test_the_same_scene_renders_identically_twice(offscreen, skeleton):
    sc = Scene(skeleton)
    views = framed_views(sc, W, H)
    assert np.array_equal(offscreen.render(sc, views), offscreen.render(sc, views))


def test_light_theme_draws_dark_lines_on_a_light_ground(offscreen, skeleton):
    sc = Scene(skeleton, "light")
    img = offscreen.render(sc, framed_views(sc, W, H))
    assert np.median(img) > 200 and img.min() < 80


def test_the_swivel_circle_shows_feasible_and_blocked_arcs_in_their_colours(offscreen, skeleton):
    from aohm.kinematics import reach

    pose = Pose.initial(skeleton)
    sc = bare_scene(skeleton, pose)
    sh = sc.posed.positions[skeleton.index["RSHOULDER"]]
    circle = reach.swivel_circle(skeleton, pose, "RWRIST", sh + [-10.0, -25.0, 25.0])
    assert circle.feasible and circle.blocked
    sc.swivel = circle
    views = framed_views(sc, W, H, layout="front")
    img = offscreen.render(sc, views).astype(int)

    def has(colour):
        return (np.abs(img - np.array(colour[:3]) * 255).sum(-1) < 40).sum()

    assert has(sc.theme.feasible) > 5 and has(sc.theme.blocked) > 5


def test_a_figure_of_one_bare_joint_still_draws(offscreen):
    from aohm.io.figure import build_skeleton

    sk = build_skeleton(
        "AOHM-FIGURE 1\njoint ROOT parent -\n    at 0 50 0\n    motion twist\n    pole 0 1 0\n    zero 0 0 1\n"
    )
    sc = bare_scene(sk)
    img = offscreen.render(sc, framed_views(sc, W, H, layout="front"))
    assert figure_mask(img, sc).sum() > 5  # the joint's dot


def test_an_arbitrary_tree_renders(offscreen, arm_skeleton):
    sc = bare_scene(arm_skeleton)
    views = framed_views(sc, W, H)
    mask = figure_mask(offscreen.render(sc, views), sc)
    for name, (x, y, w, h) in views.viewports(W, H):
        assert mask[y + 2 : y + h - 2, x + 2 : x + w - 2].sum() > 20, name


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@settings(max_examples=12, deadline=None)
@given(yaw=st.floats(-180, 180), pitch=st.floats(-80, 80), perspective=st.booleans(), scale=st.floats(0.6, 1.5))
def test_joints_are_drawn_where_the_camera_projects_them(offscreen, skeleton, yaw, pitch, perspective, scale):
    """The GPU's matrices agree with the numpy camera used for picking: every joint's dot is
    centred on its projected pixel (an independent, CPU-side computation)."""
    sc = bare_scene(skeleton)
    views = Views(layout="iso", perspective=perspective)
    cam = views.cameras["iso"]
    cam.yaw, cam.pitch = yaw, pitch
    views.frame(sc.bounds_points(), W, H)
    views.set_scale(scale * 100)
    img = offscreen.render(sc, views).astype(int)
    px = cam.project(sc.posed.positions, (0, 0, W, H))
    joint = np.array(sc.theme.joint[:3]) * 255
    inside = (px[:, 0] > 3) & (px[:, 0] < W - 4) & (px[:, 1] > 3) & (px[:, 1] < H - 4)
    assert inside.sum() >= 5
    for c, r in px[inside]:
        patch = img[int(r) - 1 : int(r) + 2, int(c) - 1 : int(c) + 2]
        assert (np.abs(patch - joint).sum(-1) < 60).any()


@pytest.fixture
def made(gl, monkeypatch):
    """Every GL object made on the shared context while the test runs."""
    objects = []
    for name in ("buffer", "vertex_array", "program", "texture", "renderbuffer", "framebuffer"):
        make = getattr(gl, name)

        def tracked(*a, _make=make, **k):
            obj = _make(*a, **k)
            objects.append(obj)
            return obj

        monkeypatch.setattr(gl, name, tracked, raising=False)
    return objects


def _alive(objects):
    from moderngl import InvalidObject

    return [o for o in objects if not isinstance(o.mglo, InvalidObject)]


def _busy_scene(skeleton, frames=400):
    """A long film with onion skin and a motion path, so the line and point streams grow."""
    from aohm.model.film import Film

    film = Film.single(skeleton)
    for k in range(frames - 1):
        pose = Pose.initial(skeleton)
        pose.root = pose.root + [k * 1.0, 0, 0]
        film.save_frame(pose)
    sc = Scene(skeleton)
    sc.set_film(film, 5)
    sc.onion = True
    sc.path_joint = 0
    return sc


def test_release_frees_every_gl_object_the_renderer_made(gl, skeleton, made):
    r = OffscreenRenderer(64, 48, ctx=gl)
    sc = _busy_scene(skeleton)
    views = framed_views(sc, 64, 48)
    for n in (5, 200, 399):
        sc.set_frame(n)
        r.render(sc, views)
    # a vertex array rebuilt for a grown stream releases the one it replaces
    vaos = [o for o in made if type(o).__name__ == "VertexArray"]
    assert len(_alive(vaos)) == 8 < len(vaos)  # seven streams and figures, and the solid boxes
    r.release()
    assert _alive(made) == []


def test_export_releases_the_renderer_it_made(gl, skeleton, made, tmp_path):
    from aohm.render.offscreen import export

    sc = _busy_scene(skeleton, frames=3)
    assert export(sc.film, tmp_path / "one.png", 64, 48) == 1
    assert made and _alive(made) == []
    # a renderer handed in stays the caller's
    r = OffscreenRenderer(64, 48, ctx=gl)
    export(sc.film, tmp_path / "two.png", 64, 48, renderer=r)
    assert _alive(made)
    r.release()
    assert _alive(made) == []
