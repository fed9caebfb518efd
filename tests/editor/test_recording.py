"""DEFINE-COM in the editor, without Qt: which operation each editor command records, a
gesture recorded once, DONE saving with the animator's file and nothing lost when it fails."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.editor import commands as C
from aohm.editor.menu_library import UserFileNotWritten
from aohm.editor.recording import CommandRecording
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.io.atomic import SaveError
from aohm.kinematics.fk import forward_pose
from aohm.model.film import Film
from aohm.motion.command import apply_command
from aohm.motion.library import CommandRefused, load_library
from aohm.motion.operations import Call, Positioning, Rotation, Translation
from aohm.motion.recorder import RecordingError


@pytest.fixture
def session(skeleton):
    return Session(Film.single(skeleton))


@pytest.fixture
def library(tmp_path):
    lib, _ = load_library(user_path=tmp_path / "user.file")
    return lib


def run(history, recording, make):
    """What the window's push does: the command made, done (merged into its gesture) and recorded."""
    command = make()
    history.push(command)
    if recording is not None and isinstance(command, C.PoseEdit):
        recording.record(command)
    return command


def test_a_slider_gesture_is_one_operation_from_before_it_to_its_end(session):
    rec, h = CommandRecording(session.skeleton, relative=True), C.History()
    j = session.skeleton.joint_index("RELBOW")
    start = float(session.pose.angles[j, 0])
    g = C.new_gesture("slider")
    for v in (10.0, 20.0, 30.0):
        run(h, rec, lambda v=v: C.RotateJoint(session, j, 0, v, gesture=g, stop_at_limit=True))
    assert rec.operations == [] and rec.count == 1  # still going on: counted, not yet written
    rec.flush()
    [op] = rec.operations
    assert isinstance(op, Rotation) and op.joint == "RELBOW" and op.axis == 1 and op.relative
    assert start + op.angle == float(session.pose.angles[j, 0])


def test_a_new_gesture_or_a_plain_edit_ends_the_gesture_before_it(session):
    rec, h = CommandRecording(session.skeleton, relative=False), C.History()
    sk = session.skeleton
    j = sk.joint_index("RELBOW")
    g1, g2 = C.new_gesture("slider"), C.new_gesture("slider")
    run(h, rec, lambda: C.RotateJoint(session, j, 0, 15.0, gesture=g1, stop_at_limit=True))
    run(h, rec, lambda: C.RotateJoint(session, j, 0, 25.0, gesture=g1, stop_at_limit=True))
    run(h, rec, lambda: C.RotateJoint(session, j, 0, 40.0, gesture=g2, stop_at_limit=True))
    assert len(rec.operations) == 1 and rec.count == 2
    run(h, rec, lambda: C.TranslateBody(session, to=[1.0, 99.0, 2.0]))
    ops = rec.operations
    assert rec.count == 3 and len(ops) == 3
    assert [type(o) for o in ops] == [Rotation, Rotation, Translation]
    assert [o.angle for o in ops[:2]] == [25.0, 40.0] and not any(o.relative for o in ops)
    assert list(ops[2].vector) == [1.0, 99.0, 2.0]


def test_positioning_menu_commands_and_other_edits(session, library):
    rec, h = CommandRecording(session.skeleton, relative=False), C.History()
    sk = session.skeleton
    wrist = np.array(session.joint_info("RWRIST")["position"])
    goal = [float(v) for v in wrist + [0.0, 5.0, 5.0]]
    run(h, rec, lambda: C.PositionJoint(session, "RWRIST", goal))
    run(h, rec, lambda: C.ApplyMenuCommand(session, "STEP-RIGHT", library))
    before = session.pose.copy()
    far = C.PositionJoint(session, "RWRIST", [-300.0, 100.0, 30.0], best_effort=True)
    assert far.result.status != "reached"
    run(h, rec, lambda: far)
    ops = rec.operations
    assert isinstance(ops[0], Positioning) and ops[0].joint == "RWRIST" and list(ops[0].vector) == goal
    assert ops[1] == Call("STEP-RIGHT")
    # an unreached goal is written as the joint values it changed, in joint order
    changed = [(sk.names[j], k + 1) for j, k in zip(*np.nonzero(before.angles != session.pose.angles))]
    assert [(o.joint, o.axis) for o in ops[2:]] == changed and changed


