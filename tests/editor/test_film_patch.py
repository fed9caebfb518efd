"""A film edit's undo step keeps the frames it changed, not the film (aohm/editor/film_patch.py)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm import DATA_DIR
from aohm.editor.commands import CopyFrame, DeleteFrames, History, InsertFrame, PoseEdit, SaveFrame, SetKey
from aohm.editor.film_patch import FilmPatch
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.io.figure import build_skeleton, default_skeleton
from aohm.model.film import Film
from aohm.model.pose import Pose

SK = default_skeleton()


def film_of(rows: np.ndarray, keys=None) -> Film:
    """A film whose frame i holds the value rows[i] in every number (distinct values, distinct frames)."""
    n = len(rows)
    angles = np.broadcast_to(SK.rest_state, (n, len(SK), 3)) + rows[:, None, None]
    return Film(SK, np.column_stack([rows, rows, rows]), angles, keys)


def same(a: Film, b: Film) -> bool:
    """Equal to the bit, frame by frame."""
    return (
        len(a) == len(b)
        and a.roots.tobytes() == b.roots.tobytes()
        and a.angles.tobytes() == b.angles.tobytes()
        and a.keys.tobytes() == b.keys.tobytes()
        and a.fps == b.fps
        and a.skeleton is b.skeleton
    )


def differing_run(a: Film, b: Film) -> tuple[int, int, int]:
    """(start, frames of a, frames of b) between the longest equal head and tail, by a plain loop."""

    def eq(i, j):
        return (
            a.roots[i].tobytes() == b.roots[j].tobytes()
            and a.angles[i].tobytes() == b.angles[j].tobytes()
            and a.keys[i] == b.keys[j]
        )

    head = 0
    while head < min(len(a), len(b)) and eq(head, head):
        head += 1
    tail = 0
    while tail < min(len(a), len(b)) - head and eq(len(a) - 1 - tail, len(b) - 1 - tail):
        tail += 1
    return head, len(a) - head - tail, len(b) - head - tail


values = st.integers(0, 5).map(float)  # few values: equal frames are common
rows = st.lists(values, min_size=0, max_size=12).map(lambda v: np.array(v, float))


@given(rows, rows, st.lists(st.booleans(), min_size=24, max_size=24))
def test_the_patch_turns_one_film_into_the_other_and_back(a, b, marks):
    old = film_of(a, marks[: len(a)])
    new = film_of(b, marks[12 : 12 + len(b)])
    patch = FilmPatch.between(old, new)
    assert same(patch.forward(old), new)
    assert same(patch.backward(new), old)
    assert (patch.start, len(patch.before), len(patch.after)) == differing_run(old, new)


def test_minus_zero_is_a_change():
    old, new = film_of(np.array([0.0, 1.0])), film_of(np.array([-0.0, 1.0]))
    patch = FilmPatch.between(old, new)
    assert patch.frames == 2 and np.signbit(patch.backward(new).roots[0, 0]) == np.signbit(0.0)


def test_a_change_of_frame_rate_or_figure_is_not_a_patch():
    old = film_of(np.arange(3.0))
    other = old.copy()
    other.fps = 50.0
    assert FilmPatch.between(old, other) is None
    figure = build_skeleton((DATA_DIR / "joint.file").read_text(), "copy/joint.file")  # equal, not the same
    assert FilmPatch.between(old, Film.single(figure)) is None


def test_undo_steps_of_a_long_film_keep_only_the_frames_they_changed():
    n = 20_000
    session = Session(film_of(np.arange(n, dtype=float)))
    history = History()
    pose = Pose(np.array([1.0, 2.0, 3.0]), SK.rest_state + 1.5)
    session.pose = pose
    steps = [
        history.push(SaveFrame(session, 7)),
        history.push(SaveFrame(session)),
        history.push(InsertFrame(session, 100)),
        history.push(DeleteFrames(session, 50, 59)),
        history.push(CopyFrame(session, 3, 4)),
        history.push(SetKey(session, 5, False)),
    ]
    assert all(s.patch is not None for s in steps)
    assert sum(s.patch.frames for s in steps) <= 20
    assert all(s.before.film is None and s.after.film is None for s in steps)


@st.composite
def edit_scripts(draw):
    return draw(
        st.lists(
            st.tuples(
                st.sampled_from(["save", "append", "insert", "delete", "copy", "key", "pose"]),
                st.integers(1, 30),
                st.integers(0, 4),
            ),
            min_size=1,
            max_size=12,
        )
    )


@settings(max_examples=60, deadline=None)
@given(edit_scripts())
def test_undo_and_redo_of_any_edits_give_every_film_back_to_the_bit(script):
    session = Session(film_of(np.arange(8, dtype=float)))
    history = History()
    states = [session.film.copy()]
    for kind, at, value in script:
        n = len(session.film)
        at = (at - 1) % max(n, 1) + 1
        pose = Pose(np.full(3, float(value)), SK.rest_state + value)
        session.pose = pose
        try:
            if kind == "save":
                cmd = SaveFrame(session, at)
            elif kind == "append":
                cmd = SaveFrame(session)
            elif kind == "insert":
                cmd = InsertFrame(session, at)
            elif kind == "delete":
                if n < 2:
                    continue
                cmd = DeleteFrames(session, at, min(n, at + value))
            elif kind == "copy":
                cmd = CopyFrame(session, at, min(n, at + value) + (value == 4))
            elif kind == "key":
                cmd = SetKey(session, at, bool(value % 2))
            else:
                session.go_to(at)
                cmd = PoseEdit(session, pose, "turn")  # changes the film in place, at its frame
        except AohmError as e:  # an edit refused (e.g. deleting every frame) changes nothing
            assert same(session.film, states[-1]), e
            continue
        history.push(cmd)
        states.append(session.film.copy())
    for k in range(len(states) - 1, 0, -1):
        assert same(session.film, states[k])
        history.undo()
    assert same(session.film, states[0])
    for k in range(1, len(states)):
        history.redo()
        assert same(session.film, states[k])


def test_a_film_given_to_the_session_is_not_kept_by_the_step():
    session = Session(film_of(np.arange(5, dtype=float)))
    history = History()
    session.pose = Pose(np.zeros(3), SK.rest_state + 2.0)
    step = history.push(SaveFrame(session, 2))
    live = session.film
    live.angles[1] += 10.0  # an in-place change of the live film later
    history.push(PoseEdit(session, Pose(np.zeros(3), SK.rest_state), "x"))
    assert step.patch.after.angles[0, 0, 0] == SK.rest_state[0, 0] + 2.0


@pytest.mark.parametrize("count", [1, 3])
def test_whole_film_edits_still_keep_whole_films(count):
    from aohm.editor.commands import InitFilm

    session = Session(film_of(np.arange(4, dtype=float)))
    history = History()
    for _ in range(count):
        step = history.push(InitFilm(session))
    assert step.patch is None and step.before.film is not None
    for _ in range(count):
        history.undo()
    assert same(session.film, film_of(np.arange(4, dtype=float)))
