"""The camera keeps the film in view: the whole film framed after open,
WALK, undo and redo keep the camera unless the figure is out of sight; 'follow the body' keeps the root where it is on screen."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")


ROOT = Path(__file__).resolve().parents[2]
WALK = ROOT / "films" / "walk.film"


@pytest.fixture
def window(open_window):
    return open_window(size=(1400, 900))


def every_joint_in_every_view(window) -> bool:
    c = window.canvas
    w, h = c._device_size()
    film = window.session.film
    from aohm.kinematics.fk import forward

    pts = forward(film.skeleton, film.roots, film.angles).positions.reshape(-1, 3)
    for name, vp in c.views.viewports(w, h):
        px = c.views.cameras[name].project(pts, vp)
        x, y = px[:, 0], px[:, 1]
        if not ((x >= vp[0]) & (x <= vp[0] + vp[2]) & (y >= vp[1]) & (y <= vp[1] + vp[3])).all():
            return False
    return True


def test_opening_a_walk_frames_the_whole_film(window):
    assert window.open_path(WALK)
    assert every_joint_in_every_view(window)


def test_undo_of_a_film_edit_keeps_the_camera_while_the_figure_is_in_view(window):
    """Undo framed the whole film again after every film edit, so all four views
    jumped; the camera now stays while the figure on show is in view."""
    assert window.open_path(WALK)
    window.undo_stack.clear()
    s = window.session
    window.film_operations.place_walk("append", steps=4)  # the film doubles its path
    assert every_joint_in_every_view(window)
    centre = lambda: np.array(window.canvas.views.cameras["top"].target)  # noqa: E731
    longer = centre()
    window.actions["undo"].trigger()
    assert np.allclose(centre(), longer)  # the camera did not jump
    assert every_joint_in_every_view(window)  # and the shorter film is still in view
    window.actions["redo"].trigger()
    assert np.allclose(centre(), longer)
    assert len(s.film) > 61


def test_undo_back_to_a_film_out_of_every_view_frames_it(window):
    from aohm.editor import commands as C

    assert window.open_path(WALK)
    window.undo_stack.clear()
    s = window.session
    far = s.film.copy()
    far.roots[:] += np.array([5000.0, 0.0, 5000.0])
    window.push(lambda: C.ReplaceFilm(s, far, "far film"))
    window.canvas.frame_film()  # the views on the far film
    window.actions["undo"].trigger()  # the walk at the origin is out of sight
    assert every_joint_in_every_view(window)


def test_follow_the_body_keeps_the_root_where_it_is_on_screen(window):
    assert window.open_path(WALK)
    c = window.canvas
    window.actions["follow"].trigger()
    assert c.following
    w, h = c._device_size()
    vp = dict(c.views.viewports(w, h))["side"]

    def root_px():
        c.repaint()  # the canvas follows when it paints
        return c.views.cameras["side"].project(c.scene.posed.positions[:1], vp)[0, :2]

    window.session.go_to(1)
    first = root_px()
    window.session.go_to(len(window.session.film))
    last = root_px()
    assert np.allclose(first, last, atol=1.0)
    window.actions["follow"].trigger()
    assert not c.following
