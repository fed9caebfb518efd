"""Editor commands: every edit does, undoes and redoes exactly; refused edits change nothing."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.editor import commands as C
from aohm.editor.session import Session
from aohm.errors import AohmError, FrameNumberError, LimitViolation
from aohm.io.film import load_film
from aohm.model.film import Film
from aohm.model.pose import Pose

WAVE = "films/wave.film"


@pytest.fixture
def session(skeleton):
    return Session(Film.single(skeleton))


@pytest.fixture
def wave():
    from aohm import DATA_DIR

    path = DATA_DIR.parent / WAVE
    return Session(load_film(path), path=path)


def film_state(s: Session):
    return (
        s.film.roots.copy(),
        s.film.angles.copy(),
        s.film.keys.copy(),
        s.current,
        s.pose.root.copy(),
        s.pose.angles.copy(),
    )


def same(a, b):
    return all(np.array_equal(x, y) if isinstance(x, np.ndarray) else x == y for x, y in zip(a, b))


def test_rotate_sets_the_dof_in_pose_and_frame_and_undo_restores(session):
    h = C.History()
    sk = session.skeleton
    before = film_state(session)
    h.push(C.RotateJoint(session, "RELBOW", "θ", 30.0))
    j = sk.joint_index("RELBOW")
    assert session.pose.angles[j, 0] == 30.0
    assert session.film.angles[0, j, 0] == 30.0  # the frame under consideration holds it
    h.undo()
    assert same(film_state(session), before)
    h.redo()
    assert session.film.angles[0, j, 0] == 30.0


def test_refused_rotation_names_joint_dof_value_limit_and_changes_nothing(session):
    before = film_state(session)
    with pytest.raises(LimitViolation) as e:
        C.RotateJoint(session, "RELBOW", "θ", 170.0)
    msg = str(e.value)
    assert "RELBOW" in msg and "θ" in msg and "170" in msg and "145" in msg
    assert same(film_state(session), before)


def test_flexion_joint_refuses_phi(session):
    with pytest.raises(LimitViolation, match="fixed"):
        C.RotateJoint(session, "LKNEE", "phi", 20.0)


def test_polygon_limit_refuses_a_direction_outside_the_patch(session):
    # UPPERTORSO bends forward about 50° at most (polygon vertices (50, 0), (40, 45))
    h = C.History()
    h.push(C.RotateJoint(session, "UPPERTORSO", "φ", 10.0))
    before = film_state(session)
    with pytest.raises(LimitViolation, match="UPPERTORSO"):
        C.RotateJoint(session, "UPPERTORSO", "θ", 60.0)
    assert same(film_state(session), before)
    h.push(C.RotateJoint(session, "UPPERTORSO", "θ", 40.0))
    assert session.pose.state(session.skeleton, "UPPERTORSO")[0] == 40.0


def test_one_gesture_is_one_undo_step(session):
    h = C.History()
    for v in np.linspace(1, 90, 12):
        h.push(C.RotateJoint(session, "RELBOW", 0, v, gesture="drag-1"))
    assert len(h.done) == 1
    assert session.pose.state(session.skeleton, "RELBOW")[0] == 90.0
    h.undo()
    assert session.pose.state(session.skeleton, "RELBOW")[0] == 0.0
    assert not session.modified


def test_gestures_do_not_merge_across_tokens_joints_or_unmarked_edits(session):
    h = C.History()
    h.push(C.RotateJoint(session, "RELBOW", 0, 10, gesture="a"))
    h.push(C.RotateJoint(session, "RELBOW", 0, 20, gesture="b"))
    h.push(C.RotateJoint(session, "LELBOW", 0, 20, gesture="b"))
    h.push(C.RotateJoint(session, "LELBOW", 0, 30))
    h.push(C.RotateJoint(session, "LELBOW", 0, 40))
    assert len(h.done) == 5


def test_translate_by_and_to(session):
    h = C.History()
    root = session.pose.root.copy()
    h.push(C.TranslateBody(session, by=(1, 2, 3)))
    assert np.allclose(session.pose.root, root + [1, 2, 3])
    h.push(C.TranslateBody(session, to=(5, 6, 7)))
    assert np.array_equal(session.pose.root, [5, 6, 7])
    with pytest.raises(AohmError):
        C.TranslateBody(session, by=(np.nan, 0, 0))
    h.undo(), h.undo()
    assert np.array_equal(session.pose.root, root)


def test_editing_an_inbetween_makes_it_a_key_and_undo_unmarks_it(wave):
    h = C.History()
    h.push(C.SetKey(wave, 2, False))
    wave.go_to(2)
    h.push(C.RotateJoint(wave, "RELBOW", 0, 10))
    assert wave.film.is_key(2)
    h.undo()
    assert not wave.film.is_key(2)


def test_save_insert_copy_delete_frames(wave):
    h = C.History()
    orig = film_state(wave)
    h.push(C.RotateJoint(wave, "RELBOW", 0, 33))
    pose = wave.pose.copy()
    h.push(C.SaveFrame(wave))  # appended as frame 6
    assert len(wave.film) == 6 and wave.current == 6 and wave.film.load_frame(6) == pose
    h.push(C.InsertFrame(wave, 2))
    assert len(wave.film) == 7 and wave.film.load_frame(2) == pose and wave.current == 2
    h.push(C.CopyFrame(wave, 4, 1))
    assert np.array_equal(wave.film.angles[0], wave.film.angles[3]) and wave.current == 1
    h.push(C.DeleteFrames(wave, 2, 3))
    assert len(wave.film) == 5
    while h.undo():
        pass
    assert same(film_state(wave), orig)


@pytest.mark.parametrize(
    "make",
    [
        lambda s: C.CopyFrame(s, 9, 1),
        lambda s: C.CopyFrame(s, 1, 99),
        lambda s: C.DeleteFrames(s, 4, 2),
        lambda s: C.DeleteFrames(s, 0),
        lambda s: C.InsertFrame(s, 8),
        lambda s: C.SaveFrame(s, 42),
        lambda s: C.SetKey(s, 6),
    ],
)
def test_bad_frame_numbers_are_refused_and_change_nothing(wave, make):
    before = film_state(wave)
    with pytest.raises(FrameNumberError):
        make(wave)
    assert same(film_state(wave), before)


def test_deleting_every_frame_leaves_a_free_pose_that_save_frame_stores(wave):
    h = C.History()
    h.push(C.DeleteFrames(wave, 1, 5))
    assert len(wave.film) == 0 and wave.current is None
    h.push(C.RotateJoint(wave, "RELBOW", 0, 12))  # edits the free working pose
    h.push(C.SaveFrame(wave))
    assert len(wave.film) == 1 and wave.film.load_frame(1).angles[wave.skeleton.joint_index("RELBOW"), 0] == 12


def test_interpolate_adds_inbetweens_between_keys_and_undo_restores(wave):
    h = C.History()
    before = film_state(wave)
    keys = len(wave.film.key_numbers)
    h.push(C.Interpolate(wave, 3))
    assert len(wave.film) == keys + 3 * (keys - 1)
    assert wave.film.key_numbers == [1 + 4 * k for k in range(keys)]
    h.undo()
    assert same(film_state(wave), before)


def test_interpolate_needs_two_keys(session):
    with pytest.raises(AohmError, match="two key-frames"):
        C.Interpolate(session, 3)


def test_init_frame_and_init_film(wave):
    h = C.History()
    h.push(C.RotateJoint(wave, "RELBOW", 0, 50))
    h.push(C.InitFrame(wave))
    assert wave.pose == Pose.initial(wave.skeleton)
    h.push(C.InitFilm(wave))
    assert len(wave.film) == 1 and wave.path is None
    h.undo()
    assert len(wave.film) == 5 and wave.path is not None


def test_load_film_command_replaces_and_undo_brings_the_old_film_back(session, tmp_path, wave):
    h = C.History()
    h.push(C.RotateJoint(session, "RELBOW", 0, 20))
    h.push(C.LoadFilm(session, wave.path))
    assert len(session.film) == 5 and not session.modified and session.name == "wave.film"
    h.undo()
    assert len(session.film) == 1 and session.modified
    assert session.pose.state(session.skeleton, "RELBOW")[0] == 20


def test_load_of_a_bad_file_raises_and_keeps_the_film(session, tmp_path):
    bad = tmp_path / "bad.film"
    bad.write_text("AOHM-FILM 1\nfps zero\n")
    before = film_state(session)
    with pytest.raises(AohmError, match="bad.film"):
        C.LoadFilm(session, bad)
    with pytest.raises(AohmError, match="no such file"):
        C.LoadFilm(session, tmp_path / "missing.film")
    assert same(film_state(session), before)


def test_figure_file_opens_as_one_frame_film(session, data_dir):
    C.History().push(C.LoadFilm(session, data_dir / "joint.file"))
    assert len(session.film) == 1 and session.pose == Pose.initial(session.skeleton)


def test_edits_work_on_another_figure(arm_skeleton):
    s = Session(Film.single(arm_skeleton))
    h = C.History()
    j = 1
    free = int(np.flatnonzero(arm_skeleton.free[j])[0])
    lim = arm_skeleton.limits[j].ranges[free]
    v = (lim.lo + lim.hi) / 2 if lim is not None and not lim.periodic else 10.0
    state = s.pose.angles[j].copy()
    state[free] = v
    if not arm_skeleton.limits[j].inside(state):
        pytest.skip("midpoint of the range is outside the arm joint's polygon")
    h.push(C.RotateJoint(s, j, free, v))
    assert s.pose.angles[j, free] == v
    h.undo()
    assert s.pose == Pose.initial(arm_skeleton)


# --- property: any sequence of edits undoes to the start and redoes to the end, bit for bit --------
EDITS = st.one_of(
    st.tuples(
        st.just("rotate"),
        st.sampled_from(["RELBOW", "LKNEE", "UPPERTORSO", "RSHOULDER", "NECK", "WAIST"]),
        st.integers(0, 2),
        st.floats(-200, 200, allow_nan=False),
    ),
    st.tuples(
        st.just("translate"),
        st.floats(-50, 50, allow_nan=False),
        st.floats(-50, 50, allow_nan=False),
        st.floats(-50, 50, allow_nan=False),
    ),
    st.tuples(st.just("save")),
    st.tuples(st.just("insert"), st.integers(0, 8)),
    st.tuples(st.just("copy"), st.integers(0, 8), st.integers(0, 8)),
    st.tuples(st.just("delete"), st.integers(0, 8), st.integers(0, 3)),
    st.tuples(st.just("key"), st.integers(0, 8), st.booleans()),
    st.tuples(st.just("go"), st.integers(0, 8)),
)


def apply_edit(s, h, e):
    kind = e[0]
    n = len(s.film)
    if kind == "rotate":
        h.push(C.RotateJoint(s, e[1], e[2], e[3]))
    elif kind == "translate":
        h.push(C.TranslateBody(s, by=e[1:]))
    elif kind == "save":
        h.push(C.SaveFrame(s))
    elif kind == "insert":
        h.push(C.InsertFrame(s, e[1]))
    elif kind == "copy":
        h.push(C.CopyFrame(s, e[1], e[2]))
    elif kind == "delete":
        h.push(C.DeleteFrames(s, e[1], e[1] + e[2]))
    elif kind == "key":
        h.push(C.SetKey(s, e[1], e[2]))
    elif kind == "go" and n:
        s.go_to(e[1])


@settings(max_examples=40, deadline=None)
@given(st.lists(EDITS, min_size=1, max_size=12))
def test_any_edit_sequence_undoes_and_redoes_exactly(skeleton, edits):
    from aohm.model.pose import limit_mask

    s = Session(Film.single(skeleton))
    h = C.History()
    start = film_state(s)
    for e in edits:
        before = film_state(s)
        try:
            apply_edit(s, h, e)
        except AohmError:
            assert same(film_state(s), before)  # a refused edit changes nothing
    # every state ever stored is inside its limits (independent check of every frame)
    assert limit_mask(skeleton, s.film.angles).all() and limit_mask(skeleton, s.pose.angles[None]).all()
    end = film_state(s)
    while h.undo():
        pass
    assert same(film_state(s)[:3], start[:3])
    assert not s.modified
    while h.redo():
        pass
    assert same(film_state(s)[:3], end[:3])


# the ranges written in data/joint.file, typed here by hand as the independent reference
RANGES = {
    ("RELBOW", 0): (0, 145),
    ("RELBOW", 2): (-80, 80),
    ("LKNEE", 0): (0, 140),
    ("LKNEE", 2): (-30, 30),
    ("NECK", 0): (-50, 60),
    ("NECK", 2): (-70, 70),
}


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(sorted(RANGES)), st.floats(-400, 400, allow_nan=False))
def test_range_limited_rotation_is_accepted_exactly_inside_the_range(skeleton, key, value):
    s = Session(Film.single(skeleton))
    joint, dof = key
    lo, hi = RANGES[key]
    before = film_state(s)
    try:
        C.History().push(C.RotateJoint(s, joint, dof, value))
        accepted = True
    except LimitViolation as e:
        accepted = False
        assert joint in str(e) and same(film_state(s), before)
    assert accepted == (lo <= value <= hi) or abs(value - lo) < 1e-6 or abs(value - hi) < 1e-6


def test_frame_rate_is_an_undoable_film_edit(wave):
    h = C.History()
    h.push(C.SetFrameRate(wave, 12.5))
    assert wave.film.fps == 12.5 and wave.modified
    h.undo()
    assert wave.film.fps == 25.0 and not wave.modified
    with pytest.raises(AohmError, match="positive"):
        C.SetFrameRate(wave, 0)


def test_every_gesture_token_is_new():
    from aohm.editor.commands import new_gesture

    tokens = [new_gesture("drag") for _ in range(1000)]
    assert len(set(tokens)) == 1000


def test_load_film_of_a_bvh_keeps_the_import_notes(session):
    """LOAD-FILM, a drop and `aohm gui x.bvh` open a capture through LoadFilm: its notes (what
    the import could not carry over) are kept (File → Import BVH opens a new film the same way)."""
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "io" / "data" / "bvh" / "two_roots.bvh"
    cmd = C.LoadFilm(session, path)
    assert len(cmd.notes) == 1 and "2 ROOTs" in cmd.notes[0]
    assert cmd.label == "import two_roots.bvh"
    C.History().push(cmd)
    assert session.name == "two_roots.bvh" and session.path is None


def test_position_joint_keeps_its_joint_and_the_swivel_circle_of_a_limb(session):
    from aohm.kinematics.fk import forward_pose

    sk = session.skeleton
    j = sk.joint_index("RWRIST")
    goal = forward_pose(sk, session.pose).positions[j] + [0, 3.0, 2.0]
    cmd = C.PositionJoint(session, "RWRIST", goal, best_effort=True, show_swivel=True)
    assert cmd.joint == j and cmd.circle is not None and cmd.circle.radius > 0
    assert C.PositionJoint(session, "RWRIST", goal).circle is None  # only when asked
    waist = C.PositionJoint(session, "WAIST", session.pose.root + [1.0, 0, 0], show_swivel=True)
    assert waist.joint == 0 and waist.circle is None  # not a limb's end


def test_a_gesture_back_where_it_began_leaves_no_step(session):
    h = C.History()
    g = C.new_gesture("slider")
    for v in (10.0, 30.0, 0.0):
        h.push(C.RotateJoint(session, "LKNEE", 0, v, gesture=g))
    assert h.done == [] and not session.modified
    h.push(C.RotateJoint(session, "LKNEE", 0, 10.0, gesture=C.new_gesture("slider")))
    assert len(h.done) == 1 and session.modified


def test_a_walk_on_another_figure_saves_a_film_that_loads_on_that_figure(tmp_path):
    from pathlib import Path

    from aohm.editor.files import open_film
    from aohm.io.film import save_film

    # the default figure under another file name: a figure WALK can plan for, not 'default'
    from aohm import DATA_DIR

    fig = tmp_path / "walker.file"
    fig.write_text((DATA_DIR / "joint.file").read_text())
    s = Session(open_film(fig)[0])
    cmd = C.Walk(s, steps=2)
    cmd.do()
    assert s.film.figure == str(fig.resolve())
    out = tmp_path / "walk.film"
    save_film(s.film, out)
    back = load_film(out)
    assert back.skeleton.source and Path(back.skeleton.source).resolve() == fig.resolve()
    assert np.array_equal(back.angles, s.film.angles)


def test_inter_pol_says_what_it_held_and_what_the_lint_found():
    from aohm.editor.commands import Interpolate
    from aohm.editor.session import Session
    from aohm.io.figure import default_skeleton
    from aohm.model.film import Film
    from aohm.model.pose import Pose
    from aohm.motion.command import apply_command
    from aohm.motion.library import load_library

    sk = default_skeleton()
    lib, _ = load_library(user_path=False, skeleton=sk)
    p0 = Pose.initial(sk)
    poses = [p0] + [apply_command(sk, p0, lib.get(n), lib).pose for n in ("STEP-RIGHT", "STEP-LEFT")]
    session = Session(Film(sk, np.stack([p.root for p in poses]), np.stack([p.angles for p in poses])))
    cmd = Interpolate(session, 12)
    cmd.do()
    assert len(session.film) == 27
    assert cmd.summary() == "left foot held; a foot kept on the floor; clean: 2 gaps checked, nothing flagged"
    assert cmd.flagged_frames == []
