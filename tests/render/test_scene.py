"""The scene's film cache: stepping reuses the film's forward kinematics, edits drop it."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.kinematics.fk import forward
from aohm.model.film import Film
from aohm.model.pose import Pose
from aohm.render.geometry import joint_matrices
from aohm.render.scene import Scene, film_token


def walking_film(skeleton, frames=40, step=5.0):
    """A figure whose root walks along +Z, ``step`` cm a frame, bending the right elbow."""
    pose = Pose.initial(skeleton)
    roots = np.repeat(pose.root[None], frames, axis=0).astype(float)
    roots[:, 2] += step * np.arange(frames)
    angles = np.repeat(pose.angles[None], frames, axis=0).astype(float)
    e = skeleton.index["RELBOW"]
    angles[:, e, 0] = np.linspace(skeleton.rest_state[e, 0], skeleton.rest_state[e, 0] + 60, frames)
    return Film(skeleton, roots, angles, np.ones(frames, bool))


def test_stepping_keeps_the_film_kinematics(skeleton):
    film = walking_film(skeleton)
    sc = Scene(skeleton)
    sc.set_film(film, 1)
    cached = sc.film_posed
    for n in (2, 17, 40, 3):
        sc.set_current(n)
        assert sc.film_posed is cached
        ref = forward(skeleton, film.roots[n - 1], film.angles[n - 1])
        np.testing.assert_allclose(sc.posed.positions, ref.positions, atol=1e-9)
    sc.set_film(film, 5)  # the editor's call on a frame change: the same film, unchanged
    assert sc.film_posed is cached


def test_an_edit_in_place_drops_the_cache(skeleton):
    film = walking_film(skeleton)
    sc = Scene(skeleton)
    sc.set_film(film, 1)
    old = sc.film_posed
    moved = film.load_frame(10)
    moved.root = moved.root + np.array([0.0, 0.0, 500.0])
    film.save_frame(moved, 10)  # the session saves a pose into the same arrays
    sc.set_current(10)
    assert sc.film_posed is not old
    assert sc.posed.positions[0, 2] == pytest.approx(film.roots[9, 2])
    assert sc.film_posed.positions[9, 0, 2] == pytest.approx(film.roots[9, 2])


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 39), st.integers(0, 2), st.floats(-5, 5).filter(lambda x: abs(x) > 1e-3))
def test_any_single_value_changed_changes_the_token(skeleton, frame, joint_dof, delta):
    film = walking_film(skeleton)
    before = film_token(film)
    film.angles[frame, 3, joint_dof] += delta
    assert film_token(film) != before


def test_swapping_two_frames_changes_the_token(skeleton):
    film = walking_film(skeleton)
    before = film_token(film)
    film.roots[[3, 7]] = film.roots[[7, 3]]
    assert film_token(film) != before


def test_onion_without_the_cache_poses_only_its_frames(skeleton):
    film = walking_film(skeleton)
    sc = Scene(skeleton)
    sc.set_film(film, 20)
    sc.onion, sc.onion_before, sc.onion_after = True, 2, 3
    mats, cols = sc.figure_instances()
    assert sc._film_posed is None  # the whole film was never posed
    assert len(mats) == 2 + 3 + 1 and len(cols) == len(mats)
    idx = np.array([17, 18, 20, 21, 22])  # 0-based frames around frame 20
    ref = joint_matrices(forward(skeleton, film.roots[idx], film.angles[idx]))
    np.testing.assert_allclose(mats[:-1], ref, atol=1e-5)
    # and the same with the cache in place
    _ = sc.film_posed
    np.testing.assert_allclose(sc.figure_instances()[0], mats, atol=1e-5)


def test_framing_the_pose_or_the_whole_film(skeleton):
    film = walking_film(skeleton, frames=60, step=10.0)  # a 6 m walk
    sc = Scene(skeleton)
    sc.set_film(film, 30)
    pose_pts = sc.bounds_points(whole_film=False)
    film_pts = sc.bounds_points(whole_film=True)
    z = film.roots[29, 2]
    assert np.ptp(pose_pts[:, 2]) < 100 and abs(np.median(pose_pts[:, 2]) - z) < 50
    assert film_pts[:, 2].min() <= film.roots[0, 2] + 1 and film_pts[:, 2].max() >= film.roots[-1, 2] - 1


def test_a_film_without_frames_shows_the_pose(skeleton):
    sc = Scene(skeleton)
    empty = Film(skeleton)
    assert film_token(empty) == film_token(empty)
    sc.set_film(empty, 1)
    assert sc.film is None and sc.posed is not None
    sc.set_current(1)


def test_a_film_shown_by_revision_is_not_read_again_until_the_revision_changes(skeleton, monkeypatch):
    import aohm.render.scene as scene_module
    from aohm.model.film import Film
    from aohm.render.scene import Scene

    film = Film.single(skeleton)
    for _ in range(4):
        film.save_frame(film.load_frame(1))
    sc = Scene(skeleton)
    sc.set_film(film, 1, revision=7)
    cached = sc.film_posed

    def no_checksum(film):
        raise AssertionError("the film was read")

    monkeypatch.setattr(scene_module, "film_token", no_checksum)
    for n in (2, 3, 5):
        sc.set_film(film, n, revision=7)
        sc.set_current(n)
        assert sc.current == n and sc.film_posed is cached
    sc.set_film(film, 2, revision=8)  # an edit: a new revision drops the cache
    assert sc.film_posed is not cached


def test_onion_ghosts_are_tinted_before_and_after_and_fade_with_distance():
    from aohm.io.figure import default_skeleton
    from aohm.model.film import Film
    from aohm.render.scene import Scene
    from aohm.render.theme import DARK

    sk = default_skeleton()
    film = Film(sk, np.zeros((9, 3)), np.zeros((9, len(sk), 3)), np.ones(9, bool))
    scene = Scene(sk)
    scene.set_film(film, 5)
    scene.onion = True
    _mats, cols = scene.figure_instances()
    ghosts = cols[:-1]  # the current pose is last, in the figure colour
    assert np.allclose(cols[-1], DARK.figure)
    before, after = ghosts[:3], ghosts[3:]  # frames 2, 3, 4 then 6, 7, 8
    assert np.allclose(before[:, :3], DARK.onion_before[:3]) and np.allclose(after[:, :3], DARK.onion_after[:3])
    assert before[0, 3] < before[1, 3] < before[2, 3]  # nearer is stronger
    assert after[0, 3] > after[1, 3] > after[2, 3]
    film.keys[5] = False  # an inbetween's ghost is paler
    scene.set_film(film.copy(), 5)
    _m, cols = scene.figure_instances()
    assert not np.allclose(cols[3, :3], DARK.onion_after[:3])


def test_a_frame_pose_equal_to_the_film_is_read_from_the_cache_and_an_edited_one_is_posed(skeleton, monkeypatch):
    import aohm.render.scene as scene_module
    from aohm.kinematics.fk import forward_pose

    film = walking_film(skeleton)
    sc = Scene(skeleton)
    sc.set_film(film, 1, revision=1)
    _ = sc.film_posed
    posed_again = []
    real = scene_module.forward_pose
    monkeypatch.setattr(scene_module, "forward_pose", lambda *a: posed_again.append(1) or real(*a))
    for n in (5, 6, 30):
        pose = film.load_frame(n)
        sc.set_film(film, n, revision=1, pose=pose)
        assert sc.pose is pose and posed_again == []
        assert np.allclose(sc.posed.positions, forward_pose(skeleton, pose).positions, atol=1e-9)
    edited = film.load_frame(7)
    edited.angles[skeleton.index["LKNEE"], 0] += 30.0
    sc.set_film(film, 7, revision=1, pose=edited)
    assert posed_again == [1]
    assert np.allclose(sc.posed.positions, forward_pose(skeleton, edited).positions)
