"""Partial redraws (aohm.render.damage): redrawing only where something moved gives, pixel for
pixel, the picture of a full redraw by a fresh renderer, and posing one arm redraws a small
part of the canvas, not all of it."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_background import small_film  # tests/render is on the path (rootdir conftest)

from aohm.render.offscreen import OffscreenRenderer, framed_views
from aohm.render.renderer import FigureRenderer
from aohm.render.scene import Scene

W, H = 240, 180

# what an animator does between two pictures (tests/render/test_background.py has the camera ones)
STEPS = st.sampled_from(
    [
        "arm",
        "leg",
        "step",
        "select",
        "swivel",
        "no swivel",
        "cursor",
        "no cursor",
        "markers",
        "solid",
        "xray",
        "path",
        "envelope",
        "orbit iso",
        "onion",
        "still",
        "nan",
        "perspective",
    ]
)


def apply(step, scene, views, skeleton):
    from aohm.kinematics.reach import swivel_circle

    def posed(joint, by):
        pose = scene.pose or scene.film.load_frame(scene.current)
        pose = pose.copy()
        pose.angles[skeleton.index[joint], 0] += by
        scene.set_pose(pose)

    if step == "arm":
        posed("RELBOW", 17.0)
    elif step == "leg":
        posed("LKNEE", 11.0)
    elif step == "step":
        scene.set_current(scene.current % len(scene.film) + 1)
    elif step == "select":
        scene.selected = (scene.selected or 0) % 6 + 1
    elif step == "swivel":
        pose = scene.pose or scene.film.load_frame(scene.current)
        wrist = scene.posed.positions[skeleton.index["RWRIST"]]
        scene.swivel = swivel_circle(skeleton, pose, "RWRIST", wrist + [3.0, 4.0, 0.0])
    elif step == "no swivel":
        scene.swivel = None
    elif step == "cursor":
        c = scene.cursor if scene.cursor is not None else scene.posed.positions[0]
        scene.set_cursor(c + [9.0, -4.0, 2.0], "yz")
    elif step == "no cursor":
        scene.cursor = None
    elif step == "markers":
        scene.markers = not scene.markers
    elif step == "solid":
        scene.solid = not scene.solid
    elif step == "xray":
        scene.xray = not scene.xray
    elif step == "path":
        scene.path_joint = None if scene.path_joint is not None else skeleton.index["RWRIST"]
    elif step == "envelope":
        scene.envelopes = set() if scene.envelopes else {"RWRIST"}
    elif step == "orbit iso":
        views.cameras["iso"].orbit(9.0, 2.0)
    elif step == "onion":
        scene.onion = not scene.onion
    elif step == "nan":  # a broken pose must not leave a stale picture behind
        pose = scene.film.load_frame(scene.current)
        pose.angles[skeleton.index["RSHOULDER"], 0] = np.nan
        scene.set_pose(pose)
    elif step == "perspective":
        views.set_perspective(not views.perspective)


class Canvas:
    """A renderer drawing partially into a framebuffer it keeps, as the editor's canvas does."""

    def __init__(self, gl):
        self.gl = gl
        with gl:
            self.colour = gl.renderbuffer((W, H), 4)
            self.depth = gl.depth_renderbuffer((W, H))
            self.fbo = gl.framebuffer(color_attachments=[self.colour], depth_attachment=self.depth)
            self.renderer = FigureRenderer(gl)

    def draw(self, scene, views):
        with self.gl:
            rects = self.renderer.draw(scene, views, W, H, self.fbo, partial=True)
            raw = self.fbo.read(components=3, alignment=1)
        return np.frombuffer(raw, np.uint8).reshape(H, W, 3)[::-1].copy(), rects

    def release(self):
        with self.gl:
            self.renderer.release()
            for obj in (self.fbo, self.colour, self.depth):
                obj.release()


@pytest.fixture(scope="module")
def canvas(gl):
    c = Canvas(gl)
    yield c
    c.release()


def fresh_picture(gl, scene, views):
    fresh = OffscreenRenderer(W, H, ctx=gl)
    try:
        return fresh.render(scene, views)
    finally:
        fresh.release()


@settings(max_examples=40, deadline=None)
@given(st.lists(STEPS, min_size=1, max_size=8))
def test_a_partial_redraw_matches_a_full_redraw(canvas, gl, skeleton, steps):
    scene = Scene(skeleton)
    scene.set_film(small_film(skeleton), 4)
    scene.selected = 3
    views = framed_views(scene, W, H)
    canvas.draw(scene, views)
    for step in steps:
        apply(step, scene, views, skeleton)
        picture, _ = canvas.draw(scene, views)
        assert np.array_equal(picture, fresh_picture(gl, scene, views)), step


def area(rects):
    return sum(w * h for _, _, w, h in rects)


def test_bending_an_elbow_redraws_a_small_part_round_the_arm(canvas, skeleton):
    scene = Scene(skeleton)
    views = framed_views(scene, W, H)
    canvas.draw(scene, views)
    canvas.draw(scene, views)
    pose = scene.pose.copy()
    pose.angles[skeleton.index["RELBOW"], 0] += 20.0
    scene.set_pose(pose)
    _, rects = canvas.draw(scene, views)
    assert rects is not None and len(rects) == 4  # the arm moved in each view
    assert 0 < area(rects) < 0.25 * W * H
    # the rectangles hold the forearm's old and new places: the wrist is inside one of them
    wrist = scene.posed.positions[skeleton.index["RWRIST"]]
    front = dict(views.viewports(W, H))["front"]
    x, y = views.cameras["front"].project(wrist[None], front)[0]
    gl_y = H - y
    assert any(rx <= x <= rx + rw and ry <= gl_y <= ry + rh for rx, ry, rw, rh in rects)


def test_nothing_moved_redraws_nothing_and_a_camera_move_redraws_all(canvas, skeleton):
    scene = Scene(skeleton)
    views = framed_views(scene, W, H)
    canvas.draw(scene, views)
    assert canvas.draw(scene, views)[1] == []
    views.cameras["front"].pan(4.0, 0.0, H / 2)
    assert canvas.draw(scene, views)[1] is None


def test_without_partial_the_whole_picture_is_drawn(gl, skeleton):
    scene = Scene(skeleton)
    views = framed_views(scene, W, H)
    r = OffscreenRenderer(W, H, ctx=gl)
    try:
        with gl:
            assert r.renderer.draw(scene, views, W, H, r.fbo) is None
            assert r.renderer.draw(scene, views, W, H, r.fbo) is None
    finally:
        r.release()


def test_a_step_with_onion_skin_redraws_round_the_ghosts_only(canvas, gl, skeleton):
    scene = Scene(skeleton)
    scene.set_film(small_film(skeleton), 4)
    scene.onion = True
    views = framed_views(scene, W, H)
    views.set_layout("side")
    canvas.draw(scene, views)
    scene.set_current(5)
    picture, rects = canvas.draw(scene, views)
    assert rects is not None and 0 < area(rects) < 0.6 * W * H
    assert np.array_equal(picture, fresh_picture(gl, scene, views))