@settings(max_examples=25, deadline=None)
@given(
    relative=st.booleans(),
    steps=st.lists(
        st.tuples(
            st.sampled_from(["RELBOW", "LKNEE", "RSHOULDER", "NECK", "root"]),
            st.integers(0, 2),
            st.integers(-240, 240).map(lambda q: q / 4),
            st.booleans(),
        ),
        min_size=1,
        max_size=8,
    ),
)
def test_done_replays_on_the_start_pose_to_the_recorded_pose(skeleton, tmp_path_factory, relative, steps):
    """DONE's command, run by the menu-command interpreter on the pose the recording began on,
    gives the pose the editor reached (checked by aohm.motion, not by the recorder). Values in
    quarter degrees / cm, as the panel's boxes give: a change between 1.0 and 1e-95 has no
    float that adds back exactly, a limit of relative recording, not of this module."""
    session = Session(Film.single(skeleton))
    library, _ = load_library(user_path=tmp_path_factory.mktemp("u") / "user.file")
    rec, h = CommandRecording(skeleton, relative=relative), C.History()
    start = session.pose.copy()
    gesture, dragged = None, None
    for joint, dof, value, in_gesture in steps:
        # one slider drags one degree of freedom (the body's position: one box): the same
        # gesture goes on while the same one is dragged
        part = (joint, dof if joint != "root" else 0)
        gesture = (
            (gesture if gesture is not None and dragged == part else C.new_gesture("slider")) if in_gesture else None
        )
        dragged = part
        if joint == "root":
            xyz = [float(value), 100.0 + float(value) / 2, -float(value)]
            run(h, rec, lambda xyz=xyz, g=gesture: C.TranslateBody(session, to=xyz, gesture=g))
        else:
            try:
                cmd = C.RotateJoint(session, joint, dof, value, gesture=gesture, stop_at_limit=True)
            except AohmError:  # a fixed degree of freedom refuses: nothing done, nothing recorded
                continue
            run(h, rec, lambda cmd=cmd: cmd)
    if session.pose == start:
        return
    _, path = rec.done("REPLAY", library)
    assert path.exists() and "REPLAY" in library and not rec.recording
    replay = apply_command(skeleton, start, library.get("REPLAY"), library)
    assert not replay.refused
    assert np.array_equal(replay.pose.root, session.pose.root)
    assert np.allclose(replay.pose.angles, session.pose.angles, rtol=0, atol=1e-9)
    got, want = forward_pose(skeleton, replay.pose).positions, forward_pose(skeleton, session.pose).positions
    assert np.allclose(got, want, rtol=0, atol=1e-9)


def test_done_with_nothing_recorded_or_a_bad_name_goes_on_recording(session, library):
    rec, h = CommandRecording(session.skeleton), C.History()
    with pytest.raises(RecordingError, match="nothing was recorded"):
        rec.ready()
    run(h, rec, lambda: C.TranslateBody(session, by=[0.0, 0.0, 5.0]))
    with pytest.raises(RecordingError):
        rec.done("no spaces allowed", library)
    with pytest.raises(CommandRefused):
        rec.done("STEP-RIGHT", library)  # a system command's name
    assert rec.recording and rec.count == 1 and library.get("STEP-RIGHT").system
    command, _ = rec.done("MINE", library)
    assert library.get("MINE").operations == command.operations and len(command.operations) == 1


def test_a_failed_save_leaves_the_library_as_the_file_is_and_goes_on_recording(session, library, monkeypatch):
    h = C.History()
    first = CommandRecording(session.skeleton)
    run(h, first, lambda: C.TranslateBody(session, by=[0.0, 0.0, 5.0]))
    old, _ = first.done("MINE", library)
    rec = CommandRecording(session.skeleton)
    run(h, rec, lambda: C.TranslateBody(session, by=[1.0, 0.0, 0.0]))
    run(h, rec, lambda: C.TranslateBody(session, by=[2.0, 0.0, 0.0]))
    real_save = library.save_user

    def failing(*a, **k):
        raise SaveError("disk full")

    monkeypatch.setattr(library, "save_user", failing)
    with pytest.raises(UserFileNotWritten, match="disk full.*still recording"):
        rec.done("MINE", library)  # would replace MINE: the old one stays
    assert library.get("MINE").operations == old.operations
    with pytest.raises(UserFileNotWritten):
        rec.done("OTHER", library)  # a new name: not in the library
    assert "OTHER" not in library
    assert rec.recording and len(rec.operations) == 2
    monkeypatch.setattr(library, "save_user", real_save)
    command, path = rec.done("MINE", library)
    assert library.get("MINE").operations == command.operations and len(command.operations) == 2
    again, _ = load_library(user_path=path)
    assert again.get("MINE").operations == command.operations


def test_a_failed_save_after_the_switch_keeps_both_kinds_of_operation(session, library, monkeypatch):
    """Relative steps, the switch to absolute, more steps, a failed save: the recording goes on
    with every step as it was written (none needs its pose again) and the switch as set."""
    rec, h = CommandRecording(session.skeleton, relative=True), C.History()
    run(h, rec, lambda: C.TranslateBody(session, by=[1.0, 0.0, 0.0]))
    rec.set_relative(False)
    run(h, rec, lambda: C.TranslateBody(session, by=[1.0, 0.0, 0.0]))
    written = rec.operations
    assert [o.relative for o in written] == [True, False]

    def failing(*a, **k):
        raise SaveError("disk full")

    monkeypatch.setattr(library, "save_user", failing)
    with pytest.raises(UserFileNotWritten, match="disk full"):
        rec.done("MINE", library)
    assert rec.recording and rec.operations == written and not rec.recorder.relative
    monkeypatch.undo()
    command, _ = rec.done("MINE", library)
    assert command.operations == written


def test_cancel_records_nothing(session, library):
    rec, h = CommandRecording(session.skeleton), C.History()
    g = C.new_gesture("slider")
    run(h, rec, lambda: C.TranslateBody(session, by=[0.0, 1.0, 0.0], gesture=g))
    rec.cancel()
    assert not rec.recording and rec.count == 0 and rec.operations == []
    with pytest.raises(RecordingError):
        rec.done("MINE", library)
    assert "MINE" not in library


def test_the_relative_switch_applies_to_what_follows(session):
    rec, h = CommandRecording(session.skeleton, relative=True), C.History()
    run(h, rec, lambda: C.TranslateBody(session, to=[0.0, 100.0, 5.0]))
    rec.set_relative(False)
    run(h, rec, lambda: C.TranslateBody(session, to=[0.0, 100.0, 8.0]))
    a, b = rec.operations
    assert a.relative and list(a.vector) == [0.0, 0.0, 5.0]
    assert not b.relative and list(b.vector) == [0.0, 100.0, 8.0]
