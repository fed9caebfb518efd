"""The cached background: redrawing only the views whose camera changed gives, pixel for
pixel, the picture a fresh renderer draws from scratch."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.render.offscreen import OffscreenRenderer, framed_views
from aohm.render.scene import Scene
from aohm.render.theme import THEMES

W, H = 240, 180

# what an animator does between two pictures
STEPS = st.sampled_from(["orbit iso", "pan front", "zoom top", "scale", "perspective", "theme",
                         "layout", "labels", "grid", "walk", "still", "caption"])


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
        pose = scene.pose
        pose.root = pose.root + np.array([130.0, 0.0, 0.0])
        scene.set_pose(pose)
    elif step == "caption":
        scene.caption = None if scene.caption else "frame 3 / 9 key"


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
    kept.render(scene, views)           # a still camera redraws none of the background
    scene.set_pose(scene.pose)          # nor does posing the figure
    kept.render(scene, views)
    assert redrawn == [["iso"]]
    views.set_scale(150)                # SCALE applies to every view
    kept.render(scene, views)
    assert redrawn[-1] == ["front", "iso", "side", "top"]
