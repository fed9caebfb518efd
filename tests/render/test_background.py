"""The cached background and onion-skin layer: redrawing only the views whose camera changed,
and the ghosts only when they change, gives, pixel for pixel, the picture a fresh renderer
draws from scratch."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.render.offscreen import OffscreenRenderer, framed_views
from aohm.render.scene import Scene
from aohm.render.theme import THEMES

W, H = 240, 180

# what an animator does between two pictures
STEPS = st.sampled_from(
    [
        "orbit iso",
        "pan front",
        "zoom top",
        "scale",
        "perspective",
        "theme",
        "layout",
        "labels",
        "grid",
        "walk",
        "still",
        "caption",
        "onion",
        "step",
        "pose",
        "edit",
    ]
)


def small_film(skeleton, frames=9):
    from aohm.model.film import Film
    from aohm.model.pose import Pose

    pose = Pose.initial(skeleton)
    roots = np.repeat(pose.root[None], frames, axis=0).astype(float)
    roots[:, 2] += 8.0 * np.arange(frames)
    angles = np.repeat(pose.angles[None], frames, axis=0).astype(float)
    e = skeleton.index["RELBOW"]
    angles[:, e, 0] += np.linspace(0, 70, frames)
    return Film(skeleton, roots, angles, np.arange(frames) % 4 == 0)


def apply(step, scene, views):
    if step == "orbit iso":
        views.cameras["iso"].orbit(7.0, -3.0)
    elif step == "pan front":
        views.cameras["front"].pan(5.0, 2.0, H / 2)
    elif step == "zoom top":
        views.cameras["top"].zoom(1.3)
    elif step == "scale":
        views.set_scale(views.scale_percent * 1.5 if views.scale_percent < 300 else 100)
    elif step == "perspective":
        views.set_perspective(not views.perspective)
    elif step == "theme":
        scene.theme = THEMES["light"] if scene.theme is THEMES["dark"] else THEMES["dark"]
    elif step == "layout":
        views.set_layout("iso" if views.layout == "quad" else "quad")
    elif step == "labels":
        scene.labels = not scene.labels
    elif step == "grid":
        scene.grid = not scene.grid
    elif step == "walk":  # the figure moves more than a metre: the grid follows it
        pose = scene.pose or scene.film.load_frame(scene.current)
        pose.root = pose.root + np.array([130.0, 0.0, 0.0])
        scene.set_pose(pose)
    elif step == "caption":
        scene.caption = None if scene.caption else "frame 3 / 9 key"
    elif step == "onion":
        scene.onion = not scene.onion
    elif step == "step":
        scene.set_current(scene.current % len(scene.film) + 1)
    elif step == "pose":  # dragging a joint: only the shown pose changes, not the film
        pose = scene.film.load_frame(scene.current)
        pose.angles[scene.skeleton.index["LELBOW"], 0] += 25.0
        scene.set_pose(pose)
    elif step == "edit":  # a frame next to the current one is changed in place
        n = scene.current % len(scene.film) + 1
        pose = scene.film.load_frame(n)
        pose.root = pose.root + np.array([0.0, 6.0, 0.0])
        scene.film.save_frame(pose, n)
        scene.set_current(scene.current)


@pytest.fixture(scope="module")
def pair(gl):
    """One renderer that keeps its background across pictures, one used fresh each time."""
    kept = OffscreenRenderer(W, H, ctx=gl)
    return kept, gl


@settings(max_examples=30, deadline=None)
@given(st.lists(STEPS, min_size=1, max_size=6))
def test_redrawing_only_changed_views_matches_a_full_redraw(pair, skeleton, steps):
    kept, gl = pair
    scene = Scene(skeleton)
    scene.set_film(small_film(skeleton), 4)
    scene.onion = True
    scene.selected = 3
    views = framed_views(scene, W, H)
    kept.render(scene, views)
    for step in steps:
        apply(step, scene, views)
        picture = kept.render(scene, views)
        fresh = OffscreenRenderer(W, H, ctx=gl)
        try:
            reference = fresh.render(scene, views)
        finally:
            fresh.release()
        assert np.array_equal(picture, reference), step


def test_orbiting_redraws_only_the_isometric_quarter(pair, skeleton, monkeypatch):
    kept, _ = pair
    scene = Scene(skeleton)
    views = framed_views(scene, W, H)
    kept.render(scene, views)
    r = kept.renderer
    redrawn = []
    full = r._draw_background

    def spy(scene, views, dirty, *rest):
        redrawn.append(sorted(d[0] for d in dirty))
        return full(scene, views, dirty, *rest)

    monkeypatch.setattr(r, "_draw_background", spy)
    views.cameras["iso"].orbit(10.0, 0.0)
    kept.render(scene, views)
    assert redrawn == [["iso"]]
    kept.render(scene, views)  # a still camera redraws none of the background
    scene.set_pose(scene.pose)  # nor does posing the figure
    kept.render(scene, views)
    assert redrawn == [["iso"]]
    views.set_scale(150)  # SCALE applies to every view
    kept.render(scene, views)
    assert redrawn[-1] == ["front", "iso", "side", "top"]


def test_posing_keeps_the_onion_skin_drawn(pair, skeleton, monkeypatch):
    kept, _ = pair
    scene = Scene(skeleton)
    scene.set_film(small_film(skeleton), 4)
    scene.onion = True
    views = framed_views(scene, W, H)
    kept.render(scene, views)
    r = kept.renderer
    ghosts = []
    monkeypatch.setattr(r._figure_vao, "render", lambda *a, **k: ghosts.append(k.get("instances")))
    pose = scene.film.load_frame(4)
    pose.angles[skeleton.index["RELBOW"], 0] += 30.0
    scene.set_pose(pose)
    kept.render(scene, views)
    assert ghosts == []  # the pose moved, the ghosts did not
    scene.set_current(5)
    kept.render(scene, views)
    assert ghosts == [6] * 4  # a step redraws the 3 + 3 ghosts in each view


def test_another_figure_gets_its_own_ghosts(pair, skeleton, arm_skeleton):
    from aohm.model.film import Film
    from aohm.model.pose import Pose

    kept, gl = pair
    for sk in (skeleton, arm_skeleton):
        pose = Pose.initial(sk)
        film = Film(
            sk,
            pose.root[None] + np.arange(7)[:, None] * [5.0, 0.0, 0.0],
            np.repeat(pose.angles[None], 7, axis=0),
            np.ones(7, bool),
        )
        scene = Scene(sk)
        scene.set_film(film, 4)
        scene.onion = True
        views = framed_views(scene, W, H)
        picture = kept.render(scene, views)
        fresh = OffscreenRenderer(W, H, ctx=gl)
        try:
            assert np.array_equal(picture, fresh.render(scene, views))
        finally:
            fresh.release()
