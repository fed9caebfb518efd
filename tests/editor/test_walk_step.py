"""WALK's edit is the editor's: where its frames go (a new film, after the last frame, at the
current frame) and the pose it starts from are decided by ``walk_step``, not by the window;
and the one merge of a gesture's steps behind both undo stacks."""

from __future__ import annotations

import numpy as np
import pytest

from aohm.editor import commands as C
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.io.film import load_film
from aohm.model.pose import Pose
from aohm.motion.walk import walk


@pytest.fixture
def wave():
    from aohm import DATA_DIR

    path = DATA_DIR.parent / "films" / "wave.film"
    return Session(load_film(path), path=path)


def test_a_walk_appended_starts_from_the_last_frame_and_does_not_repeat_it(wave):
    before = wave.film.copy()
    last = before.load_frame(len(before))
    cmd = C.History().push(C.walk_step(wave, "append", steps=2))
    assert isinstance(cmd, C.PlaceFilm)
    n = len(before)
    assert np.array_equal(wave.film.angles[:n], before.angles)
    # the walk planned from the last frame, less its first frame (the pose it starts from)
    plan = walk(wave.skeleton, steps=2, fps=before.fps, start_pose=last, figure=before.figure)
    assert len(wave.film) == n + len(plan) - 1
    np.testing.assert_allclose(wave.film.angles[n:][plan.keys[1:]], plan.angles[1:][plan.keys[1:]], atol=1e-9)


def test_a_walk_inserted_starts_from_the_frame_on_show(wave):
    wave.go_to(3)
    before = wave.film.copy()
    h = C.History()
    h.push(C.walk_step(wave, "insert", steps=2))
    assert wave.current == 4
    assert np.array_equal(wave.film.angles[:3], before.angles[:3])
    assert np.array_equal(wave.film.angles[-2:], before.angles[-2:])
    h.undo()
    assert np.array_equal(wave.film.angles, before.angles)


def test_a_new_walk_replaces_the_film_and_a_bad_place_is_refused(wave):
    assert isinstance(C.walk_step(wave, "new", steps=2), C.Walk)
    with pytest.raises(AohmError, match="new film"):
        C.walk_step(wave, "sideways", steps=2)


def test_a_gesture_back_where_it_began_merges_to_nothing(wave):
    g = C.new_gesture("drag")
    j = wave.skeleton.index["RELBOW"]
    start = float(wave.pose.angles[j, 0])
    first = C.RotateJoint(wave, j, 0, start + 10.0, gesture=g)
    first.do()
    back = C.RotateJoint(wave, j, 0, start, gesture=g)
    back.do()
    assert C.merge_steps(first, back) is False  # merged, and undone: nothing to keep
    assert wave.pose == Pose(wave.pose.root, wave.pose.angles) and float(wave.pose.angles[j, 0]) == start
    other = C.RotateJoint(wave, j, 0, start + 5.0, gesture=C.new_gesture("drag"))
    other.do()
    assert C.merge_steps(first, other) is None  # another gesture: a step of its own
