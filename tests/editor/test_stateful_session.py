"""The editing session under random edits: a hypothesis state machine rotates,
translates (unbounded values included), positions, applies menu commands, edits frames,
interpolates, undoes, redoes, saves and loads — Qt-free, on aohm.editor.

Invariants after every step: every stored state is inside its joint limits and every number
finite; undoing everything gives back the start exactly and redoing gives back the end;
a saved film loads back identical.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, settings, strategies as st
from hypothesis.stateful import RuleBasedStateMachine, invariant, precondition, rule

from aohm import DATA_DIR
from aohm.editor import commands as C
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.io.figure import default_skeleton
from aohm.io.film import load_film
from aohm.model.pose import limit_mask
from aohm.motion.library import load_library

SK = default_skeleton()
LIBRARY, _ = load_library(user_path=False)
WAVE = DATA_DIR.parent / "films" / "wave.film"
STEPS = {"count": 0}
INSIDE: set[bytes] = set()  # joint states already found inside their limits

joints = st.sampled_from(SK.names)
effectors = st.sampled_from(("LWRIST", "RWRIST", "LANKLE", "RANKLE", "NECK", "LELBOW", "RKNEE", "WAIST"))
any_number = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-400, 400),
    st.sampled_from([1e308, -1e308, 1e12, -1e12, 0.0, -0.0]),
)
near = st.floats(-150, 150)


def state(s: Session):
    """What the edits change (navigation moves the frame on show but is no edit)."""
    return (s.film.roots.copy(), s.film.angles.copy(), s.film.keys.copy(), s.film.fps)


def same(a, b) -> bool:
    return all(np.array_equal(x, y) if isinstance(x, np.ndarray) else x == y for x, y in zip(a, b))


class Editing(RuleBasedStateMachine):
    def __init__(self):
        super().__init__()
        self.folder = Path(tempfile.mkdtemp(prefix="aohm-stateful-"))
        self.session = Session(load_film(WAVE), path=WAVE)
        self.history = C.History()
        self.start = state(self.session)

    def teardown(self):
        for p in self.folder.iterdir():
            p.unlink()
        self.folder.rmdir()

    def _push(self, make):
        STEPS["count"] += 1
        before = state(self.session)
        try:
            command = make()
        except AohmError:  # refused: nothing may have changed
            assert same(state(self.session), before)
            return
        self.history.push(command)

    # --- level 1: joint parameters and the body ------------------------------------------------
    @rule(joint=joints, dof=st.sampled_from(["θ", "φ", "ψ"]), value=any_number)
    def rotate(self, joint, dof, value):
        self._push(lambda: C.RotateJoint(self.session, joint, dof, value))

    @rule(x=any_number, y=any_number, z=any_number, relative=st.booleans())
    def translate(self, x, y, z, relative):
        v = (x, y, z)
        self._push(lambda: C.TranslateBody(self.session, by=v) if relative else C.TranslateBody(self.session, to=v))

    # --- level 2 and 3: positioning and menu commands ------------------------------------------
    @rule(joint=effectors, dx=near, dy=near, dz=near)
    def position(self, joint, dx, dy, dz):
        here = self.session.posed().positions[SK.joint_index(joint)]
        self._push(lambda: C.PositionJoint(self.session, joint, here + (dx, dy, dz)))

    @rule(name=st.sampled_from(LIBRARY.names()))
    def menu_command(self, name):
        self._push(lambda: C.ApplyMenuCommand(self.session, name, LIBRARY))

    # --- frames ----------------------------------------------------------------------------------
    @rule(number=st.integers(-1, 14) | st.none())
    def save_frame(self, number):
        self._push(lambda: C.SaveFrame(self.session, number))

    @rule(number=st.integers(-1, 14))
    def insert_frame(self, number):
        self._push(lambda: C.InsertFrame(self.session, number))

    @rule(first=st.integers(0, 14), span=st.integers(0, 3))
    def delete_frames(self, first, span):
        self._push(lambda: C.DeleteFrames(self.session, first, first + span))

    @rule(source=st.integers(0, 14), to=st.integers(0, 14))
    def copy_frame(self, source, to):
        self._push(lambda: C.CopyFrame(self.session, source, to))

    @rule(number=st.integers(0, 14), key=st.booleans())
    def set_key(self, number, key):
        self._push(lambda: C.SetKey(self.session, number, key))

    @rule(number=st.integers(0, 14))
    def go_to(self, number):
        try:
            self.session.go_to(number)
        except AohmError:
            pass

    @rule(n=st.integers(0, 4) | st.none(), mode=st.sampled_from(["linear", "slerp", "spline"]))
    def interpolate(self, n, mode):
        self._push(lambda: C.Interpolate(self.session, n, mode))

    # --- history and files -----------------------------------------------------------------------
    @rule()
    def undo(self):
        self.history.undo()

    @rule()
    def redo(self):
        self.history.redo()

    @precondition(lambda self: len(self.session.film) > 0)
    @rule()
    def save_and_load(self):
        target = self.folder / "film.film"
        self.session.save(target)
        again = load_film(target)
        film = self.session.film
        assert np.array_equal(again.roots, film.roots) and np.array_equal(again.angles, film.angles)
        assert np.array_equal(again.keys, film.keys) and again.fps == film.fps
        assert not self.session.modified

    @rule()
    def undo_all_then_redo_all(self):
        end = state(self.session)
        steps = len(self.history.done)
        for _ in range(steps):
            self.history.undo()
        assert same(state(self.session), self.start), "undo everything did not give back the start"
        for _ in range(steps):
            self.history.redo()
        assert same(state(self.session), end), "redo everything did not give back the end"

    # --- invariants --------------------------------------------------------------------------------
    @invariant()
    def finite_and_within_limits(self):
        s = self.session
        film = s.film
        assert np.isfinite(film.roots).all() and np.isfinite(film.angles).all()
        assert np.isfinite(s.pose.root).all() and np.isfinite(s.pose.angles).all()
        assert np.isfinite(s.posed().positions).all()
        # frames already found inside are not tested again (the test is the costly part)
        rows = [a for a in np.concatenate([film.angles, s.pose.angles[None]]) if a.tobytes() not in INSIDE]
        if rows:
            inside = limit_mask(SK, np.array(rows))
            assert inside.all(), f"outside its limits: {np.argwhere(~inside)[:5].tolist()}"
            INSIDE.update(a.tobytes() for a in rows)
        if s.current is not None:  # the pose on show is the frame under consideration
            shown = film.load_frame(s.current)
            assert np.array_equal(shown.root, s.pose.root) and np.array_equal(shown.angles, s.pose.angles)


def test_editing_session(request):
    """30 random sessions of 40 steps each; ``pytest --fuzz`` runs 500 of 60."""
    from hypothesis.stateful import run_state_machine_as_test

    long_run = request.config.getoption("--fuzz")
    STEPS["count"] = 0
    run_state_machine_as_test(
        Editing,
        settings=settings(
            max_examples=500 if long_run else 30,
            stateful_step_count=60 if long_run else 40,
            deadline=None,
            database=None,
            derandomize=not long_run,
            suppress_health_check=list(HealthCheck),
        ),
    )
    print(f"stateful editing: {STEPS['count']} edits tried")
    assert STEPS["count"] > 0
